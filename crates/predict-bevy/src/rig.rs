//! Which entities are the pelvis and each leg's joints, and the leg chain read from the local
//! transforms (after animation, before transform propagation).

use bevy_ecs::entity::Entity;
use bevy_ecs::hierarchy::Children;
use bevy_ecs::name::Name;
use bevy_ecs::query::QueryFilter;
use bevy_ecs::system::Query;
use predict_core::glam::{Quat, Vec3};

/// One leg's joints. The toe is optional: without one, a point ahead of the ankle, fixed in
/// the ankle's frame as the rest pose has it, stands for the ball of the foot (as `curve-bake`
/// derives it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LegJoints {
    /// The upper leg (thigh) joint.
    pub hip: Entity,
    /// The knee (lower leg) joint.
    pub knee: Entity,
    /// The ankle (foot) joint.
    pub ankle: Entity,
    /// The toe (ball) joint, if the skeleton has one.
    pub toe: Option<Entity>,
}

/// The joints the plugin reads and poses: the pelvis and the legs in the baked clips' foot
/// order (left, right; a quadruped's hind legs, then its front legs).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FootIkRig {
    /// The pelvis (hips): moved by the pelvis offset.
    pub pelvis: Entity,
    /// The legs.
    pub legs: Vec<LegJoints>,
}

impl FootIkRig {
    /// Finds the pelvis and both legs among `root`'s descendants by their [`Name`]s, with the
    /// detection `curve-bake` bakes by (`Foot_L`/`Toes_L`, `mixamorig:LeftFoot`, `FootL`,
    /// numbered chains, the upper legs' shared parent as the pelvis, …).
    ///
    /// # Errors
    /// A message naming the role no joint was found for and listing the names found.
    pub fn detect<F: QueryFilter>(
        root: Entity,
        children: &Query<&Children>,
        names: &Query<&Name, F>,
    ) -> Result<Self, String> {
        // Every named descendant, depth first, with its nearest named ancestor's index.
        let mut found: Vec<(Entity, String, Option<usize>)> = Vec::new();
        let mut stack: Vec<(Entity, Option<usize>)> = vec![(root, None)];
        while let Some((e, parent)) = stack.pop() {
            let me = match names.get(e) {
                Ok(name) if e != root => {
                    found.push((e, name.as_str().to_string(), parent));
                    Some(found.len() - 1)
                }
                _ => parent,
            };
            if let Ok(kids) = children.get(e) {
                for &k in kids.iter().rev() {
                    stack.push((k, me));
                }
            }
            if found.len() > 100_000 {
                return Err("more than 100,000 named entities under the character".into());
            }
        }
        let list: Vec<&str> = found.iter().map(|(_, n, _)| n.as_str()).collect();
        let parents: Vec<Option<usize>> = found.iter().map(|(_, _, p)| *p).collect();
        let map = curve_bake::bones::BoneMap::detect_with_parents(
            &list,
            Some(&parents),
            std::path::Path::new("the character"),
        )
        .map_err(|e| e.to_string())?;
        let at = |i: usize| found[i].0;
        Ok(Self {
            pelvis: at(map.pelvis),
            legs: map
                .feet
                .iter()
                .map(|f| LegJoints {
                    hip: at(f.hip),
                    knee: at(f.knee),
                    ankle: at(f.ankle),
                    toe: f.toe.map(at),
                })
                .collect(),
        })
    }
}

/// One leg as the animation posed it this frame, model space.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LegChain {
    pub(crate) hip: Vec3,
    pub(crate) knee: Vec3,
    pub(crate) ankle: Vec3,
    pub(crate) toe: Vec3,
    /// Model-space rotations of the hip's, knee's and ankle's parents and of the ankle.
    pub(crate) hip_parent: Quat,
    pub(crate) knee_parent: Quat,
    pub(crate) ankle_parent: Quat,
    pub(crate) ankle_rotation: Quat,
}
