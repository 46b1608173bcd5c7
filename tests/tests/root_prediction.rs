//! Where the root will be at landing: by velocity (the default), by the clips' root motion, or
//! along a trajectory the caller knows; and motion capture played by its own root motion.

use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::{
    ClipTimes, FootIk, FrameInput, LegPose, RootPrediction, SolveError, TrajectoryPoint,
};
use predict_eval::gait;
use predict_eval::metrics::measure;
use predict_eval::scenes;
use predict_eval::sim::{Character, Mode, Take, TakePrediction, simulate, simulate_take};

/// The generated biped's walk over `terrain` for 4 s at 60 Hz, each frame's root prediction
/// from `prediction(k, root)`; the landings planned.
fn landings(
    terrain: &predict_core::terrain::TriangleTerrain,
    prediction: impl Fn(usize, Vec3, &mut Vec<TrajectoryPoint>) -> bool,
) -> Vec<Vec3> {
    let c = Character::generated();
    let clips = [&c.walk];
    let mut ik = FootIk::new(2).unwrap();
    let mut out = Vec::new();
    let mut points = Vec::new();
    for k in 0..240 {
        let t = k as f32 / 60.0;
        let times = [t % c.walk.length()];
        let legs: [LegPose; 2] = [0, 1].map(|s| {
            gait::leg_pose(
                &c.rig,
                s,
                c.walk.ankle_root_space(s, times[0]),
                c.walk.toe_root_space(s, times[0]),
            )
            .foot()
        });
        let root = Vec3::new(0.0, 0.0, 1.4 * t);
        points.clear();
        let trajectory = prediction(k, root, &mut points);
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
            root_position: root,
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * 1.4,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[1.0],
            times: ClipTimes::PerClip(&times),
            legs: &legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: match (trajectory, points.is_empty()) {
                (true, false) => RootPrediction::Trajectory(&points),
                (true, true) => RootPrediction::RootMotion,
                _ => RootPrediction::Velocity,
            },
        };
        let frame = *ik
            .update(&input, terrain, &PredictConfig::default())
            .unwrap();
        for f in 0..2 {
            if frame.lifted_off(f)
                && let Some(plan) = ik.debug()[f].plan
            {
                out.push(plan.landing);
            }
        }
    }
    out
}

#[test]
fn root_motion_and_a_straight_trajectory_agree_with_the_velocity_they_match() {
    let terrain = scenes::bumps(5, 0.6, 2).terrain().unwrap();
    let by_velocity = landings(&terrain, |_, _, _| false);
    // The generated walk's root motion is its constant 1.4 m/s.
    let by_motion = landings(&terrain, |_, _, _| true);
    // The same straight path, as points every 50 ms for 1.5 s.
    let by_points = landings(&terrain, |_, root, points| {
        points.extend((1..=30).map(|i| {
            let time = i as f32 * 0.05;
            TrajectoryPoint {
                time,
                position: root + Vec3::Z * (1.4 * time),
                yaw: 0.0,
            }
        }));
        true
    });
    assert!(by_velocity.len() >= 6, "{} landings", by_velocity.len());
    for other in [&by_motion, &by_points] {
        assert_eq!(other.len(), by_velocity.len());
        for (a, b) in other.iter().zip(&by_velocity) {
            assert!((*a - *b).length() < 1e-3, "{a} against {b}");
        }
    }
}

#[test]
fn a_trajectory_that_does_not_go_forward_in_time_is_refused() {
    let terrain = scenes::flat().terrain().unwrap();
    let c = Character::generated();
    let clips = [&c.walk];
    let legs = [LegPose::default(); 2];
    let p = |time: f32| TrajectoryPoint {
        time,
        position: Vec3::Z * time,
        yaw: 0.0,
    };
    for bad in [
        vec![],
        vec![p(0.2), p(0.1)],
        vec![p(0.0)],
        vec![p(f32::NAN)],
        vec![TrajectoryPoint {
            yaw: f32::INFINITY,
            ..p(0.1)
        }],
    ] {
        let mut ik = FootIk::new(2).unwrap();
        let input = FrameInput {
            dt: 1.0 / 60.0,
            root_position: Vec3::ZERO,
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[1.0],
            times: ClipTimes::PerClip(&[0.0]),
            legs: &legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: RootPrediction::Trajectory(&bad),
        };
        assert_eq!(
            ik.update(&input, &terrain, &PredictConfig::default())
                .unwrap_err(),
            SolveError::BadInput("root_prediction"),
            "{bad:?}"
        );
    }
}

/// The weaving walk's yaw rate changes within each swing: the velocity at lift-off misses the
/// landing by about 10 cm, the trajectory its schedule knows lands within 1 cm.
#[test]
fn a_weaving_walk_lands_where_its_trajectory_says() {
    let c = Character::generated();
    for (scene, schedule) in predict_eval::scenarios() {
        if !schedule.turns() || !scene.name.contains("slalom") {
            continue;
        }
        let terrain = scene.terrain().unwrap();
        let config = PredictConfig::default();
        for fps in [30, 60] {
            let run =
                simulate(&terrain, &c, schedule, Mode::Predictive, fps, 8.0, &config).unwrap();
            let m = measure(&run, &terrain, &config);
            let e = m.landing_error_cm_p95.unwrap();
            assert!(
                e <= 1.0,
                "{} at {fps} Hz: landing error p95 {e:.2} cm",
                scene.name
            );
        }
    }
}

fn takes() -> Vec<Take> {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/assets/mocap-bandai");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    paths.sort();
    paths.iter().map(|p| Take::from_bvh(p).unwrap()).collect()
}

/// The six takes over flat ground and seven obstacles, played by their root motion: each crosses
/// every obstacle (no obstacle's figures are its flat ones); on flat ground prediction and
/// reactive IK are the raw take (they have nothing to fix there); the walks' swings never meet
/// the ground; no take's predictive swings collide more than its reactive ones; and predicting
/// from the root motion lands nearer than from the velocity.
#[test]
fn takes_played_by_their_root_motion_cross_the_obstacles() {
    let names = [
        "flat",
        "stairs_up_15cm",
        "stairs_down_15cm",
        "stairs_up_18cm",
        "slope_up_20deg",
        "slope_down_20deg",
        "bumps_5cm_60cm_seed2",
        "box_20cm_at_337cm",
    ];
    let scenes: Vec<_> = scenes::all()
        .into_iter()
        .filter(|s| names.contains(&s.name.as_str()))
        .collect();
    assert_eq!(scenes.len(), names.len());
    for take in takes() {
        let config = take.config();
        let walks = take.name.starts_with("walk");
        let mut flat = None;
        for scene in &scenes {
            let terrain = scene.terrain().unwrap();
            let run = |mode, prediction| {
                let r = simulate_take(&terrain, &take, mode, prediction, 60, &config).unwrap();
                measure(&r, &terrain, &config)
            };
            let reactive = run(Mode::Reactive, TakePrediction::RootMotion);
            let predictive = run(Mode::Predictive, TakePrediction::RootMotion);
            let by_velocity = run(Mode::Predictive, TakePrediction::Velocity);
            let raw = run(Mode::Raw, TakePrediction::RootMotion);
            let at = format!("{} on {}", take.name, scene.name);
            if scene.name == "flat" {
                for m in [&reactive, &predictive] {
                    assert!(m.skating_ratio <= raw.skating_ratio + 0.005, "{at}");
                    assert!(
                        m.stance_float_max_mm <= raw.stance_float_max_mm + 2.0,
                        "{at}"
                    );
                }
                flat = Some(predictive);
            } else {
                let flat = flat.as_ref().expect("flat comes first");
                assert!(
                    (
                        predictive.stance_float_max_mm,
                        predictive.skating_ratio,
                        predictive.pelvis_jerk_rms
                    ) != (
                        flat.stance_float_max_mm,
                        flat.skating_ratio,
                        flat.pelvis_jerk_rms
                    ) || reactive.penetration_max_mm > 1.0,
                    "{at}: the take does not reach the obstacle"
                );
            }
            if walks {
                assert_eq!(predictive.swing_collision_frames, 0, "{at}");
            }
            assert!(
                predictive.swing_collision_frames <= reactive.swing_collision_frames,
                "{at}: {} swing-collision frames against reactive's {}",
                predictive.swing_collision_frames,
                reactive.swing_collision_frames
            );
            if let (Some(a), Some(b)) = (
                predictive.landing_error_cm_p95,
                by_velocity.landing_error_cm_p95,
            ) {
                assert!(
                    a <= b,
                    "{at}: root motion lands {a:.2} cm off, the velocity {b:.2}"
                );
            }
        }
    }
}
