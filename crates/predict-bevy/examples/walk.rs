//! The generated biped (`assets/character/generated_biped.glb`, its clips baked in
//! `assets/character/baked/`) walking under keyboard control over a generated terrain, its feet
//! and pelvis placed by the plugin, every prediction step drawn.
//!
//! `cargo run -p predict-bevy --features example --example walk [-- TERRAIN]` (a name of
//! `assets/terrain/`, `mixed` by default). W or ↑ walks, with Shift runs; A/D or ←/→ turn; G
//! toggles the drawing; F toggles the foot IK.

use bevy::prelude::*;
use predict_bevy::gizmos::FootIkGizmos;
use predict_bevy::predict_core::glam;
use predict_bevy::predict_core::terrain::{Ray, Terrain};
use predict_bevy::{
    CharacterMotion, FootIkCharacter, FootIkGround, FootIkSetupError, FootIkSolver, GroundTerrain,
    PredictFootIkPlugin,
};

/// The animations of the character file: idle, the six walks, the six runs.
const IDLE: usize = 0;
const WALK_F: usize = 1;
const RUN_F: usize = 7;

#[derive(Resource)]
struct Biped {
    graph: Handle<AnimationGraph>,
    idle: AnimationNodeIndex,
    walk: AnimationNodeIndex,
    run: AnimationNodeIndex,
    /// The baked walk and run: their root velocity is how fast each moves the character.
    baked: [Handle<predict_bevy::BakedClip>; 2],
}

#[derive(Component)]
struct Player {
    yaw: f32,
}

fn main() {
    let terrain = std::env::args().nth(1).unwrap_or_else(|| "mixed".into());
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets").to_string();
    App::new()
        .add_plugins(DefaultPlugins.set(AssetPlugin {
            file_path: assets,
            ..default()
        }))
        .add_plugins(PredictFootIkPlugin)
        .insert_resource(TerrainName(terrain))
        .add_systems(Startup, setup)
        .add_systems(Update, (play_when_spawned, steer, follow, toggles, report))
        .run();
}

#[derive(Resource)]
struct TerrainName(String);

fn setup(
    mut commands: Commands,
    assets: Res<AssetServer>,
    mut graphs: ResMut<Assets<AnimationGraph>>,
    terrain: Res<TerrainName>,
) {
    let file = "character/generated_biped.glb";
    let clip = |i| assets.load(GltfAssetLabel::Animation(i).from_asset(file));
    let (graph, nodes) = AnimationGraph::from_clips([clip(IDLE), clip(WALK_F), clip(RUN_F)]);
    let biped = Biped {
        graph: graphs.add(graph),
        idle: nodes[0],
        walk: nodes[1],
        run: nodes[2],
        baked: [
            assets.load("character/baked/Walk_F.clip.json"),
            assets.load("character/baked/Run_F.clip.json"),
        ],
    };
    commands.spawn((
        WorldAssetRoot(assets.load(GltfAssetLabel::Scene(0).from_asset(file))),
        Transform::default(),
        FootIkCharacter::new(vec![
            (biped.walk, biped.baked[0].clone()),
            (biped.run, biped.baked[1].clone()),
        ]),
        CharacterMotion::default(),
        Player { yaw: 0.0 },
    ));
    commands.insert_resource(biped);
    commands.spawn((
        WorldAssetRoot(assets.load(format!("terrain/{}.glb#Scene0", terrain.0))),
        FootIkGround,
    ));
    commands.spawn((
        DirectionalLight {
            illuminance: 8000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(3.0, 8.0, -2.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        Camera3d::default(),
        Transform::from_xyz(-3.0, 2.0, -2.0).looking_at(Vec3::new(0.0, 0.8, 1.0), Vec3::Y),
    ));
}

/// Hands the scene's animation player the graph once the scene has spawned it.
fn play_when_spawned(
    mut commands: Commands,
    biped: Res<Biped>,
    mut players: Query<(Entity, &mut AnimationPlayer), Added<AnimationPlayer>>,
) {
    for (entity, mut player) in &mut players {
        player.play(biped.idle).repeat();
        commands
            .entity(entity)
            .insert(AnimationGraphHandle(biped.graph.clone()));
    }
}

/// The keyboard moves the character over the ground at the playing clip's speed.
fn steer(
    keys: Res<ButtonInput<KeyCode>>,
    time: Res<Time>,
    biped: Res<Biped>,
    ground: Res<GroundTerrain>,
    clips: Res<Assets<predict_bevy::BakedClip>>,
    mut character: Query<(&mut Transform, &mut CharacterMotion, &mut Player)>,
    mut players: Query<&mut AnimationPlayer>,
) {
    let Ok((mut tf, mut motion, mut player)) = character.single_mut() else {
        return;
    };
    let dt = time.delta_secs();
    let forward = keys.any_pressed([KeyCode::KeyW, KeyCode::ArrowUp]);
    let run = forward && keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    let turn = f32::from(keys.any_pressed([KeyCode::KeyA, KeyCode::ArrowLeft]))
        - f32::from(keys.any_pressed([KeyCode::KeyD, KeyCode::ArrowRight]));
    player.yaw += turn * 1.5 * dt;
    let speed_of = |k: usize| {
        clips
            .get(&biped.baked[k])
            .map_or(0.0, |c| c.0.root_velocity.length())
    };
    let speed = match (forward, run) {
        (true, true) => speed_of(1),
        (true, false) => speed_of(0),
        _ => 0.0,
    };
    let heading = Vec3::new(player.yaw.sin(), 0.0, player.yaw.cos());
    let mut at = tf.translation + heading * speed * dt;
    // The root on the ground under it.
    if let Some(terrain) = ground.terrain() {
        let ray = Ray::new(
            glam::Vec3::new(at.x, at.y + 1.0, at.z),
            glam::Vec3::NEG_Y,
            3.0,
        );
        if let Ok(Some(hit)) = terrain.cast_ray(&ray) {
            at.y = hit.point.y;
        }
    }
    motion.velocity = if dt > 0.0 {
        (at - tf.translation) / dt
    } else {
        Vec3::ZERO
    };
    motion.yaw_rate = turn * 1.5;
    tf.translation = at;
    tf.rotation = Quat::from_rotation_y(player.yaw);
    let want = if run {
        biped.run
    } else if forward {
        biped.walk
    } else {
        biped.idle
    };
    for mut p in &mut players {
        if !p.is_playing_animation(want) {
            p.stop_all();
            p.play(want).repeat();
        }
    }
}

/// The camera follows the character from behind and to its side.
fn follow(
    character: Query<&Transform, (With<Player>, Without<Camera3d>)>,
    mut camera: Query<&mut Transform, With<Camera3d>>,
) {
    let (Ok(target), Ok(mut cam)) = (character.single(), camera.single_mut()) else {
        return;
    };
    let look = target.translation + Vec3::Y * 0.8;
    let behind = target.rotation * Vec3::new(-2.5, 1.2, -2.5);
    *cam = Transform::from_translation(look + behind).looking_at(look, Vec3::Y);
}

/// G: the prediction drawing on or off; F: the foot IK on or off.
fn toggles(
    keys: Res<ButtonInput<KeyCode>>,
    mut store: ResMut<GizmoConfigStore>,
    mut characters: Query<&mut FootIkCharacter>,
) {
    if keys.just_pressed(KeyCode::KeyG) {
        let (config, _) = store.config_mut::<FootIkGizmos>();
        config.enabled = !config.enabled;
    }
    if keys.just_pressed(KeyCode::KeyF) {
        for mut c in &mut characters {
            c.weight = 1.0 - c.weight.round();
        }
    }
}

/// Says when the character's foot IK is ready, or why not yet, and when the ground is built.
fn report(
    ready: Query<&FootIkSolver, Added<FootIkSolver>>,
    waiting: Query<&FootIkSetupError, Changed<FootIkSetupError>>,
    ground: Res<GroundTerrain>,
) {
    for solver in &ready {
        info!("foot IK ready: {} legs", solver.rig().legs.len());
    }
    for problem in &waiting {
        info!("foot IK not ready yet: {}", problem.0);
    }
    if ground.is_changed() {
        match (ground.terrain(), ground.problem()) {
            (Some(t), _) => info!("ground: {} triangles", t.triangles().len()),
            (None, Some(p)) => warn!("ground: {p}"),
            (None, None) => {}
        }
    }
}
