//! Triangle storage and prepared queries shared by the BVH and the brute-force terrain.

use alloc::vec::Vec;

use glam::{Mat3, Vec3};

use super::TerrainError;
use super::narrow::{self, LocalHit, Tri};
use super::query::{BoxSweep, HitStatus, ProfileHit, Ray, RayHit, is_vertical};

/// Vertices and counter-clockwise triangles, validated.
#[derive(Clone, Debug, Default)]
pub(crate) struct Mesh {
    pub(crate) vertices: Vec<Vec3>,
    pub(crate) triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Validates the input and drops degenerate triangles; returns how many were dropped.
    pub(crate) fn new(
        vertices: Vec<Vec3>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<(Self, usize), TerrainError> {
        if vertices.len() > u32::MAX as usize || triangles.len() > u32::MAX as usize {
            return Err(TerrainError::TooLarge);
        }
        if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(TerrainError::NonFiniteVertex { index });
        }
        let mut kept = Vec::with_capacity(triangles.len());
        let mut skipped = 0;
        for (i, t) in triangles.iter().enumerate() {
            if t.iter().any(|&v| v as usize >= vertices.len()) {
                return Err(TerrainError::IndexOutOfRange { triangle: i });
            }
            let [a, b, c] = t.map(|v| vertices[v as usize]);
            let n = (b - a).cross(c - a);
            let far = a.abs().max(b.abs()).max(c.abs()).max_element();
            if n.length_squared() > 0.0 && n.is_finite() && far <= crate::MAX_COORDINATE {
                kept.push(*t);
            } else {
                skipped += 1;
            }
        }
        Ok((
            Self {
                vertices,
                triangles: kept,
            },
            skipped,
        ))
    }

    #[inline]
    pub(crate) fn triangle(&self, i: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[i];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }
}

/// Triangles by index, world-space corners: a terrain's mesh, or a patch gathered from one.
pub(crate) trait Triangles {
    /// The corners of triangle `i`.
    fn corners(&self, i: usize) -> [Vec3; 3];
}

impl Triangles for Mesh {
    #[inline]
    fn corners(&self, i: usize) -> [Vec3; 3] {
        self.triangle(i)
    }
}

/// Whether hit `a` (time or distance, triangle index) comes before hit `b`: the nearer, and of
/// equal times the lower triangle index. Every query keeps the first hit in this order, so the
/// answer does not depend on the order triangles are met in: the BVH's traversals and the brute
/// force give the same hit, ties included.
#[inline]
pub(crate) fn first(a: (f32, u32), b: (f32, u32)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// A validated box sweep, ready to test nodes and triangles.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedSweep {
    pub(crate) origin: Vec3,
    dir: Vec3,
    inv_dir: Vec3,
    pub(crate) max_distance: f32,
    basis: Mat3,
    half: Vec3,
    /// Half extents of the box's world AABB.
    aabb_half: Vec3,
    /// Upright box moving straight down: the footprint narrow phase.
    vertical: bool,
    /// Moving straight down (upright or tilted): node tests need no slabs.
    down: bool,
    /// A flat box (no height) tilted, moving straight down: the footprint narrow phase in its
    /// level frame.
    flat: Option<narrow::FlatFrame>,
}

impl PreparedSweep {
    pub(crate) fn new(sweep: &BoxSweep) -> Result<Self, TerrainError> {
        let dir = sweep.validated()?;
        let basis = sweep.basis();
        let abs = Mat3::from_cols(basis.x_axis.abs(), basis.y_axis.abs(), basis.z_axis.abs());
        let aabb_half = abs * sweep.half_extents;
        let vertical = is_vertical(&basis, dir);
        let flat = if !vertical && dir == Vec3::NEG_Y && sweep.half_extents.y == 0.0 {
            narrow::FlatFrame::new(basis.x_axis, basis.z_axis)
        } else {
            None
        };
        Ok(Self {
            origin: sweep.center,
            dir,
            inv_dir: dir.recip(),
            max_distance: sweep.max_distance,
            basis,
            half: sweep.half_extents,
            aabb_half,
            vertical,
            down: dir == Vec3::NEG_Y,
            flat,
        })
    }

    /// Entry distance of the box's AABB into a node's bounds within `[0, limit]`, if any.
    #[inline]
    pub(crate) fn enter(&self, min: Vec3, max: Vec3, limit: f32) -> Option<f32> {
        // A hair of slack keeps the test conservative after subtracting the origin.
        let grow = self.aabb_half + Vec3::splat(1e-4);
        let lo = min - self.origin - grow;
        let hi = max - self.origin + grow;
        if self.vertical || self.down {
            // Moving down by t, the box's AABB meets [lo, hi] when its bottom −t is below hi.y
            // and its top −t above lo.y (both already grown by the half height).
            if lo.x > 0.0 || hi.x < 0.0 || lo.z > 0.0 || hi.z < 0.0 {
                return None;
            }
            let t0 = (-hi.y).max(0.0);
            let t1 = (-lo.y).min(limit);
            return (t0 <= t1).then_some(t0);
        }
        // Outside the swept bounds within `limit`: no entry (a cheaper reject than the slabs,
        // and the common one for a wide node's children off the path).
        let reach = self.dir * limit;
        if lo.cmpgt(reach.max(Vec3::ZERO)).any() || hi.cmplt(reach.min(Vec3::ZERO)).any() {
            return None;
        }
        slab(lo, hi, self.dir, self.inv_dir, limit)
    }

    /// The world bounds of the whole sweep: the box's bounds at its start and at its reach.
    pub(crate) fn swept_bounds(&self) -> (Vec3, Vec3) {
        let reach = self.dir * self.max_distance;
        (
            self.origin + reach.min(Vec3::ZERO) - self.aabb_half,
            self.origin + reach.max(Vec3::ZERO) + self.aabb_half,
        )
    }

    /// The box's horizontal axes and half extents, for testing in its own frame.
    pub(crate) fn frame(&self) -> (Vec3, Vec3, Vec3) {
        (self.basis.x_axis, self.basis.z_axis, self.half)
    }

    /// The nearest hit among `triangles` closer than `limit`, folded into `best` (lowering
    /// `limit` when one is found): the leaf test of the BVH and the whole of the brute force.
    #[inline]
    pub(crate) fn nearest_in(
        &self,
        mesh: &impl Triangles,
        triangles: core::ops::Range<usize>,
        limit: &mut f32,
        best: &mut Option<(LocalHit, u32)>,
    ) {
        if self.vertical {
            // Times of impact only; `complete` works out the contact of the one kept.
            let (ax, az) = (self.basis.x_axis, self.basis.z_axis);
            for tri in triangles {
                let t = narrow::offset(&mesh.corners(tri), self.origin);
                // The box's bottom meets the triangle's highest corner no sooner than this: the
                // narrow phase's own time (bottom − highest point over the footprint), and
                // rounded the same way, so a triangle that ties the hit kept is never below it.
                let soonest = -self.half.y - t[0].y.max(t[1].y).max(t[2].y);
                // Out of reach; or, with a hit kept, no nearer and later in the order (only a
                // nearer hit, or an equal one of a lower index, replaces it).
                if soonest > *limit
                    || (soonest == *limit && best.is_some_and(|(_, b)| tri as u32 > b))
                {
                    continue;
                }
                if let Some((toi, inside)) =
                    narrow::sweep_down_toi(&narrow::to_box_frame(&t, ax, az), self.half, *limit)
                    && best.is_none_or(|(b, bt)| first((toi, tri as u32), (b.toi, bt)))
                {
                    *limit = toi;
                    *best = Some((LocalHit::pending(toi, inside, self.half.y), tri as u32));
                }
            }
            return;
        }
        if let Some(f) = &self.flat {
            // As the upright case, in the flat box's level frame.
            for tri in triangles {
                let t = f.tri(&narrow::offset(&mesh.corners(tri), self.origin));
                let soonest = -self.half.y - t[0].y.max(t[1].y).max(t[2].y);
                if soonest > *limit
                    || (soonest == *limit && best.is_some_and(|(_, b)| tri as u32 > b))
                {
                    continue;
                }
                if let Some((toi, inside)) = narrow::sweep_down_toi(&t, self.half, *limit)
                    && best.is_none_or(|(b, bt)| first((toi, tri as u32), (b.toi, bt)))
                {
                    *limit = toi;
                    *best = Some((LocalHit::pending(toi, inside, self.half.y), tri as u32));
                }
            }
            return;
        }
        // Times of impact and normals; `complete` finds the contact point of the one kept.
        for tri in triangles {
            if let Some(h) = self.test_time(&mesh.corners(tri), *limit)
                && best.is_none_or(|(b, bt)| first((h.toi, tri as u32), (b.toi, bt)))
            {
                *limit = h.toi;
                *best = Some((h, tri as u32));
            }
        }
    }

    /// The hit [`nearest_in`](Self::nearest_in) kept, with its contact point and normal.
    #[inline]
    pub(crate) fn complete(
        &self,
        mesh: &impl Triangles,
        best: Option<(LocalHit, u32)>,
    ) -> Option<(LocalHit, u32)> {
        let (h, tri) = best?;
        if !self.vertical && self.flat.is_none() {
            let t = narrow::offset(&mesh.corners(tri as usize), self.origin);
            let point = narrow::contact_point(&t, &self.basis, self.half, self.dir * h.toi);
            return Some((LocalHit { point, ..h }, tri));
        }
        // The full test again, bounded by the time found: the same hit, with its contact (or,
        // should rounding lose it there, the hit by its time, on the face's side it found).
        let corners = mesh.corners(tri as usize);
        let full = self.test(&corners, h.toi).map_or(
            LocalHit {
                back_face: self.meets_back(&corners),
                ..h
            },
            |f| LocalHit {
                toi: h.toi,
                start_inside: h.start_inside,
                ..f
            },
        );
        Some((full, tri))
    }

    /// What [`complete`](Self::complete) reports of the hit kept, without its contact: its time,
    /// how the box met it, and its triangle (as `nearest_in` numbered it).
    #[inline]
    pub(crate) fn complete_time(
        &self,
        mesh: &impl Triangles,
        best: Option<(LocalHit, u32)>,
    ) -> Option<ProfileHit> {
        let (h, tri) = best?;
        let back_face = if self.vertical || self.flat.is_some() {
            self.meets_back(&mesh.corners(tri as usize))
        } else {
            h.back_face // the 13 axes' test found it whole
        };
        Some(ProfileHit {
            time_of_impact: h.toi,
            triangle: tri,
            status: HitStatus::of(h.start_inside, back_face),
        })
    }

    /// Whether a box moving straight down (upright, or a flat one in its level frame) meets the
    /// back of this triangle: the face's side in the frame the footprint test works in, as that
    /// test finds it.
    #[inline]
    fn meets_back(&self, corners: &[Vec3; 3]) -> bool {
        let t = narrow::offset(corners, self.origin);
        let t = match &self.flat {
            Some(f) => f.tri(&t),
            None => narrow::to_box_frame(&t, self.basis.x_axis, self.basis.z_axis),
        };
        narrow::face_normal(&t).y < 0.0
    }

    /// The narrow phase against one triangle (world-space corners).
    #[inline]
    pub(crate) fn test(&self, corners: &[Vec3; 3], limit: f32) -> Option<LocalHit> {
        let mut h = self.test_time(corners, limit)?;
        if !self.vertical && self.flat.is_none() {
            let t = narrow::offset(corners, self.origin);
            h.point = narrow::contact_point(&t, &self.basis, self.half, self.dir * h.toi);
        }
        Some(h)
    }

    /// Whether the box, moving from the origin, cannot meet the plane of triangle `t` (relative
    /// to the origin) within `limit`: the face normal is one of the separating axes, so the
    /// box's entry along it bounds the time of impact from below. A few products in world space
    /// instead of the 13 axes in the box's frame. It rejects only with a margin (1e-4 m, and
    /// 1e-5 of the magnitudes summed, dozens of times the rounding of either frame), so every
    /// triangle the full test could find within `limit` still reaches it; faces nearly parallel
    /// to the motion, and degenerate ones, never are rejected here.
    #[inline]
    fn beyond_plane(&self, t: &Tri, limit: f32) -> bool {
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        let s = self.dir.dot(n);
        let size = n.x.abs() + n.y.abs() + n.z.abs();
        if !(s.abs() > 1e-2 * size) {
            return false;
        }
        let b = &self.basis;
        let r = self.half.x * b.x_axis.dot(n).abs()
            + self.half.y * b.y_axis.dot(n).abs()
            + self.half.z * b.z_axis.dot(n).abs();
        let d = t[0].dot(n);
        let tolerance = 1e-5 * (t[0].abs().dot(n.abs()) + r);
        // Along n the box overlaps the plane while d − r <= s·time <= d + r: it enters at
        // (d − r) / s moving along n, at (d + r) / s moving against it. Compared without
        // dividing.
        let reach = (limit + 1e-4) * s;
        if s > 0.0 {
            d - r > reach + tolerance
        } else {
            d + r < reach - tolerance
        }
    }

    /// [`test`](Self::test), without the contact point for a box that is not upright and
    /// moving straight down (the search's test; see [`complete`](Self::complete)).
    #[inline]
    fn test_time(&self, corners: &[Vec3; 3], limit: f32) -> Option<LocalHit> {
        let t: Tri = narrow::offset(corners, self.origin);
        if self.vertical {
            let (ax, az) = (self.basis.x_axis, self.basis.z_axis);
            // Height reject before turning the triangle into the box frame.
            if t[0].y.max(t[1].y).max(t[2].y) < -self.half.y - limit {
                return None;
            }
            let mut h =
                narrow::sweep_down_local(&narrow::to_box_frame(&t, ax, az), self.half, limit)?;
            h.point = narrow::from_box_frame(h.point, ax, az);
            Some(h)
        } else if let Some(f) = &self.flat {
            let local = f.tri(&t);
            if local[0].y.max(local[1].y).max(local[2].y) < -self.half.y - limit {
                return None;
            }
            let mut h = narrow::sweep_down_local(&local, self.half, limit)?;
            h.point = f.world(h.point);
            // The face's own normal (the frame's shear does not keep normals), on the side the
            // box comes from; the frame keeps which side that is.
            let n = narrow::face_normal(&t).normalize_or(Vec3::Y);
            h.normal = if h.back_face { -n } else { n };
            Some(h)
        } else {
            // The swept box's world bounds against the triangle's, before the 13 axes.
            let reach = self.dir * limit;
            let lo = reach.min(Vec3::ZERO) - self.aabb_half - Vec3::splat(1e-4);
            let hi = reach.max(Vec3::ZERO) + self.aabb_half + Vec3::splat(1e-4);
            let (tlo, thi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
            if tlo.cmpgt(hi).any() || thi.cmplt(lo).any() {
                return None;
            }
            if self.beyond_plane(&t, limit) {
                return None;
            }
            narrow::sweep_box_tri_time(&t, &self.basis, self.half, self.dir, limit)
        }
    }
}

/// A validated ray.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedRay {
    origin: Vec3,
    dir: Vec3,
    inv_dir: Vec3,
    pub(crate) max_distance: f32,
    /// Straight down (`-Y`), the ground traces' case: node tests need no slabs.
    down: bool,
}

impl PreparedRay {
    pub(crate) fn new(ray: &Ray) -> Result<Self, TerrainError> {
        let dir = ray.validated()?;
        Ok(Self {
            origin: ray.origin,
            dir,
            inv_dir: dir.recip(),
            max_distance: ray.max_distance,
            down: dir == Vec3::NEG_Y,
        })
    }

    #[inline]
    pub(crate) fn enter(&self, min: Vec3, max: Vec3, limit: f32) -> Option<f32> {
        let grow = Vec3::splat(1e-4);
        let (lo, hi) = (min - self.origin - grow, max - self.origin + grow);
        if self.down {
            // Moving down by t the ray is at height −t: inside from −hi.y to −lo.y.
            if lo.x > 0.0 || hi.x < 0.0 || lo.z > 0.0 || hi.z < 0.0 {
                return None;
            }
            let (t0, t1) = ((-hi.y).max(0.0), (-lo.y).min(limit));
            return (t0 <= t1).then_some(t0);
        }
        slab(lo, hi, self.dir, self.inv_dir, limit)
    }

    /// As [`PreparedSweep::nearest_in`]: `(distance, back face, triangle)` of the nearest hit.
    #[inline]
    pub(crate) fn nearest_in(
        &self,
        mesh: &impl Triangles,
        triangles: core::ops::Range<usize>,
        limit: &mut f32,
        best: &mut Option<(f32, bool, u32)>,
    ) {
        for tri in triangles {
            if let Some((d, back)) = self.test(&mesh.corners(tri), *limit)
                && best.is_none_or(|(bd, _, bt)| first((d, tri as u32), (bd, bt)))
            {
                *limit = d;
                *best = Some((d, back, tri as u32));
            }
        }
    }

    #[inline]
    pub(crate) fn test(&self, corners: &[Vec3; 3], limit: f32) -> Option<(f32, bool)> {
        if self.down {
            return narrow::ray_down(&narrow::down_tri(corners)?, self.origin, limit);
        }
        narrow::ray_tri(&narrow::offset(corners, self.origin), self.dir, limit)
    }

    pub(crate) fn hit(
        &self,
        mesh: &impl Triangles,
        distance: f32,
        back_face: bool,
        triangle: u32,
    ) -> RayHit {
        ray_hit(mesh, self.origin, self.dir, distance, back_face, triangle)
    }
}

/// The hit of the ray from `origin` along unit `dir` at `distance` on `triangle` of `mesh`
/// ([`PreparedRay::hit`], for a ray validated already: a batch's rays straight down).
#[inline]
pub(crate) fn ray_hit(
    mesh: &impl Triangles,
    origin: Vec3,
    dir: Vec3,
    distance: f32,
    back_face: bool,
    triangle: u32,
) -> RayHit {
    let n = narrow::face_normal(&mesh.corners(triangle as usize)).normalize_or(Vec3::Y);
    RayHit {
        distance,
        point: origin + dir * distance,
        normal: if back_face { -n } else { n },
        triangle,
        back_face,
    }
}

/// Entry distance of a ray from the origin along `dir` into the box `[lo, hi]` within `[0, limit]`.
#[inline]
fn slab(lo: Vec3, hi: Vec3, dir: Vec3, inv: Vec3, limit: f32) -> Option<f32> {
    let mut t0 = 0.0f32;
    let mut t1 = limit;
    for axis in 0..3 {
        if dir[axis] == 0.0 {
            if lo[axis] > 0.0 || hi[axis] < 0.0 {
                return None;
            }
            continue;
        }
        let a = lo[axis] * inv[axis];
        let b = hi[axis] * inv[axis];
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
        if t0 > t1 {
            return None;
        }
    }
    Some(t0)
}

#[cfg(test)]
mod tests {
    use glam::Quat;

    use super::*;
    use crate::terrain::narrow::tests::uniform;

    /// The face-plane bound rejects only triangles the 13 axes find nothing on within the
    /// limit, also with the limit exactly at a hit's time (where one rounding the wrong way
    /// would lose it), and it rejects often enough to matter.
    #[test]
    fn the_plane_bound_never_rejects_a_triangle_the_full_test_finds() {
        let mut r = uniform(0x2545_f491);
        let (mut rejected, mut at_limit) = (0, 0);
        for k in 0..40_000 {
            let axis = Vec3::new(r(), r(), r()).normalize_or(Vec3::X);
            // Mostly straight down (the rest sweep's case), tilted up to ~30°; some any way.
            let dir = if k % 4 == 0 {
                Vec3::new(r(), r(), r()).normalize_or(Vec3::NEG_Y)
            } else {
                Vec3::NEG_Y
            };
            let sweep = BoxSweep {
                center: Vec3::new(r() * 50.0, r() * 5.0, r() * 50.0),
                half_extents: Vec3::new(
                    0.03 + r().abs() * 0.1,
                    0.02 + r().abs() * 0.1,
                    0.05 + r().abs() * 0.2,
                ),
                rotation: Quat::from_axis_angle(axis, r() * 0.5),
                direction: dir,
                max_distance: 0.05 + r().abs() * 1.5,
            };
            let q = PreparedSweep::new(&sweep).unwrap();
            let below = sweep.center + dir * (r().abs() * 1.6);
            let size = if k % 8 == 0 { 20.0 } else { 0.2 };
            let corners = [0, 1, 2].map(|_| below + Vec3::new(r(), r() * 0.3, r()) * size);
            let t = narrow::offset(&corners, q.origin);
            let full = |limit| narrow::sweep_box_tri_time(&t, &q.basis, q.half, q.dir, limit);
            for limit in [q.max_distance, r().abs() * q.max_distance] {
                if q.beyond_plane(&t, limit) {
                    rejected += 1;
                    assert!(
                        full(limit).is_none(),
                        "rejected a hit: {sweep:?} {corners:?} {limit}"
                    );
                }
            }
            if let Some(h) = full(q.max_distance)
                && h.toi > 0.0
            {
                at_limit += 1;
                assert!(full(h.toi).is_some());
                assert!(
                    !q.beyond_plane(&t, h.toi),
                    "rejected at its own time: {sweep:?} {corners:?}"
                );
            }
        }
        assert!(
            rejected > 5_000 && at_limit > 2_000,
            "{rejected} rejected, {at_limit} hits"
        );
    }

    /// A flat box tilted and moving straight down, tested in its level frame, finds what the
    /// 13 separating axes find: the same time of impact (to rounding), whether it starts
    /// touching, the same side of the face, and a contact on the triangle and under the
    /// rectangle at that time.
    #[test]
    fn a_flat_box_in_its_level_frame_meets_what_the_separating_axes_meet() {
        let mut r = uniform(0x9e37_79b9);
        let (mut hits, mut inside, mut tried) = (0, 0, 0);
        for k in 0..30_000 {
            let axis = Vec3::new(r(), r() * 0.2, r()).normalize_or(Vec3::X);
            let half = Vec3::new(0.03 + r().abs() * 0.1, 0.0, 0.05 + r().abs() * 0.2);
            let sweep = BoxSweep {
                center: Vec3::new(r() * 50.0, r() * 5.0, r() * 50.0),
                half_extents: half,
                // Up to about 46°, and a few upright (the footprint phase as it is).
                rotation: if k % 50 == 0 {
                    Quat::from_rotation_y(r() * 3.0)
                } else {
                    Quat::from_axis_angle(axis, r() * 0.8) * Quat::from_rotation_y(r() * 3.0)
                },
                direction: Vec3::NEG_Y,
                max_distance: 0.05 + r().abs() * 1.5,
            };
            let q = PreparedSweep::new(&sweep).unwrap();
            assert!(q.vertical || q.flat.is_some(), "{sweep:?}");
            let general = PreparedSweep {
                vertical: false,
                flat: None,
                ..q
            };
            let below = sweep.center - Vec3::Y * (r().abs() * 1.6);
            let size = if k % 8 == 0 { 2.0 } else { 0.2 };
            let corners = [0, 1, 2].map(|_| below + Vec3::new(r(), r() * 0.5, r()) * size);
            tried += 1;
            let (a, b) = (
                q.test(&corners, q.max_distance),
                general.test(&corners, q.max_distance),
            );
            let scale = 1e-4 * (1.0 + size);
            match (a, b) {
                (Some(a), Some(b)) => {
                    hits += 1;
                    inside += usize::from(a.start_inside);
                    assert!(
                        (a.toi - b.toi).abs() < scale,
                        "{} vs {}: {sweep:?} {corners:?}",
                        a.toi,
                        b.toi
                    );
                    if a.toi > scale {
                        assert_eq!(a.start_inside, b.start_inside, "{sweep:?} {corners:?}");
                        assert_eq!(a.back_face, b.back_face, "{sweep:?} {corners:?}");
                    }
                    // The contact lies on the triangle's plane and over the rectangle moved down
                    // by its time (on it, unless the box started inside).
                    let p = q.origin + a.point;
                    let n = narrow::face_normal(&corners).normalize();
                    assert!(
                        (p - corners[0]).dot(n).abs() < scale,
                        "{sweep:?} {corners:?}"
                    );
                    let frame = narrow::FlatFrame::new(q.basis.x_axis, q.basis.z_axis).unwrap();
                    let at = frame.level(p - (q.origin - Vec3::Y * a.toi));
                    assert!(
                        at.y.abs() < scale || (a.start_inside && at.y > 0.0),
                        "{sweep:?} {corners:?}"
                    );
                    assert!(at.x.abs() < half.x + scale && at.z.abs() < half.z + scale);
                }
                (None, None) => {}
                // Only a graze at the reach or a touch of an edge can fall either way.
                (Some(h), None) | (None, Some(h)) => {
                    let again = |q: &PreparedSweep| q.test(&corners, q.max_distance + scale);
                    assert!(
                        (q.max_distance - h.toi).abs() < scale
                            || (again(&q).is_some() && again(&general).is_some()),
                        "one found {h:?}, the other nothing: {sweep:?} {corners:?}"
                    );
                }
            }
        }
        assert!(
            hits > 3_000 && inside > 300,
            "{hits} hits, {inside} inside of {tried}"
        );
    }
}
