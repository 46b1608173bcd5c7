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
use predict_bevy::predict_core::terrain::HitStatus;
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
    /// The walk's and the run's times and weights (a weight of 0: not playing).
    clip_times: [f32; 2],
    weights: [f32; 2],
    speeds: [f32; 2],
    dt: f32,
    landings: [Option<Vec3>; 2],
}

/// What the character plays.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Schedule {
    Walk,
    Run,
    /// Walk, then cross-fade into the run over 0.4 s from `at` seconds (the run started at the
    /// walk's phase, as a synced transition would).
    WalkToRun {
        at: f32,
    },
}

impl Schedule {
    /// The run's weight at `t`.
    fn run_weight(self, t: f32) -> f32 {
        match self {
            Self::Walk => 0.0,
            Self::Run => 1.0,
            Self::WalkToRun { at } => ((t - at) / 0.4).clamp(0.0, 1.0),
        }
    }
}

/// What the feet stand on: the ground's mesh, or (feature `avian`) the same triangles as an
/// avian3d static trimesh collider, queried through `AvianGround`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Ground {
    Mesh,
    Avian,
}

/// Walks (or runs, or walks then runs) the biped straight along +Z over `scene` for
/// `seconds`, the root on the terrain's smoothed profile at the blend's speed, and records
/// every frame. Also gives the plugin's configuration and foot heights for the character.
fn walk_over(scene: &Scene, schedule: Schedule, ground: Ground, seconds: f64) -> Walked {
    let c = Character::generated();
    let terrain = scene.terrain().unwrap();
    let (walk_speed, run_speed) = (c.walk.root_velocity.z, c.run.root_velocity.z);
    let profile = RootProfile::new(&terrain, -1.0, 14.0);
    let mut app = app();
    match ground {
        Ground::Mesh => spawn_ground(&mut app, scene),
        Ground::Avian => common::spawn_avian_ground(&mut app, scene),
    }
    let biped = spawn_biped(&mut app, &c);
    let (walk, run) = (biped.walk, biped.run);
    {
        let mut player = app
            .world_mut()
            .get_mut::<AnimationPlayer>(biped.character)
            .unwrap();
        let first = if schedule == Schedule::Run { run } else { walk };
        player.play(first).repeat();
    }
    // The root moves as a character controller would, before the plugin reads it; the
    // schedule's weights go to the player.
    let character = biped.character;
    let (walk_length, run_length) = (c.walk.length(), c.run.length());
    app.add_systems(
        Update,
        move |time: Res<Time>,
              mut z: Local<f32>,
              mut q: Query<(&mut Transform, &mut CharacterMotion, &mut AnimationPlayer)>| {
            let (mut t, mut motion, mut player) = q.get_mut(character).unwrap();
            let w = schedule.run_weight(time.elapsed_secs());
            if w > 0.0 && !player.is_playing_animation(run) {
                let phase = player.animation(walk).map_or(0.0, |a| a.seek_time()) / walk_length;
                player
                    .play(run)
                    .repeat()
                    .seek_to(phase.fract() * run_length);
            }
            // In step: both cycles last the blend's length (each clip's speed its own length
            // over it), as a synced blend plays them.
            let cycle = walk_length * (1.0 - w) + run_length * w;
            if let Some(a) = player.animation_mut(walk) {
                a.set_weight(1.0 - w).set_speed(walk_length / cycle);
            }
            if let Some(a) = player.animation_mut(run) {
                a.set_weight(w).set_speed(run_length / cycle);
            }
            let speed = walk_speed * (1.0 - w) + run_speed * w;
            *z += speed * time.delta_secs();
            let (y, slope) = profile.at(*z);
            t.translation = Vec3::new(0.0, y, *z);
            motion.velocity = Vec3::new(0.0, slope * speed, speed);
        },
    );
    // As `App::run` does before the first update (avian's plugins finish their set-up there).
    app.finish();
    app.cleanup();
    let ankle = |side: usize| biped.joints[1 + 4 * side + 2];
    let mut recorded = Vec::new();
    let mut sized = None;
    // Off the terrain's far end (z = 14) no later than that.
    let seconds = seconds.min(f64::from(13.0 / walk_speed.max(run_speed)));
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
        let playing = |n| {
            player
                .animation(n)
                .map_or((0.0, 0.0, 0.0), |a| (a.seek_time(), a.weight(), a.speed()))
        };
        let (walking, running) = (playing(walk), playing(run));
        recorded.push(Recorded {
            frame,
            velocity: world.get::<CharacterMotion>(character).unwrap().velocity,
            clip_times: [walking.0, running.0],
            weights: [walking.1, running.1],
            speeds: [walking.2, running.2],
            dt: world.resource::<Time>().delta_secs(),
            landings,
        });
    }
    if ground == Ground::Mesh {
        assert!(
            app.world().resource::<GroundTerrain>().builds() >= 1,
            "the ground was never built"
        );
    }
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

/// predict-core fed the recorded frames again, with each leg read from the clips' curves at
/// the recorded times and blended by the recorded weights (as predict-eval's simulation reads
/// them; the biped's joints only translate, so Bevy's blend of their local translations is
/// this blend of root-space positions): its landing plans.
fn reference_landings(walked: &Walked) -> Vec<[Option<Vec3>; 2]> {
    let c = Character::generated();
    let mut ik = FootIk::new(2)
        .unwrap()
        .with_foot_heights(&walked.heights)
        .unwrap();
    let clips = [&c.walk, &c.run];
    walked
        .recorded
        .iter()
        .map(|r| {
            // The clips playing this frame, as the plugin hands them over.
            let playing: Vec<usize> = (0..2).filter(|&k| r.weights[k] > 0.0).collect();
            let total: f32 = playing.iter().map(|&k| r.weights[k]).sum();
            let legs = [0, 1].map(|s| {
                let (mut ankle, mut toe) = (Vec3::ZERO, Vec3::ZERO);
                for &k in &playing {
                    let w = r.weights[k] / total;
                    ankle += w * clips[k].ankle_root_space(s, r.clip_times[k]);
                    toe += w * clips[k].toe_root_space(s, r.clip_times[k]);
                }
                LegPose { ankle, toe }
            });
            let input_clips: Vec<&Clip> = playing.iter().map(|&k| clips[k]).collect();
            let weights: Vec<f32> = playing.iter().map(|&k| r.weights[k]).collect();
            let times: Vec<f32> = playing.iter().map(|&k| r.clip_times[k]).collect();
            let speeds: Vec<f32> = playing.iter().map(|&k| r.speeds[k]).collect();
            let run_weight = playing
                .iter()
                .filter(|&&k| clips[k].gait == Gait::Run)
                .map(|&k| r.weights[k])
                .sum::<f32>()
                / total;
            let input = FrameInput {
                dt: r.dt,
                root_position: r.frame.root,
                root_rotation: Quat::IDENTITY,
                root_velocity: r.velocity,
                yaw_rate: 0.0,
                clips: &input_clips,
                weights: &weights,
                times: ClipTimes::Unsynced {
                    times: &times,
                    speeds: &speeds,
                },
                legs: &legs,
                run_weight,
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

/// The quality goals on the recorded run: no swing collision, at most 5 mm penetration.
fn check_quality(name: &str, walked: &Walked) {
    let recorded = &walked.recorded;
    assert!(recorded.len() > 200, "{} frames solved", recorded.len());
    let run = Run {
        fps: FPS as u32,
        frames: recorded.iter().map(|r| r.frame).collect(),
        prediction_queries: 0,
        reactive_traces: 0,
    };
    let m = measure(&run, &walked.terrain, &walked.config);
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
}

/// Every swing frame's landing in `got` within `tolerance` metres of `want`'s; returns how
/// many were compared and the largest difference.
fn compare_landings(
    name: &str,
    got: &[&Recorded],
    want: &[[Option<Vec3>; 2]],
    tolerance: f32,
) -> (usize, f32) {
    let mut compared = 0;
    let mut worst = 0.0_f32;
    for (r, want) in got.iter().zip(want) {
        for f in 0..2 {
            assert_eq!(
                r.landings[f].is_some(),
                want[f].is_some(),
                "{name} foot {f} at {:.3} s: a swing in one run only",
                r.frame.time
            );
            if let (Some(got), Some(want)) = (r.landings[f], want[f]) {
                let d = got.distance(want);
                assert!(
                    d < tolerance,
                    "{name} foot {f} at {:.3} s: landing {got}, against {want}",
                    r.frame.time
                );
                worst = worst.max(d);
                compared += 1;
            }
        }
    }
    assert!(compared > 100, "{name}: {compared} swing frames compared");
    (compared, worst)
}

fn check(scene: &Scene, schedule: Schedule) {
    let walked = walk_over(scene, schedule, Ground::Mesh, 6.0);
    let name = format!("{} {schedule:?}", scene.name);
    check_quality(&name, &walked);
    let reference = reference_landings(&walked);
    let got: Vec<&Recorded> = walked.recorded.iter().collect();
    let (n, worst) = compare_landings(&name, &got, &reference, 0.01);
    println!(
        "{name}: {n} swing frames, landings within {:.4} mm of the curves'",
        worst * 1e3
    );
}

#[test]
fn walks_over_stairs_driven_by_bevys_animation_player() {
    check(&scenes::stairs(15, true), Schedule::Walk);
}

#[test]
fn runs_over_stairs_driven_by_bevys_animation_player() {
    check(&scenes::stairs(15, true), Schedule::Run);
}

#[test]
fn walks_over_bumps_driven_by_bevys_animation_player() {
    check(&scenes::bumps(5, 0.6, 1), Schedule::Walk);
}

/// Walk, then run, in one run: the player's two animations cross-fade at 2 s, each at its own
/// time, speed and weight, over the stairs (the swings the cross-fade overtakes are planned
/// again as it goes).
#[test]
fn walks_then_runs_over_stairs_in_one_run() {
    check(&scenes::stairs(15, true), Schedule::WalkToRun { at: 2.0 });
}

/// The same triangles as an avian3d static trimesh collider, queried through `AvianGround`:
/// the same quality, and every landing within 1 mm of the mesh ground's.
#[test]
fn avian_ground_gives_the_mesh_grounds_landings() {
    for (scene, schedule) in [
        (scenes::stairs(15, true), Schedule::Walk),
        (scenes::bumps(5, 0.6, 1), Schedule::Walk),
    ] {
        let name = format!("{} {schedule:?} on avian", scene.name);
        let mesh = walk_over(&scene, schedule, Ground::Mesh, 5.0);
        let avian = walk_over(&scene, schedule, Ground::Avian, 5.0);
        check_quality(&name, &avian);
        // The physics world answers from the first frame, the mesh ground from the second
        // (it is built after the first frame's propagation): the frames both solved, by time.
        let first = mesh.recorded[0].frame.time;
        let avian_frames: Vec<&Recorded> = avian
            .recorded
            .iter()
            .filter(|r| r.frame.time >= first - 1e-6)
            .collect();
        for (a, m) in avian_frames.iter().zip(&mesh.recorded) {
            assert!(
                (a.frame.time - m.frame.time).abs() < 1e-6,
                "{name}: frames out of step"
            );
        }
        let want: Vec<[Option<Vec3>; 2]> = mesh.recorded.iter().map(|r| r.landings).collect();
        let (n, worst) = compare_landings(&name, &avian_frames, &want, 1e-3);
        println!(
            "{name}: {n} swing frames, landings within {:.4} mm of the mesh ground's",
            worst * 1e3
        );
    }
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

/// `AvianTerrain` answers box sweeps and rays as predict-core's `TriangleTerrain` does on the
/// same triangles: the same hits, times of impact within 0.1 mm, the same statuses (a start
/// inside, a back face) and the same refusals of bad queries.
#[test]
fn avian_terrain_answers_as_the_triangle_terrain() {
    use bevy_ecs::system::SystemState;
    use predict_bevy::AvianTerrain;
    use predict_bevy::avian::AvianColliders;
    use predict_bevy::avian::avian3d::prelude::{SpatialQuery, SpatialQueryFilter};
    use predict_bevy::predict_core::terrain::{BoxSweep, Ray, Terrain, TerrainError};

    let scene = scenes::stairs(15, true);
    let mesh = scene.terrain().unwrap();
    let mut app = app();
    common::spawn_avian_ground(&mut app, &scene);
    app.finish();
    app.cleanup();
    for _ in 0..3 {
        app.update();
    }
    let mut state = SystemState::<(SpatialQuery, AvianColliders)>::new(app.world_mut());
    let (query, colliders) = state.get(app.world()).unwrap();
    let filter = SpatialQueryFilter::default();
    let avian = AvianTerrain::new(&query, &colliders, &filter);

    let (mut hits, mut inside, mut back) = (0, 0, 0);
    for i in 0..40 {
        for j in 0..5 {
            // Off the edges between treads and risers, where either triangle may be named.
            let z = 0.513 + 0.11 * i as f32;
            let x = -0.4 + 0.2 * j as f32;
            for (height, yaw) in [(0.6, 0.0), (0.05, 0.4), (0.0, -0.3)] {
                // From above the stairs, and from low enough to start inside a step.
                for y in [1.5, 0.1] {
                    let sweep = BoxSweep::vertical(
                        Vec3::new(x, y, z),
                        Vec3::new(0.05, height * 0.5, 0.12),
                        yaw,
                        2.0,
                    );
                    let want = mesh.sweep_box(&sweep).unwrap();
                    let got = avian.sweep_box(&sweep).unwrap();
                    let at = format!("box at ({x}, {y}, {z}) height {height} yaw {yaw}");
                    assert_eq!(
                        got.is_some(),
                        want.is_some(),
                        "{at}: {got:?} against {want:?}"
                    );
                    if let (Some(g), Some(w)) = (got, want) {
                        assert!(
                            (g.time_of_impact - w.time_of_impact).abs() < 1e-4,
                            "{at}: {g:?} against {w:?}"
                        );
                        assert_eq!(g.status, w.status, "{at}: {g:?} against {w:?}");
                        hits += 1;
                        inside += usize::from(w.status == HitStatus::StartInside);
                    }
                }
            }
            // Rays down from above, and up from under the treads (back faces).
            for ray in [
                Ray::new(Vec3::new(x, 1.5, z), Vec3::NEG_Y, 3.0),
                Ray::new(Vec3::new(x, -0.5, z), Vec3::Y, 3.0),
            ] {
                let want = mesh.cast_ray(&ray).unwrap();
                let got = avian.cast_ray(&ray).unwrap();
                assert_eq!(
                    got.is_some(),
                    want.is_some(),
                    "{ray:?}: {got:?} against {want:?}"
                );
                if let (Some(g), Some(w)) = (got, want) {
                    assert!(
                        (g.distance - w.distance).abs() < 1e-4,
                        "{ray:?}: {g:?} against {w:?}"
                    );
                    assert_eq!(g.back_face, w.back_face, "{ray:?}: {g:?} against {w:?}");
                    assert!(
                        g.normal.dot(w.normal) > 0.999,
                        "{ray:?}: {g:?} against {w:?}"
                    );
                    back += usize::from(w.back_face);
                }
            }
        }
    }
    println!("{hits} sweeps hit ({inside} starting inside), {back} rays met a back face");
    assert!(
        hits > 400 && inside > 20 && back > 20,
        "{hits} {inside} {back}"
    );
    let bad = BoxSweep::vertical(Vec3::new(0.0, f32::NAN, 0.0), Vec3::splat(0.1), 0.0, 1.0);
    assert_eq!(avian.sweep_box(&bad), mesh.sweep_box(&bad));
    assert!(matches!(
        avian.sweep_box(&bad),
        Err(TerrainError::NonFiniteQuery("center"))
    ));
    let zero = Ray::new(Vec3::ZERO, Vec3::ZERO, 1.0);
    assert_eq!(avian.cast_ray(&zero), Err(TerrainError::ZeroDirection));
}

/// A character whose `root_source` is `Trajectory` lands its feet where its
/// `CharacterTrajectory` takes the root: beside another walking the same path by its velocity,
/// a trajectory 25 cm to the side of the path moves every predicted raw landing 25 cm aside
#[test]
fn a_characters_trajectory_places_its_landings() {
    use predict_bevy::{CharacterTrajectory, RootSource, TrajectoryPoint};
    let c = Character::generated();
    let mut app = app();
    spawn_ground(&mut app, &scenes::flat());
    let speed = c.walk.root_velocity.z;
    let mut characters = Vec::new();
    {
        let by_velocity = spawn_biped(&mut app, &c);
        let by_trajectory = spawn_biped(&mut app, &c);
        for (biped, source) in [
            (&by_velocity, RootSource::Velocity),
            (&by_trajectory, RootSource::Trajectory),
        ] {
            let mut e = app.world_mut().entity_mut(biped.character);
            let mut ch = e.get_mut::<FootIkCharacter>().unwrap();
            ch.root_source = source;
            e.get_mut::<AnimationPlayer>()
                .unwrap()
                .play(biped.walk)
                .repeat();
            e.insert(CharacterTrajectory::default());
        }
        characters.push((by_velocity.character, by_trajectory.character));
    }
    let moved = characters.clone();
    app.add_systems(
        Update,
        move |time: Res<Time>,
              mut q: Query<(
            &mut Transform,
            &mut CharacterMotion,
            &mut CharacterTrajectory,
        )>| {
            let t = time.elapsed_secs();
            for (a, b) in &moved {
                for e in [*a, *b] {
                    let (mut tf, mut motion, mut trajectory) = q.get_mut(e).unwrap();
                    tf.translation = Vec3::Z * speed * t;
                    motion.velocity = Vec3::Z * speed;
                    trajectory.points = (1..=30)
                        .map(|k| {
                            let ahead = 0.05 * k as f32;
                            TrajectoryPoint {
                                time: ahead,
                                position: Vec3::new(0.25, 0.0, speed * (t + ahead)),
                                yaw: 0.0,
                            }
                        })
                        .collect();
                }
            }
        },
    );
    let mut compared = 0;
    for _ in 0..240 {
        app.update();
        let world = app.world();
        for (a, b) in &characters {
            let (Some(sa), Some(sb)) =
                (world.get::<FootIkSolver>(*a), world.get::<FootIkSolver>(*b))
            else {
                continue;
            };
            for f in 0..2 {
                let (da, db) = (sa.ik().debug()[f], sb.ik().debug()[f]);
                if !(sa.ik().output().in_swing[f] && sb.ik().output().in_swing[f]) {
                    continue;
                }
                let (Some(la), Some(lb)) = (da.raw_landing, db.raw_landing) else {
                    continue;
                };
                let aside = lb - la;
                assert!(
                    (aside.x - 0.25).abs() < 0.02 && aside.z.abs() < 0.02,
                    "foot {f}: the trajectory moved the landing by {aside}"
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 100, "{compared} swing frames compared");
}
