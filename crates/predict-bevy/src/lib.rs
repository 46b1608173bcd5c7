//! Predictive foot IK for Bevy 0.20.
//!
//! Add [`PredictFootIkPlugin`], mark the ground's mesh entities [`FootIkGround`], and give a
//! character a [`FootIkCharacter`] naming which baked clip (`curve-bake`'s `.clip.json` or
//! `.clip.bin`, loaded as a [`BakedClip`]) each of its animation graph's nodes plays. Every
//! frame, after Bevy's animation (`AnimationSystems`) and before transform propagation, the
//! plugin reads each playing animation's own time, speed and weight from the character's
//! `AnimationPlayer`, the character's transform and velocity and the legs as the animation
//! posed them, predicts each lifting foot's landing and swing over the ground ahead
//! (`predict_core`), and writes the legs' joints (two-bone IK, the foot tilted to the ground)
//! and the pelvis offset into their local transforms.
//!
//! ```no_run
//! use bevy_app::prelude::*;
//! use bevy_asset::AssetServer;
//! use bevy_animation::graph::AnimationNodeIndex;
//! use bevy_ecs::prelude::*;
//! use predict_bevy::{FootIkCharacter, PredictFootIkPlugin};
//!
//! fn spawn(mut commands: Commands, assets: Res<AssetServer>, walk: Res<WalkNode>) {
//!     commands.spawn(FootIkCharacter::new(vec![
//!         (walk.0, assets.load("baked/Walk_F.clip.json")),
//!     ]));
//! }
//! # #[derive(Resource)] struct WalkNode(AnimationNodeIndex);
//! # fn main() {
//! App::new() /* DefaultPlugins, or the asset, transform and animation plugins */
//!     .add_plugins(PredictFootIkPlugin)
//!     .add_systems(Startup, spawn);
//! # }
//! ```
//!
//! Conventions: the character entity's origin is on the ground under it, and its baked clips
//! were baked from this character (`curve-bake bake`, with `--unit` the scale the character is
//! spawned at when it is scaled). Its model faces +Z (glTF's convention) unless
//! [`FootIkCharacter::forward`] says −Z (Bevy's `Transform::forward`). The legs are found by
//! name (as `curve-bake` finds them) unless [`FootIkCharacter::rig`] gives them.
#![warn(missing_docs)]

#[cfg(feature = "avian")]
pub mod avian;
mod clip_asset;
#[cfg(feature = "gizmos")]
pub mod gizmos;
mod ground;
mod rig;
mod solve;

use bevy_animation::graph::AnimationNodeIndex;
use bevy_app::{AnimationSystems, App, Plugin, PostUpdate};
use bevy_asset::{AssetApp, Handle};
use bevy_ecs::prelude::*;
use bevy_transform::TransformSystems;
use predict_core::config::PredictConfig;
use predict_core::glam::Vec3;
pub use predict_core::predict::TrajectoryPoint;

#[cfg(feature = "avian")]
pub use avian::{AvianGround, AvianTerrain};
pub use clip_asset::{BakedClip, BakedClipError, BakedClipLoader, clip_from_bytes};
pub use ground::{FootIkGround, GroundTerrain};
pub use predict_core;
pub use rig::{FootIkRig, LegJoints};
pub use solve::{FootIkSetupError, FootIkSolver};

/// Which way a character's model faces in its own space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ModelForward {
    /// +Z: glTF's convention, and every glTF character Bevy loads.
    #[default]
    PlusZ,
    /// −Z: Bevy's `Transform::forward` (a model turned to face it).
    MinusZ,
}

/// Where the solver takes the character's root to be when a swinging foot lands.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum RootSource {
    /// On at the character's current velocity and rate of turn.
    #[default]
    Velocity,
    /// Along the playing clips' own root motion (for characters moved by root motion).
    RootMotion,
    /// Along the character's [`CharacterTrajectory`] (a gameplay or motion-matching
    /// trajectory the game sets); on at the velocity while it has no point.
    Trajectory,
}

/// A character whose feet the plugin places.
#[derive(Component, Clone, Debug)]
pub struct FootIkCharacter {
    /// Which baked clip each animation graph node plays. Animations of nodes not named here
    /// (upper-body layers, idles that were not baked) are not read.
    pub clips: Vec<(AnimationNodeIndex, Handle<BakedClip>)>,
    /// The predictor's configuration; `None` sizes the defaults to the character's legs (the
    /// ankle's height above the sole, each foot's own, from the pose the character is first
    /// seen in).
    pub config: Option<PredictConfig>,
    /// The entity holding the `AnimationPlayer` (and its `AnimationGraphHandle`); `None`: the
    /// character itself or its first descendant with one.
    pub player: Option<Entity>,
    /// The joints; `None`: found by name among the descendants.
    pub rig: Option<FootIkRig>,
    /// Which way the model faces.
    pub forward: ModelForward,
    /// Where the root is predicted to be at each landing.
    pub root_source: RootSource,
    /// How much of the solved pose is shown: 0 the animation as it is, 1 the feet placed.
    pub weight: f32,
}

impl FootIkCharacter {
    /// A character playing these baked clips, every other setting at its default.
    #[must_use]
    pub fn new(clips: Vec<(AnimationNodeIndex, Handle<BakedClip>)>) -> Self {
        Self {
            clips,
            config: None,
            player: None,
            rig: None,
            forward: ModelForward::PlusZ,
            root_source: RootSource::Velocity,
            weight: 1.0,
        }
    }
}

/// The character's motion, when the game knows it (a character controller's velocity); without
/// it the plugin derives it from the character's transform, frame to frame.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct CharacterMotion {
    /// Linear velocity, world space, metres per second.
    pub velocity: Vec3,
    /// Rate of turn about +Y, radians per second.
    pub yaw_rate: f32,
}

/// Where the game will move the character: its future trajectory, as a gameplay system or
/// motion matching plans it, read when [`FootIkCharacter::root_source`] is
/// [`RootSource::Trajectory`]. Set it each frame, before `PostUpdate`.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct CharacterTrajectory {
    /// Points ahead, in increasing time: `time` seconds from this frame, `position` the
    /// character entity's translation then (world space), `yaw` its rotation about +Y then
    /// (radians, 0 for the identity rotation, as `Transform::rotation`'s yaw), whichever way
    /// its model faces.
    pub points: Vec<TrajectoryPoint>,
}

/// The plugin's systems, in `PostUpdate`.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FootIkSystems {
    /// New characters' joints found and solvers made.
    Prepare,
    /// Every character solved (in parallel) and its legs and pelvis posed: after
    /// `AnimationSystems`, before `TransformSystems::Propagate`.
    Solve,
    /// The ground rebuilt from changed [`FootIkGround`] meshes, after propagation.
    Ground,
}

/// Every character solved on the ground's meshes, or (feature `avian`) on the physics world
/// while [`AvianGround`] is a resource.
fn solve_system() -> bevy_ecs::schedule::ScheduleConfigs<bevy_ecs::system::ScheduleSystem> {
    #[cfg(feature = "avian")]
    {
        use bevy_ecs::schedule::common_conditions::{not, resource_exists};
        (
            solve::solve_characters.run_if(not(resource_exists::<AvianGround>)),
            avian::solve_characters_avian.run_if(resource_exists::<AvianGround>),
        )
            .into_configs()
    }
    #[cfg(not(feature = "avian"))]
    solve::solve_characters.into_configs()
}

/// Predictive foot IK for every [`FootIkCharacter`]; see the crate's documentation. Needs
/// Bevy's asset, transform and animation plugins (and a time plugin) in the app.
#[derive(Clone, Copy, Debug, Default)]
pub struct PredictFootIkPlugin;

impl Plugin for PredictFootIkPlugin {
    fn build(&self, app: &mut App) {
        app.init_asset::<BakedClip>()
            .init_asset_loader::<BakedClipLoader>()
            .init_resource::<GroundTerrain>()
            .configure_sets(
                PostUpdate,
                (
                    FootIkSystems::Prepare.before(AnimationSystems),
                    FootIkSystems::Solve
                        .after(AnimationSystems)
                        .before(TransformSystems::Propagate),
                    FootIkSystems::Ground.after(TransformSystems::Propagate),
                ),
            )
            .add_systems(
                PostUpdate,
                (
                    solve::prepare_characters.in_set(FootIkSystems::Prepare),
                    (solve_system(), solve::pose_joints)
                        .chain()
                        .in_set(FootIkSystems::Solve),
                    (ground::inherit_ground, ground::rebuild_ground)
                        .chain()
                        .in_set(FootIkSystems::Ground),
                ),
            );
    }

    fn finish(&self, app: &mut App) {
        // Drawn only where the app draws gizmos (DefaultPlugins has GizmoPlugin).
        #[cfg(feature = "gizmos")]
        if app.is_plugin_added::<bevy_gizmos::GizmoPlugin>() {
            use bevy_gizmos::AppGizmoBuilder as _;
            app.init_gizmo_group::<gizmos::FootIkGizmos>()
                .add_systems(PostUpdate, gizmos::draw.after(FootIkSystems::Solve));
        }
        #[cfg(not(feature = "gizmos"))]
        let _ = app;
    }
}
