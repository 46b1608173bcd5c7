//! Characters per millisecond through the plugin in a headless Bevy app, on 1 and 2 threads,
//! against `CrowdUpdate` on the same characters and input.
//!
//! `cargo bench -p predict-bevy --bench plugin [-- CHARACTERS [FRAMES]]` (defaults 512 and 240).
//! Two figures of the plugin per frame: its solve (the `FootIkSystems::Solve` set, timed from
//! a system just before it to one just after), and the app's whole frame with the plugin minus
//! the same app's without it (the animation, the transforms and their propagation are in
//! both). Each is the median of `FRAMES` frames after a second of warm-up, the apps built and
//! run in turn in one process.

#![allow(missing_docs, unreachable_pub)]

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use bevy_animation::AnimationPlayer;
use bevy_app::{AnimationSystems, App, PostUpdate, TaskPoolOptions, TaskPoolPlugin, Update};
use bevy_asset::AssetPlugin;
use bevy_ecs::prelude::*;
use bevy_time::Time;
use bevy_transform::TransformSystems;
use bevy_transform::components::Transform;
use predict_bevy::FootIkSystems;
use predict_bevy::predict_core::glam::{Quat, Vec3};
use predict_bevy::predict_core::predict::{
    ClipTimes, CrowdUpdate, FootIk, FrameInput, LegPose, RootPrediction,
};
use predict_bevy::{CharacterMotion, FootIkSolver};
use predict_eval::scenes;
use predict_eval::sim::Character;

/// Where character `i` starts: a grid across the path, staggered along it.
fn start(i: usize) -> Vec3 {
    Vec3::new(-1.2 + 0.3 * (i % 9) as f32, 0.0, 0.05 * (i / 9) as f32)
}

/// An app of `n` walking bipeds over the mixed scene, with the plugin or without it, its
/// compute pool (where `par_iter_mut` runs) of `threads` threads. Bevy's task pools are made
/// once per process: a process runs apps of one thread count.
fn crowd_app(n: usize, threads: usize, foot_ik: bool) -> App {
    let c = Character::generated();
    let mut options = TaskPoolOptions::default();
    options.compute.min_threads = threads;
    options.compute.max_threads = threads;
    let tasks = TaskPoolPlugin {
        task_pool_options: options,
    };
    let mut app = common::app_configured(tasks, AssetPlugin::default(), foot_ik);
    common::spawn_ground(&mut app, &scenes::mixed());
    let mut characters = Vec::with_capacity(n);
    for _ in 0..n {
        let biped = common::spawn_biped(&mut app, &c);
        app.world_mut()
            .get_mut::<AnimationPlayer>(biped.character)
            .unwrap()
            .play(biped.walk)
            .repeat();
        characters.push(biped.character);
    }
    let speed = c.walk.root_velocity.z;
    app.add_systems(
        Update,
        move |time: Res<Time>, mut q: Query<(&mut Transform, &mut CharacterMotion)>| {
            let t = time.elapsed_secs();
            for (i, &e) in characters.iter().enumerate() {
                let (mut tf, mut motion) = q.get_mut(e).unwrap();
                tf.translation = start(i) + Vec3::Z * (speed * t).rem_euclid(8.0);
                motion.velocity = Vec3::Z * speed;
            }
        },
    );
    app
}

/// When this frame's solve began, and each frame's solve, milliseconds.
#[derive(Resource, Default)]
struct SolveClock {
    start: Option<Instant>,
    frames: Vec<f64>,
}

/// Times the plugin's solve set in `app`.
fn time_solve(app: &mut App) {
    app.init_resource::<SolveClock>().add_systems(
        PostUpdate,
        (
            (|mut c: ResMut<SolveClock>| c.start = Some(Instant::now()))
                .after(AnimationSystems)
                .before(FootIkSystems::Solve),
            (|mut c: ResMut<SolveClock>| {
                if let Some(t) = c.start.take() {
                    c.frames.push(t.elapsed().as_secs_f64() * 1e3);
                }
            })
            .after(FootIkSystems::Solve)
            .before(TransformSystems::Propagate),
        ),
    );
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The median frame of `app`, milliseconds.
fn frame_ms(app: &mut App, frames: usize) -> f64 {
    for _ in 0..60 {
        app.update();
    }
    let times = (0..frames)
        .map(|_| {
            let t = Instant::now();
            app.update();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(times)
}

/// The same characters' solvers fed the same input through `CrowdUpdate` (legs from the clip's
/// curves, the clip time and root as the apps have them), milliseconds per frame.
fn crowd_update_ms(n: usize, frames: usize) -> f64 {
    let c = Character::generated();
    let terrain = scenes::mixed().terrain().unwrap();
    let config = {
        let app = crowd_app(1, 1, true);
        let mut app = app;
        for _ in 0..3 {
            app.update();
        }
        let mut q = app.world_mut().query::<&FootIkSolver>();
        *q.iter(app.world()).next().unwrap().config()
    };
    let mut solvers = vec![FootIk::new(2).unwrap(); n];
    let mut frame = CrowdUpdate::new();
    let speed = c.walk.root_velocity.z;
    let dt = 1.0 / 60.0;
    let clips = [&c.walk];
    let mut legs = vec![[LegPose::default(); 2]; n];
    let mut times = Vec::new();
    for k in 0..60 + frames {
        let t = k as f32 * dt;
        let clip_time = t % c.walk.length();
        for l in &mut legs {
            for (f, leg) in l.iter_mut().enumerate() {
                leg.ankle = c.walk.ankle_root_space(f, clip_time);
                leg.toe = c.walk.toe_root_space(f, clip_time);
            }
        }
        let clock = Instant::now();
        let clip_times = [clip_time];
        frame
            .update(
                &mut solvers,
                |i| FrameInput {
                    dt: if k == 0 { 0.0 } else { dt },
                    root_position: start(i) + Vec3::Z * (speed * t).rem_euclid(8.0),
                    root_rotation: Quat::IDENTITY,
                    root_velocity: Vec3::Z * speed,
                    yaw_rate: 0.0,
                    clips: &clips,
                    weights: &[1.0],
                    times: ClipTimes::Unsynced {
                        times: &clip_times,
                        speeds: &[1.0],
                    },
                    legs: &legs[i],
                    run_weight: 0.0,
                    moving: true,
                    root_prediction: RootPrediction::Velocity,
                },
                &terrain,
                &config,
            )
            .unwrap();
        if k >= 60 {
            times.push(clock.elapsed().as_secs_f64() * 1e3);
        }
    }
    median(times)
}

/// The plugin at one thread count (this process's), as a line `solve_ms=…`.
fn measure(n: usize, frames: usize, threads: usize) {
    let without = frame_ms(&mut crowd_app(n, threads, false), frames);
    let mut app = crowd_app(n, threads, true);
    time_solve(&mut app);
    let with = frame_ms(&mut app, frames);
    let clock = app.world_mut().resource_mut::<SolveClock>();
    let skip = clock.frames.len() - frames;
    let solve = median(clock.frames[skip..].to_vec());
    let whole = with - without;
    println!(
        "{threads} compute thread(s): solve {solve:.3} ms, {:.1} characters/ms; frame {with:.3} \
         ms with the plugin, {without:.3} ms without ({whole:.3} ms, {:.1} characters/ms)",
        n as f64 / solve,
        n as f64 / whole
    );
    println!("solve_ms={solve}");
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let numbers: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let n = numbers.first().copied().unwrap_or(512);
    let frames = numbers.get(1).copied().unwrap_or(240);
    if let Ok(threads) = std::env::var("PREDICT_BEVY_BENCH_THREADS") {
        measure(n, frames, threads.parse().expect("a thread count"));
        return;
    }
    println!("{n} characters, median of {frames} frames");
    // Each thread count in a process of its own (the task pools are per process).
    let mut solve = [0.0f64; 2];
    for (k, threads) in [1, 2].into_iter().enumerate() {
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args([n.to_string(), frames.to_string()])
            .env("PREDICT_BEVY_BENCH_THREADS", threads.to_string())
            .output()
            .expect("the benchmark runs itself");
        let text = String::from_utf8_lossy(&out.stdout);
        for line in text.lines() {
            match line.strip_prefix("solve_ms=") {
                Some(v) => solve[k] = v.parse().unwrap(),
                None => println!("{line}"),
            }
        }
    }
    println!(
        "solve on 2 compute threads / on 1: {:.3}",
        solve[1] / solve[0]
    );
    let crowd = crowd_update_ms(n, frames);
    println!(
        "CrowdUpdate, one thread: {crowd:.3} ms, {:.1} characters/ms; the plugin's solve on 1 \
         thread / CrowdUpdate: {:.2}",
        n as f64 / crowd,
        solve[0] / crowd
    );
}
