//! The ground as avian3d's physics world sees it (feature `avian`): the feet placed with
//! avian's spatial queries, so a game with physics keeps no second copy of its level.
//!
//! Insert [`AvianGround`] as a resource and the plugin solves every character against the
//! colliders its filter lets through (box casts for the foot sweeps, rays for the reactive
//! traces), instead of the [`FootIkGround`](crate::FootIkGround) meshes. Keep the characters'
//! own colliders out of the filter (a collision layer of their own), or the feet land on the
//! capsule.
//!
//! ```no_run
//! use avian3d::prelude::*;
//! use bevy_app::prelude::*;
//! use predict_bevy::{AvianGround, PredictFootIkPlugin};
//!
//! #[derive(PhysicsLayer, Default)]
//! enum Layer {
//!     #[default]
//!     Level,
//!     Characters,
//! }
//!
//! App::new() /* DefaultPlugins, PhysicsPlugins::default(), … */
//!     .add_plugins(PredictFootIkPlugin)
//!     .insert_resource(AvianGround::new(SpatialQueryFilter::from_mask(Layer::Level)));
//! ```
//!
//! What avian answers differs from [`TriangleTerrain`](predict_core::terrain::TriangleTerrain)'s
//! exact queries only by parry's tolerances (within a millimetre on the same triangles; the
//! tests hold it to that). A hit on a triangle mesh collider names the triangle (its index in
//! that collider; on an edge shared by two, either) and tells a back face from a front one; on
//! any other collider the triangle is 0 and only a query that starts inside it meets a back
//! face.

use std::cell::RefCell;

/// The avian3d this feature builds on (its prelude names the colliders and filters).
pub use avian3d;

use avian3d::parry::query::PointQuery as _;
use avian3d::prelude::{
    Collider, Position, Rotation, ShapeCastConfig, ShapeHitData, SpatialQuery, SpatialQueryFilter,
};
use bevy_ecs::prelude::*;
use bevy_math::Dir3;
use predict_core::glam::Vec3;
use predict_core::terrain::{BoxSweep, HitStatus, Ray, RayHit, SweepHit, Terrain, TerrainError};

use crate::solve::Solving;

/// Places the plugin's feet on avian3d's colliders: insert it as a resource (feature `avian`).
/// While it is in the world, the [`FootIkGround`](crate::FootIkGround) meshes are not used.
#[derive(Resource, Clone, Debug, Default)]
pub struct AvianGround {
    /// Which colliders are ground (collision layers, excluded entities). The default lets every
    /// collider through, the characters' own too.
    pub filter: SpatialQueryFilter,
}

impl AvianGround {
    /// The colliders `filter` lets through are the ground.
    #[must_use]
    pub fn new(filter: SpatialQueryFilter) -> Self {
        Self { filter }
    }
}

/// The colliders' poses and shapes, which [`AvianTerrain`] reads to name a mesh hit's triangle.
pub type AvianColliders<'w, 's> =
    Query<'w, 's, (&'static Position, &'static Rotation, &'static Collider)>;

/// predict-core's [`Terrain`] answered by avian3d's [`SpatialQuery`]: what the plugin solves on
/// under [`AvianGround`], and what a game's own system can hand to predict-core directly.
pub struct AvianTerrain<'a, 'w, 's> {
    query: &'a SpatialQuery<'w, 's>,
    colliders: &'a AvianColliders<'w, 's>,
    filter: &'a SpatialQueryFilter,
}

impl<'a, 'w, 's> AvianTerrain<'a, 'w, 's> {
    /// The colliders `filter` lets through, as `query` and `colliders` see them.
    #[must_use]
    pub fn new(
        query: &'a SpatialQuery<'w, 's>,
        colliders: &'a AvianColliders<'w, 's>,
        filter: &'a SpatialQueryFilter,
    ) -> Self {
        Self {
            query,
            colliders,
            filter,
        }
    }

    /// The triangle of a mesh collider at `point` (world space, on its surface): its index and
    /// its face normal (by its winding), world space.
    fn face(&self, entity: Entity, point: Vec3) -> Option<(u32, Vec3)> {
        let (position, rotation, collider) = self.colliders.get(entity).ok()?;
        let mesh = collider.shape_scaled().as_trimesh()?;
        let local = rotation.0.inverse() * (point - position.0);
        let (projection, _) = mesh.project_local_point_and_get_feature(local);
        let id = projection.subshape;
        if id as usize >= mesh.num_triangles() {
            return None;
        }
        let t = mesh.triangle(id);
        Some((id, rotation.0 * (t.b - t.a).cross(t.c - t.a)))
    }

    fn sweep_hit(&self, hit: &ShapeHitData, direction: Vec3) -> SweepHit {
        let face = self.face(hit.entity, hit.point1);
        let status = if hit.distance <= 0.0 {
            HitStatus::StartInside
        } else if face.is_some_and(|(_, n)| n.dot(direction) > 0.0) {
            HitStatus::BackFace
        } else {
            HitStatus::Clear
        };
        let mut normal = hit.normal1.normalize_or(-direction);
        if normal.dot(direction) > 0.0 {
            normal = -normal;
        }
        SweepHit {
            time_of_impact: hit.distance,
            point: hit.point1,
            normal,
            triangle: face.map_or(0, |(id, _)| id),
            status,
        }
    }
}

/// Boxes of the sizes last swept, kept per thread: a box cast needs a collider, and the
/// predictor sweeps few sizes (each foot's box, its flat sole), so casts allocate only for a
/// size not seen lately.
const BOX_CACHE: usize = 8;

/// The slot replaced next, and each box's half extents (as bits) with its collider.
type BoxCache = (usize, Vec<([u32; 3], Collider)>);

thread_local! {
    static BOXES: RefCell<BoxCache> = const { RefCell::new((0, Vec::new())) };
}

/// `f` with a box collider of these half extents.
fn with_box<R>(half_extents: Vec3, f: impl FnOnce(&Collider) -> R) -> R {
    let key = half_extents.to_array().map(f32::to_bits);
    BOXES.with(|cell| {
        let mut cache = cell.borrow_mut();
        let (next, boxes) = &mut *cache;
        let i = if let Some(i) = boxes.iter().position(|(k, _)| *k == key) {
            i
        } else {
            let size = 2.0 * half_extents;
            let collider = Collider::cuboid(size.x, size.y, size.z);
            if boxes.len() < BOX_CACHE {
                boxes.push((key, collider));
                boxes.len() - 1
            } else {
                let i = *next;
                *next = (i + 1) % BOX_CACHE;
                boxes[i] = (key, collider);
                i
            }
        };
        f(&boxes[i].1)
    })
}

impl Terrain for AvianTerrain<'_, '_, '_> {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        let direction = sweep.validated()?;
        let dir = Dir3::new_unchecked(direction);
        let config = ShapeCastConfig {
            max_distance: sweep.max_distance,
            target_distance: 0.0,
            compute_contact_on_penetration: true,
            ignore_origin_penetration: false,
        };
        let hit = with_box(sweep.half_extents, |shape| {
            self.query.cast_shape(
                shape,
                sweep.center,
                sweep.rotation,
                dir,
                &config,
                self.filter,
            )
        });
        Ok(hit.map(|h| self.sweep_hit(&h, direction)))
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        let direction = ray.validated()?;
        let dir = Dir3::new_unchecked(direction);
        let Some(hit) = self
            .query
            .cast_ray(ray.origin, dir, ray.max_distance, false, self.filter)
        else {
            return Ok(None);
        };
        let point = ray.origin + direction * hit.distance;
        let face = self.face(hit.entity, point);
        let back_face = match face {
            Some((_, n)) => n.dot(direction) > 0.0,
            // A convex collider's outward normal along the ray: met from inside.
            None => hit.normal.dot(direction) > 0.0,
        };
        let mut normal = hit.normal.normalize_or(-direction);
        if normal.dot(direction) > 0.0 {
            normal = -normal;
        }
        Ok(Some(RayHit {
            distance: hit.distance,
            point,
            normal,
            triangle: face.map_or(0, |(id, _)| id),
            back_face,
        }))
    }
}

/// Solves every character, in parallel, on the colliders [`AvianGround`] lets through.
#[allow(clippy::needless_pass_by_value)] // a Bevy system's parameters
pub(crate) fn solve_characters_avian(
    mut solving: Solving,
    ground: Res<AvianGround>,
    spatial: SpatialQuery,
    colliders: AvianColliders,
) {
    let terrain = AvianTerrain::new(&spatial, &colliders, &ground.filter);
    solving.solve_all(Some(&terrain));
}
