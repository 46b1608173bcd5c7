//! The terrain the feet are placed on: the triangles of every mesh entity marked
//! [`FootIkGround`], in world space, in predict-core's BVH, rebuilt when one of them changes.

use bevy_asset::{AssetEvent, Assets};
use bevy_ecs::hierarchy::{ChildOf, Children};
use bevy_ecs::prelude::*;
use bevy_mesh::{Indices, Mesh, Mesh3d, PrimitiveTopology, VertexAttributeValues};
use bevy_transform::components::GlobalTransform;
use predict_core::glam::Vec3;
use predict_core::terrain::TriangleTerrain;

/// Marks ground the feet stand on: a mesh entity (one with [`Mesh3d`]), or an entity whose
/// descendants' meshes are all ground (a level's `WorldAssetRoot`: its meshes are marked as they
/// spawn). The meshes must stay readable in the main world (`RenderAssetUsages::MAIN_WORLD`,
/// which Bevy's glTF loader and `Mesh::new(…, RenderAssetUsages::default())` give).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct FootIkGround;

/// Marks every mesh under a [`FootIkGround`] entity as ground too: meshes spawned under one
/// (a scene still spawning), and the meshes already under an entity newly marked.
#[allow(clippy::type_complexity)] // a Bevy system's parameters
pub(crate) fn inherit_ground(
    mut commands: Commands,
    new_meshes: Query<Entity, (Added<Mesh3d>, Without<FootIkGround>)>,
    new_grounds: Query<Entity, Added<FootIkGround>>,
    parents: Query<&ChildOf>,
    children: Query<&Children>,
    grounds: Query<(), With<FootIkGround>>,
    meshes: Query<(), (With<Mesh3d>, Without<FootIkGround>)>,
) {
    for mesh in &new_meshes {
        if parents.iter_ancestors(mesh).any(|a| grounds.contains(a)) {
            commands.entity(mesh).insert(FootIkGround);
        }
    }
    for root in &new_grounds {
        for e in children.iter_descendants(root) {
            if meshes.contains(e) {
                commands.entity(e).insert(FootIkGround);
            }
        }
    }
}

/// The terrain the plugin's characters are placed on: built from the [`FootIkGround`] meshes
/// (world space, after transform propagation) and rebuilt in `PostUpdate` whenever one of them
/// is added, moved, removed or its mesh changes; or set by the game with [`set`](Self::set)
/// (then the marked meshes are not read until [`follow_meshes`](Self::follow_meshes)).
#[derive(Resource, Default)]
pub struct GroundTerrain {
    terrain: Option<TriangleTerrain>,
    fixed: bool,
    builds: u64,
    problem: Option<String>,
}

impl GroundTerrain {
    /// The terrain, once there is one.
    #[must_use]
    pub fn terrain(&self) -> Option<&TriangleTerrain> {
        self.terrain.as_ref()
    }

    /// Uses `terrain` and stops following the marked meshes.
    pub fn set(&mut self, terrain: TriangleTerrain) {
        self.terrain = Some(terrain);
        self.fixed = true;
        self.builds += 1;
    }

    /// Follows the [`FootIkGround`] meshes again (rebuilt next frame).
    pub fn follow_meshes(&mut self) {
        self.fixed = false;
    }

    /// How many times the terrain was built or set.
    #[must_use]
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Why the last build from the meshes failed (a mesh without positions, or no triangles
    /// at all), naming the entity; `None` after a good build.
    #[must_use]
    pub fn problem(&self) -> Option<&str> {
        self.problem.as_deref()
    }
}

/// Appends `mesh`'s triangles, placed by `at`, to `vertices` and `triangles`.
fn append(
    mesh: &Mesh,
    at: &GlobalTransform,
    vertices: &mut Vec<Vec3>,
    triangles: &mut Vec<[u32; 3]>,
) -> Result<(), &'static str> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err("its mesh is not a triangle list");
    }
    let positions = match mesh.try_attribute_option(Mesh::ATTRIBUTE_POSITION) {
        Ok(Some(VertexAttributeValues::Float32x3(p))) => p,
        Ok(_) => return Err("its mesh has no float positions"),
        Err(_) => return Err("its mesh is not readable in the main world"),
    };
    let base = u32::try_from(vertices.len()).map_err(|_| "too many vertices")?;
    let affine = at.affine();
    vertices.extend(
        positions
            .iter()
            .map(|p| affine.transform_point3(Vec3::from(*p))),
    );
    let count = positions.len();
    let mut push = |a: usize, b: usize, c: usize| {
        if a < count && b < count && c < count {
            // `count` fitted in u32 above with the vertices before it.
            triangles.push([base + a as u32, base + b as u32, base + c as u32]);
        }
    };
    match mesh.try_indices_option() {
        Ok(Some(Indices::U16(i))) => {
            for t in i.chunks_exact(3) {
                push(t[0].into(), t[1].into(), t[2].into());
            }
        }
        Ok(Some(Indices::U32(i))) => {
            for t in i.chunks_exact(3) {
                push(t[0] as usize, t[1] as usize, t[2] as usize);
            }
        }
        Ok(None) => {
            for k in (0..count / 3).map(|k| 3 * k) {
                push(k, k + 1, k + 2);
            }
        }
        Err(_) => return Err("its mesh's indices are not readable in the main world"),
    }
    Ok(())
}

/// Rebuilds [`GroundTerrain`] from the [`FootIkGround`] meshes when any of them changed.
#[allow(clippy::type_complexity, clippy::needless_pass_by_value)] // a Bevy system's parameters
pub(crate) fn rebuild_ground(
    mut ground: ResMut<GroundTerrain>,
    meshes: Res<Assets<Mesh>>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    grounds: Query<(Entity, &Mesh3d, &GlobalTransform), With<FootIkGround>>,
    changed: Query<
        (),
        (
            With<FootIkGround>,
            With<Mesh3d>,
            Or<(
                Changed<Mesh3d>,
                Changed<GlobalTransform>,
                Added<FootIkGround>,
            )>,
        ),
    >,
    mut removed: RemovedComponents<FootIkGround>,
) {
    let ours = |id| grounds.iter().any(|(_, m, _)| m.id() == id);
    let mesh_changed = mesh_events.read().any(|e| match e {
        AssetEvent::Added { id }
        | AssetEvent::Modified { id }
        | AssetEvent::LoadedWithDependencies { id } => ours(*id),
        _ => false,
    });
    let any_removed = removed.read().count() > 0;
    if ground.fixed || !(mesh_changed || any_removed || !changed.is_empty()) {
        return;
    }
    let (mut vertices, mut triangles) = (Vec::new(), Vec::new());
    let mut problem = None;
    for (entity, mesh, at) in &grounds {
        let Some(mesh) = meshes.get(&mesh.0) else {
            // Not loaded yet: its load's event rebuilds.
            continue;
        };
        if let Err(why) = append(mesh, at, &mut vertices, &mut triangles) {
            problem = Some(format!("ground entity {entity}: {why}"));
        }
    }
    match TriangleTerrain::new(vertices, triangles) {
        Ok(terrain) => {
            ground.terrain = Some(terrain);
            ground.builds += 1;
        }
        Err(e) => {
            ground.terrain = None;
            problem.get_or_insert_with(|| format!("the ground meshes give no terrain: {e}"));
        }
    }
    ground.problem = problem;
}
