//! The plugin in a headless Bevy app: the generated biped's skeleton as entities, its walk and
//! run as Bevy `AnimationClip`s played by an `AnimationPlayer`, over the generated stairs and
//! bumps (a `FootIkGround` mesh). Measured with predict-eval's metrics on the joints'
//! `GlobalTransform`s, and its landings checked against predict-core fed the same input with
//! the legs read from the clips' curves instead of the skeleton.
#![allow(clippy::needless_range_loop)] // per-foot arrays indexed together

use core::time::Duration;

use bevy_animation::AnimationPlayer;
use bevy_app::Update;
use bevy_asset::{AssetPlugin, Assets};
use bevy_ecs::prelude::*;
use bevy_time::Time;
use bevy_transform::components::{GlobalTransform, Transform};
use predict_bevy::predict_core::clip::{Clip, Gait};
use predict_bevy::predict_core::config::PredictConfig;
use predict_bevy::predict_core::glam::{Quat, Vec3};
use predict_bevy::predict_core::predict::{ClipTimes, FootIk, FrameInput, LegPose};
use predict_bevy::predict_core::terrain::TriangleTerrain;
use predict_bevy::{BakedClip, CharacterMotion, FootIkCharacter, FootIkSolver, GroundTerrain};
use predict_eval::metrics::measure;
use predict_eval::scenes::{self, Scene};
use predict_eval::sim::{Character, FootFrame, Frame, RootProfile, Run};

mod common;

use common::{FPS, app, app_with, spawn_biped, spawn_ground};

/// What one frame recorded: the posed feet, and the input predict-core is fed again with.
struct Recorded {
    frame: Frame,
    velocity: Vec3,
    clip_time: f32,
    dt: f32,
    landings: [Option<Vec3>; 2],
}

/// Walks (or runs) the biped straight along +Z over `scene` for `seconds`, the root on the
/// terrain's smoothed profile at the clip's speed, and records every frame.
/// Also gives the plugin's configuration and foot heights for the character.
fn walk_over(scene: &Scene, gait: Gait, seconds: f64) -> Walked {
    let c = Character::generated();
    let terrain = scene.terrain().unwrap();
    let clip = if gait == Gait::Run { &c.run } else { &c.walk };
    let speed = clip.root_velocity.z;
    let profile = RootProfile::new(&terrain, -1.0, 14.0);
    let mut app = app();
    spawn_ground(&mut app, scene);
    let biped = spawn_biped(&mut app, &c);
    let node = if gait == Gait::Run {
        biped.run
    } else {
        biped.walk
    };
    app.world_mut()
        .get_mut::<AnimationPlayer>(biped.character)
        .unwrap()
        .play(node)
        .repeat();
    // The root moves as a character controller would, before the plugin reads it.
    let character = biped.character;
    app.add_systems(
        Update,
        move |time: Res<Time>, mut q: Query<(&mut Transform, &mut CharacterMotion)>| {
            let (mut t, mut motion) = q.get_mut(character).unwrap();
            let z = speed * time.elapsed_secs();
            let (y, slope) = profile.at(z);
            t.translation = Vec3::new(0.0, y, z);
            motion.velocity = Vec3::new(0.0, slope * speed, speed);
        },
    );
    let ankle = |side: usize| biped.joints[1 + 4 * side + 2];
    let mut recorded = Vec::new();
    let mut sized = None;
    // Off the terrain's far end (z = 14) no later than that.
    let seconds = seconds.min(f64::from(13.0 / speed));
    let frames = (seconds * FPS) as usize;
    for _ in 0..frames {
        app.update();
        let world = app.world();
        let Some(solver) = world.get::<FootIkSolver>(character) else {
            continue;
        };
        if !solver.solved() {
            continue;
        }
        assert!(solver.last_error().is_none());
        sized = Some((
            *solver.config(),
            [0, 1].map(|f| solver.ik().foot_height(f, solver.config())),
        ));
        let root = world.get::<Transform>(character).unwrap().translation;
        let global = |e: Entity| *world.get::<GlobalTransform>(e).unwrap();
        let out = solver.ik().output();
        let mut frame = Frame {
            time: world.resource::<Time>().elapsed_secs(),
            root,
            rotation: Quat::IDENTITY,
            pelvis: global(biped.joints[0]).translation().y,
            foot_count: 2,
            ..Frame::default()
        };
        let mut landings = [None; 2];
        for side in 0..2 {
            let leg = solver.animated_legs()[side];
            let planned = solver.ik().debug()[side].plan.map(|p| p.landing);
            if out.in_swing[side] {
                landings[side] = planned;
            }
            let a = global(ankle(side));
            frame.feet[side] = FootFrame {
                raw_ankle: root + leg.ankle,
                ankle: a.translation(),
                toe: root + leg.toe,
                hip: global(biped.joints[1 + 4 * side]).translation(),
                knee: global(biped.joints[2 + 4 * side]).translation(),
                // The joints are never rotated by the animation: the foot's rotation is the
                // tilt the plugin gave it.
                tilt: a.rotation(),
                foot_height: solver.ik().foot_height(side, solver.config()),
                in_swing: out.in_swing[side],
                over_reach: false,
                predicted_landing: if out.in_swing[side] { planned } else { None },
            };
        }
        let player = world.get::<AnimationPlayer>(character).unwrap();
        recorded.push(Recorded {
            frame,
            velocity: world.get::<CharacterMotion>(character).unwrap().velocity,
            clip_time: player.animation(node).unwrap().seek_time(),
            dt: world.resource::<Time>().delta_secs(),
            landings,
        });
    }
    assert!(
        app.world().resource::<GroundTerrain>().builds() >= 1,
        "the ground was never built"
    );
    let (config, heights) = sized.expect("a frame solved");
    Walked {
        recorded,
        terrain,
        config,
        heights,
    }
}

struct Walked {
    recorded: Vec<Recorded>,
    terrain: TriangleTerrain,
    config: PredictConfig,
    heights: [f32; 2],
}

/// predict-core fed the recorded frames again, with each leg read from the clip's curves at
/// the recorded time (as predict-eval's simulation reads them): its landing plans.
fn reference_landings(walked: &Walked, clip: &Clip) -> Vec<[Option<Vec3>; 2]> {
    let mut ik = FootIk::new(2)
        .unwrap()
        .with_foot_heights(&walked.heights)
        .unwrap();
    walked
        .recorded
        .iter()
        .map(|r| {
            let legs = [0, 1].map(|s| LegPose {
                ankle: clip.ankle_root_space(s, r.clip_time),
                toe: clip.toe_root_space(s, r.clip_time),
            });
            let input = FrameInput {
                dt: r.dt,
                root_position: r.frame.root,
                root_rotation: Quat::IDENTITY,
                root_velocity: r.velocity,
                yaw_rate: 0.0,
                clips: &[clip],
                weights: &[1.0],
                times: ClipTimes::Unsynced {
                    times: &[r.clip_time],
                    speeds: &[1.0],
                },
                legs: &legs,
                run_weight: if clip.gait == Gait::Run { 1.0 } else { 0.0 },
                moving: true,
                root_prediction: Default::default(),
            };
            let in_swing = ik
                .update(&input, &walked.terrain, &walked.config)
                .unwrap()
                .in_swing;
            [0, 1].map(|f| {
                in_swing[f]
                    .then(|| ik.debug()[f].plan.map(|p| p.landing))
                    .flatten()
            })
        })
        .collect()
}

fn check(scene: &Scene, gait: Gait) {
    let c = Character::generated();
    let walked = walk_over(scene, gait, 6.0);
    let recorded = &walked.recorded;
    assert!(recorded.len() > 200, "{} frames solved", recorded.len());
    let run = Run {
        fps: FPS as u32,
        frames: recorded.iter().map(|r| r.frame).collect(),
        prediction_queries: 0,
        reactive_traces: 0,
    };
    let m = measure(&run, &walked.terrain, &walked.config);
    let name = format!("{} {:?}", scene.name, gait);
    println!(
        "{name}: penetration max {:.1} mm, swing collisions {}, landing p95 {:?} cm",
        m.penetration_max_mm, m.swing_collision_frames, m.landing_error_cm_p95
    );
    assert_eq!(m.swing_collision_frames, 0, "{name}");
    assert!(
        m.penetration_max_mm <= 5.0,
        "{name}: {}",
        m.penetration_max_mm
    );
    let clip = if gait == Gait::Run { &c.run } else { &c.walk };
    let reference = reference_landings(&walked, clip);
    let mut compared = 0;
    for (r, want) in recorded.iter().zip(&reference) {
        for f in 0..2 {
            if let (Some(got), Some(want)) = (r.landings[f], want[f]) {
                assert!(
                    got.distance(want) < 0.01,
                    "{name} foot {f} at {:.3} s: landing {got} from the skeleton, {want} from \
                     the curves",
                    r.frame.time
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 100, "{name}: {compared} swing frames compared");
}

#[test]
fn walks_over_stairs_driven_by_bevys_animation_player() {
    check(&scenes::stairs(15, true), Gait::Walk);
}

#[test]
fn runs_over_stairs_driven_by_bevys_animation_player() {
    check(&scenes::stairs(15, true), Gait::Run);
}

#[test]
fn walks_over_bumps_driven_by_bevys_animation_player() {
    check(&scenes::bumps(5, 0.6, 1), Gait::Walk);
}

/// With no baked clip playing (an idle that was not baked, or nothing at all), the character
/// stands: every frame solved, no error, no swing, the soles on the ground.
#[test]
fn a_character_playing_no_baked_clip_stands() {
    let c = Character::generated();
    let mut app = app();
    spawn_ground(&mut app, &scenes::flat());
    let biped = spawn_biped(&mut app, &c);
    for _ in 0..30 {
        app.update();
    }
    let world = app.world();
    let solver = world.get::<FootIkSolver>(biped.character).unwrap();
    assert!(solver.solved(), "{:?}", solver.last_error());
    let out = solver.ik().output();
    for f in 0..2 {
        assert!(!out.in_swing[f]);
        let ankle = world
            .get::<GlobalTransform>(biped.joints[3 + 4 * f])
            .unwrap()
            .translation();
        let height = solver.ik().foot_height(f, solver.config());
        assert!(
            (ankle.y - height).abs() < 1e-3,
            "foot {f}: ankle at {ankle}, height {height}"
        );
    }
}

/// Clips load through Bevy's asset server from `.clip.json` and `.clip.bin` files; a bad one
/// fails to load with an error naming the file and what is wrong in it.
#[test]
fn clip_files_load_as_assets_and_a_bad_one_names_itself() {
    use bevy_asset::{AssetServer, LoadState};
    let dir = std::env::temp_dir().join(format!("predict-bevy-assets-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = Character::generated();
    std::fs::write(
        dir.join("walk.clip.json"),
        serde_json::to_vec(&c.walk).unwrap(),
    )
    .unwrap();
    std::fs::write(dir.join("walk.clip.bin"), c.walk.to_binary()).unwrap();
    std::fs::write(
        dir.join("bad.clip.json"),
        br#"{"schema_version": 2, "name": "x"}"#,
    )
    .unwrap();
    let mut app = app_with(AssetPlugin {
        file_path: dir.to_string_lossy().into_owned(),
        ..AssetPlugin::default()
    });
    let server = app.world().resource::<AssetServer>().clone();
    let json: bevy_asset::Handle<BakedClip> = server.load("walk.clip.json");
    let bin: bevy_asset::Handle<BakedClip> = server.load("walk.clip.bin");
    let bad: bevy_asset::Handle<BakedClip> = server.load("bad.clip.json");
    let settled = |s: &AssetServer| {
        [json.id(), bin.id(), bad.id()]
            .iter()
            .all(|id| matches!(s.load_state(*id), LoadState::Loaded | LoadState::Failed(_)))
    };
    for _ in 0..500 {
        app.update();
        if settled(&server) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let clips = app.world().resource::<Assets<BakedClip>>();
    assert_eq!(clips.get(&json).expect("the JSON clip loaded").0, c.walk);
    assert_eq!(clips.get(&bin).expect("the binary clip loaded").0, c.walk);
    match server.load_state(bad.id()) {
        LoadState::Failed(e) => {
            let message = e.to_string();
            assert!(message.contains("bad.clip.json"), "{message}");
            assert!(message.contains("missing field"), "{message}");
        }
        other => panic!("the bad clip: {other:?}"),
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A character whose legs cannot be found gets no solver, and says why, naming the joint.
#[test]
fn a_character_without_legs_says_which_joint_is_missing() {
    let mut app = app();
    spawn_ground(&mut app, &scenes::flat());
    let character = app
        .world_mut()
        .spawn((
            Transform::IDENTITY,
            AnimationPlayer::default(),
            FootIkCharacter::new(Vec::new()),
        ))
        .id();
    app.world_mut()
        .spawn((Name::new("Hips"), Transform::IDENTITY, ChildOf(character)));
    app.update();
    let world = app.world();
    assert!(world.get::<FootIkSolver>(character).is_none());
    let problem = world
        .get::<predict_bevy::FootIkSetupError>(character)
        .expect("a setup error");
    assert!(problem.0.contains("hip"), "{}", problem.0);
    assert!(problem.0.contains("Hips"), "{}", problem.0);
}

/// The debug drawing (feature `gizmos`): in a swing over the stairs, every prediction step is
/// drawn — the raw landing, the landing sweep and its hit, the transition sweeps, the hull.
#[test]
fn a_swing_draws_every_prediction_step() {
    use predict_bevy::gizmos::{DebugSink, LinearRgba, draw_prediction};
    use predict_bevy::predict_core::glam::Quat as Q;

    #[derive(Default)]
    struct Count {
        lines: usize,
        crosses: usize,
        boxes: usize,
    }
    impl DebugSink for Count {
        fn draw_line(&mut self, from: Vec3, to: Vec3, _: LinearRgba) {
            assert!(from.is_finite() && to.is_finite());
            self.lines += 1;
        }
        fn draw_cross(&mut self, at: Vec3, _: f32, _: LinearRgba) {
            assert!(at.is_finite());
            self.crosses += 1;
        }
        fn draw_box(&mut self, c: Vec3, half: Vec3, r: Q, _: LinearRgba) {
            assert!(c.is_finite() && half.is_finite() && r.is_finite());
            self.boxes += 1;
        }
    }
    let c = Character::generated();
    let mut app = app();
    spawn_ground(&mut app, &scenes::stairs(15, true));
    let biped = spawn_biped(&mut app, &c);
    app.world_mut()
        .get_mut::<AnimationPlayer>(biped.character)
        .unwrap()
        .play(biped.walk)
        .repeat();
    let speed = c.walk.root_velocity.z;
    let character = biped.character;
    app.add_systems(
        Update,
        move |time: Res<Time>, mut q: Query<(&mut Transform, &mut CharacterMotion)>| {
            let (mut t, mut m) = q.get_mut(character).unwrap();
            t.translation = Vec3::Z * speed * time.elapsed_secs();
            m.velocity = Vec3::Z * speed;
        },
    );
    let mut swings = 0;
    for _ in 0..120 {
        app.update();
        let Some(solver) = app.world().get::<FootIkSolver>(character) else {
            continue;
        };
        let mut count = Count::default();
        draw_prediction(solver, &mut count);
        if solver.ik().output().in_swing.iter().any(|s| *s) {
            // At least the raw landing; with a plan, the sweep's box, its hit and line, the hit
            // and the landing, and the transition sweeps and hull.
            assert!(count.crosses >= 1, "{} crosses", count.crosses);
            if count.crosses >= 3 && count.boxes >= 2 && count.lines >= 3 {
                swings += 1;
            }
        }
    }
    assert!(swings > 30, "{swings} swing frames drawn whole");
}
