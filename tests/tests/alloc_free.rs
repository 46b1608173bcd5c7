//! `FootIk::update` allocates nothing per frame, lift-offs and landings included, nor does a crowd
//! frame through `CrowdUpdate` after its first: proven with a counting global allocator over
//! whole walks across a box and bumps.

use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::{ClipTimes, CrowdUpdate, FootIk, FrameInput, LegPose};
use predict_eval::gait;
use predict_eval::scenes;
use predict_eval::sim::Character;
use predict_tests::counting::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn foot_ik_update_never_allocates() {
    let c = Character::generated();
    let terrain = scenes::mixed().terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk, &c.run];
    let mut ik = FootIk::new(2).unwrap();
    // Precompute every frame's input so only the solver runs while counting.
    let frames: Vec<(Vec3, [f32; 2], [LegPose; 2])> = (0..600)
        .map(|k| {
            let t = k as f32 / 60.0;
            let times = [
                t % c.walk.length(),
                (t / c.walk.length()).fract() * c.run.length(),
            ];
            let legs = [0, 1].map(|s| {
                gait::leg_pose(
                    &c.rig,
                    s,
                    c.walk.ankle_root_space(s, times[0]),
                    c.walk.toe_root_space(s, times[0]),
                )
                .foot()
            });
            (Vec3::new(0.0, 0.0, 1.4 * t), times, legs)
        })
        .collect();
    let mut lifts = 0;
    let before = allocations();
    for (k, (root, times, legs)) in frames.iter().enumerate() {
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
            root_position: *root,
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * 1.4,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[0.8, 0.2],
            times: ClipTimes::PerClip(times),
            legs,
            run_weight: 0.2,
            moving: true,
            root_prediction: Default::default(),
        };
        let out = ik.update(&input, &terrain, &config).unwrap();
        lifts += (0..2).filter(|&f| out.lifted_off(f)).count();
    }
    let after = allocations();
    assert!(lifts >= 10, "the walk should lift feet: {lifts}");
    assert!(ik.prediction_queries() > 10);
    assert_eq!(
        after - before,
        0,
        "FootIk::update allocated {} times over 600 frames",
        after - before
    );
}

#[test]
fn a_crowd_frame_allocates_only_the_first_time() {
    let c = Character::generated();
    let terrain = scenes::mixed().terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk];
    let n = 8;
    // Every frame's inputs made first, so only the crowd's updates run while counting.
    type Walker = (Vec3, [f32; 1], [LegPose; 2]);
    let frames: Vec<Vec<Walker>> = (0..400)
        .map(|k| {
            (0..n)
                .map(|i| {
                    let t = k as f32 / 60.0;
                    let times = [(t + 0.13 * i as f32) % c.walk.length()];
                    let legs = [0, 1].map(|s| {
                        gait::leg_pose(
                            &c.rig,
                            s,
                            c.walk.ankle_root_space(s, times[0]),
                            c.walk.toe_root_space(s, times[0]),
                        )
                        .foot()
                    });
                    (Vec3::new(-0.8 + 0.2 * i as f32, 0.0, 1.4 * t), times, legs)
                })
                .collect()
        })
        .collect();
    let mut solvers: Vec<FootIk> = (0..n).map(|_| FootIk::new(2).unwrap()).collect();
    let mut frame = CrowdUpdate::new();
    let mut counts = Vec::new();
    for (k, inputs) in frames.iter().enumerate() {
        let before = allocations();
        frame
            .update(
                &mut solvers,
                |i| {
                    let (root, times, legs) = &inputs[i];
                    FrameInput {
                        dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
                        root_position: *root,
                        root_rotation: Quat::IDENTITY,
                        root_velocity: Vec3::Z * 1.4,
                        yaw_rate: 0.0,
                        clips: &clips,
                        weights: &[1.0],
                        times: ClipTimes::PerClip(times),
                        legs,
                        run_weight: 0.0,
                        moving: true,
                        root_prediction: Default::default(),
                    }
                },
                &terrain,
                &config,
            )
            .unwrap();
        counts.push(allocations() - before);
    }
    assert!(solvers.iter().all(|ik| ik.prediction_queries() > 10));
    assert!(counts[0] > 0, "the first frame makes the hints' room");
    assert_eq!(
        counts[1..].iter().sum::<u64>(),
        0,
        "a crowd frame allocated after the first: {counts:?}"
    );
}
