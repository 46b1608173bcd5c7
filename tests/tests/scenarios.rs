//! The quality goals of BENCHMARK.md on the generated biped at 60 Hz, predictive against
//! reactive on identical input. Quality figures are deterministic, so these are assertions.
//!
//! `stairs_up_18cm` is not among them: the first step onto those stairs lands 0.72 m above the
//! raw landing (the flat-ground walk climbs three risers per stride), more than
//! `vertical_trace_height`, so prediction rejects it and reactive IK takes that step.

use predict_core::clip::Direction;
use predict_core::config::PredictConfig;
use predict_eval::metrics::{Metrics, measure};
use predict_eval::scenes::{self, Scene};
use predict_eval::sim::{Character, Mode, Schedule, simulate};

fn both(scene: &Scene) -> (Metrics, Metrics) {
    both_with(scene, Schedule::Walk)
}

fn both_with(scene: &Scene, schedule: Schedule) -> (Metrics, Metrics) {
    let terrain = scene.terrain().unwrap();
    let c = Character::generated();
    let config = PredictConfig::default();
    let run = |mode| {
        let r = simulate(
            &terrain,
            &c,
            schedule,
            mode,
            60,
            schedule.duration(),
            &config,
        )
        .unwrap();
        measure(&r, &terrain, &config)
    };
    (run(Mode::Reactive), run(Mode::Predictive))
}

fn check_obstacle(scene: &Scene, jerk: bool) {
    check_obstacle_with(scene, Schedule::Walk, jerk);
}

fn check_obstacle_with(scene: &Scene, schedule: Schedule, jerk: bool) {
    let (r, p) = both_with(scene, schedule);
    let name = format!("{} ({})", scene.name, schedule.name());
    assert!(
        r.swing_collision_frames > 0 || r.penetration_max_mm > 5.0,
        "{name}: reactive should struggle here: {r:?}"
    );
    assert_eq!(
        p.swing_collision_frames, 0,
        "{name}: predictive swing collisions: {p:?}"
    );
    assert!(
        p.penetration_max_mm <= 5.0,
        "{name}: predictive penetration {} mm",
        p.penetration_max_mm
    );
    let landing = p.landing_error_cm_p95.expect("predictions were made");
    assert!(landing <= 1.0, "{name}: landing error p95 {landing} cm");
    if jerk {
        assert!(
            p.pelvis_jerk_rms * 5.0 <= r.pelvis_jerk_rms,
            "{name}: pelvis jerk {} vs reactive {}",
            p.pelvis_jerk_rms,
            r.pelvis_jerk_rms
        );
    }
}

#[test]
fn stairs_predictive_clears_every_step() {
    for scene in [
        scenes::stairs(15, true),
        scenes::stairs(15, false),
        scenes::stairs(18, false),
    ] {
        check_obstacle(&scene, true);
    }
}

#[test]
fn boxes_predictive_steps_over() {
    for h in [10, 20, 30] {
        for at in [3.0, 3.37, 3.73] {
            check_obstacle(&scenes::single_box(h, at), false);
        }
    }
}

#[test]
fn bumps_predictive_is_clean_and_steady() {
    for (amp, wl, seed) in [(2, 0.3, 1), (5, 0.6, 2), (8, 1.0, 3), (5, 0.4, 4)] {
        let scene = scenes::bumps(amp, wl, seed);
        let (r, p) = both(&scene);
        let name = &scene.name;
        assert_eq!(p.swing_collision_frames, 0, "{name}: {p:?}");
        assert!(
            p.penetration_max_mm <= 5.0,
            "{name}: predictive penetration {} mm",
            p.penetration_max_mm
        );
        assert!(
            r.penetration_max_mm > 5.0,
            "{name}: reactive should penetrate: {r:?}"
        );
        assert!(
            p.pelvis_jerk_rms * 5.0 <= r.pelvis_jerk_rms,
            "{name}: jerk {} vs {}",
            p.pelvis_jerk_rms,
            r.pelvis_jerk_rms
        );
        assert!(p.landing_error_cm_p95.unwrap() <= 1.0, "{name}: {p:?}");
    }
}

#[test]
fn flat_ground_both_modes_agree() {
    let (r, p) = both(&scenes::flat());
    assert_eq!(r.swing_collision_frames, 0);
    assert_eq!(p.swing_collision_frames, 0);
    assert!((r.pelvis_jerk_rms - p.pelvis_jerk_rms).abs() < 1e-3);
    assert!((r.min_swing_clearance_cm - p.min_swing_clearance_cm).abs() < 0.1);
    assert!((r.stance_float_max_mm - p.stance_float_max_mm).abs() < 1.0);
}

#[test]
fn stairs_in_every_direction_predictive_clears_every_step() {
    for direction in [
        Direction::B,
        Direction::LF,
        Direction::RF,
        Direction::LB,
        Direction::RB,
    ] {
        let schedule = Schedule::Strafe {
            direction,
            run: false,
        };
        check_obstacle_with(&scenes::stairs(15, true), schedule, true);
    }
}

#[test]
fn strafing_on_flat_ground_keeps_the_feet_planted() {
    for direction in Direction::ALL {
        for run in [false, true] {
            let (r, p) = both_with(&scenes::flat(), Schedule::Strafe { direction, run });
            for m in [&r, &p] {
                assert_eq!(m.skating_ratio, 0.0, "{direction:?} run={run}: {m:?}");
                assert_eq!(m.swing_collision_frames, 0, "{direction:?}: {m:?}");
                assert!(m.stance_float_max_mm < 1.0, "{direction:?}: {m:?}");
            }
            assert!(
                p.landing_error_cm_p95.unwrap() <= 1.0,
                "{direction:?}: {p:?}"
            );
        }
    }
}

#[test]
fn weaving_up_stairs_predictive_clears_every_step() {
    let slalom = Schedule::Slalom {
        amplitude: 25f32.to_radians(),
        period: 4.0,
    };
    let (r, p) = both_with(&scenes::stairs(15, true), slalom);
    assert!(r.swing_collision_frames > 0, "{r:?}");
    assert_eq!(p.swing_collision_frames, 0, "{p:?}");
    assert!(p.penetration_max_mm <= 5.0, "{p:?}");
    assert!(
        p.pelvis_jerk_rms * 5.0 <= r.pelvis_jerk_rms,
        "{p:?} vs {r:?}"
    );
}

#[test]
fn turning_on_flat_ground_both_modes_agree() {
    for schedule in [
        Schedule::Slalom {
            amplitude: 25f32.to_radians(),
            period: 4.0,
        },
        Schedule::Spin {
            period: 4.0,
            run: false,
        },
    ] {
        let (r, p) = both_with(&scenes::flat(), schedule);
        let name = schedule.name();
        assert_eq!(p.swing_collision_frames, 0, "{name}: {p:?}");
        assert!(
            (r.pelvis_jerk_rms - p.pelvis_jerk_rms).abs() < 1e-3,
            "{name}"
        );
        assert!(
            (r.min_swing_clearance_cm - p.min_swing_clearance_cm).abs() < 0.1,
            "{name}"
        );
        assert!(
            (r.stance_float_max_mm - p.stance_float_max_mm).abs() < 1.0,
            "{name}"
        );
    }
}
