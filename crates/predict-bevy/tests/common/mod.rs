//! The generated biped in a headless Bevy app, shared by the tests and the benchmark.
#![allow(dead_code, unreachable_pub)] // each user takes what it needs

use core::time::Duration;

use bevy_animation::animation_curves::{AnimatableCurve, AnimatableKeyframeCurve};
use bevy_animation::graph::{AnimationGraph, AnimationGraphHandle, AnimationNodeIndex};
use bevy_animation::{
    AnimatedBy, AnimationClip, AnimationPlayer, AnimationPlugin, AnimationTargetId, animated_field,
};
use bevy_app::{App, TaskPoolPlugin};
use bevy_asset::{AssetApp, AssetPlugin, Assets, RenderAssetUsages};
use bevy_ecs::prelude::*;
use bevy_mesh::{Indices, Mesh, Mesh3d, PrimitiveTopology};
use bevy_time::{TimePlugin, TimeUpdateStrategy};
use bevy_transform::TransformPlugin;
use bevy_transform::components::Transform;
use predict_bevy::predict_core::clip::Clip;
use predict_bevy::predict_core::glam::Vec3;
use predict_bevy::{
    BakedClip, CharacterMotion, FootIkCharacter, FootIkGround, PredictFootIkPlugin,
};
use predict_eval::character_glb::{JOINTS, PARENTS, joint_locals};
use predict_eval::scenes::Scene;
use predict_eval::sim::Character;

pub const FPS: f64 = 60.0;

/// The app: time stepped by 1/60 s per update, assets, transforms, animation, the plugin.
pub fn app() -> App {
    app_with(AssetPlugin::default())
}

/// [`app`] with these asset settings.
pub fn app_with(assets: AssetPlugin) -> App {
    app_configured(TaskPoolPlugin::default(), assets, true)
}

/// The app with these task pools and asset settings, with the plugin or without it.
pub fn app_configured(tasks: TaskPoolPlugin, assets: AssetPlugin, foot_ik: bool) -> App {
    let mut app = App::new();
    app.add_plugins((tasks, TimePlugin, TransformPlugin, assets, AnimationPlugin))
        .init_asset::<Mesh>()
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
            1.0 / FPS,
        )));
    if foot_ik {
        app.add_plugins(PredictFootIkPlugin);
    } else {
        // The clips and the ground's marks exist either way.
        app.init_asset::<BakedClip>();
    }
    app
}

/// The scene's triangles as a mesh entity under an entity marked as ground (as a level's scene
/// root is): the mark passes to the mesh.
pub fn spawn_ground(app: &mut App, scene: &Scene) {
    let positions: Vec<[f32; 3]> = scene.vertices.iter().map(|v| v.to_array()).collect();
    let indices: Vec<u32> = scene.triangles.iter().flatten().copied().collect();
    let mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_indices(Indices::U32(indices));
    let handle = app.world_mut().resource_mut::<Assets<Mesh>>().add(mesh);
    let level = app
        .world_mut()
        .spawn((Transform::IDENTITY, FootIkGround))
        .id();
    app.world_mut()
        .spawn((Mesh3d(handle), Transform::IDENTITY, ChildOf(level)));
}

/// One baked clip of the generated biped as a Bevy clip: every joint's translation keyed at
/// 60 Hz (the joints are never rotated), as the committed character GLB holds it.
pub fn bevy_clip(c: &Character, clip: &Clip, targets: &[AnimationTargetId]) -> AnimationClip {
    let mut out = AnimationClip::default();
    let keys = (clip.length() * 60.0).round() as usize;
    let samples: Vec<(f32, [Vec3; 11])> = (0..=keys)
        .map(|k| {
            let t = clip.length() * k as f32 / keys as f32;
            (t, joint_locals(&c.rig, clip, t))
        })
        .collect();
    for (j, target) in targets.iter().enumerate() {
        let curve = AnimatableKeyframeCurve::new(samples.iter().map(|(t, l)| (*t, l[j])))
            .expect("keys in order");
        out.add_curve_to_target(
            *target,
            AnimatableCurve::new(animated_field!(Transform::translation), curve),
        );
    }
    out.set_duration(clip.length());
    out
}

pub struct Biped {
    pub character: Entity,
    pub joints: Vec<Entity>,
    pub walk: AnimationNodeIndex,
    pub run: AnimationNodeIndex,
}

/// The biped's skeleton under a character entity that holds its animation player, its walk
/// and run in an animation graph, and the plugin's component naming their baked clips.
pub fn spawn_biped(app: &mut App, c: &Character) -> Biped {
    // Each joint's target id: its names from the hips down.
    let mut paths: Vec<Vec<&str>> = Vec::new();
    for j in 0..JOINTS.len() {
        let mut path = match PARENTS[j] {
            0 => Vec::new(),
            p => paths[p - 1].clone(),
        };
        path.push(JOINTS[j]);
        paths.push(path);
    }
    let targets: Vec<AnimationTargetId> = paths
        .iter()
        .map(|p| AnimationTargetId::from_iter(p.iter()))
        .collect();
    let world = app.world_mut();
    let (walk_clip, run_clip) = {
        let mut clips = world.resource_mut::<Assets<AnimationClip>>();
        (
            clips.add(bevy_clip(c, &c.walk, &targets)),
            clips.add(bevy_clip(c, &c.run, &targets)),
        )
    };
    let mut graph = AnimationGraph::new();
    let walk = graph.add_clip(walk_clip, 1.0, graph.root);
    let run = graph.add_clip(run_clip, 1.0, graph.root);
    let graph = world.resource_mut::<Assets<AnimationGraph>>().add(graph);
    let (walk_baked, run_baked) = {
        let mut baked = world.resource_mut::<Assets<BakedClip>>();
        (
            baked.add(BakedClip(c.walk.clone())),
            baked.add(BakedClip(c.run.clone())),
        )
    };
    let character = world
        .spawn((
            Transform::IDENTITY,
            AnimationPlayer::default(),
            AnimationGraphHandle(graph),
            FootIkCharacter::new(vec![(walk, walk_baked), (run, run_baked)]),
            CharacterMotion::default(),
        ))
        .id();
    let rest = joint_locals(&c.rig, &c.idle, 0.0);
    let mut joints = Vec::new();
    for j in 0..JOINTS.len() {
        let parent = match PARENTS[j] {
            0 => character,
            p => joints[p - 1],
        };
        let e = world
            .spawn((
                Name::new(JOINTS[j]),
                Transform::from_translation(rest[j]),
                targets[j],
                AnimatedBy(character),
                ChildOf(parent),
            ))
            .id();
        joints.push(e);
    }
    Biped {
        character,
        joints,
        walk,
        run,
    }
}

/// The scene's triangles as an avian3d static trimesh collider, the physics plugins, and the
/// plugin told to stand the feet on the physics world (`AvianGround`, every collider).
pub fn spawn_avian_ground(app: &mut App, scene: &Scene) {
    use predict_bevy::AvianGround;
    use predict_bevy::avian::avian3d::prelude::{Collider, PhysicsPlugins, RigidBody};
    app.add_plugins(PhysicsPlugins::default())
        .insert_resource(AvianGround::default());
    app.world_mut().spawn((
        RigidBody::Static,
        Collider::trimesh(scene.vertices.clone(), scene.triangles.clone()),
        Transform::IDENTITY,
    ));
}
