//! Predictor behaviour on the generated biped and scenes: flat-ground agreement, landings on the
//! swept ground at the predicted time, frame-rate independence, smooth rejections, quadrupeds.

use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait};
use predict_core::config::PredictConfig;
use predict_core::curve::{Key, Vec3Curve};
use predict_core::glam::{Quat, Vec3};
use predict_core::phase::{FootSwing, PhaseCurves};
use predict_core::predict::{ClipTimes, FootIk, FrameInput, FrameOutput, LegPose, Rejection};
use predict_core::reactive::{ReactiveConfig, ReactiveFootIk};
use predict_core::terrain::{HitStatus, TriangleTerrain};
use predict_eval::gait;
use predict_eval::scenes;
use predict_eval::sim::{Character, Mode, Schedule, simulate};

fn walk_frames(
    terrain: &TriangleTerrain,
    fps: u32,
    seconds: f32,
    config: &PredictConfig,
    mut each: impl FnMut(usize, &FootIk),
) {
    walk_frames_with_input(terrain, fps, seconds, |_| *config, |k, ik, _| each(k, ik));
}

/// As [`walk_frames`], with frame `k`'s configuration from `config_at(k)`, also handing over
/// each frame's input.
fn walk_frames_with_input(
    terrain: &TriangleTerrain,
    fps: u32,
    seconds: f32,
    config_at: impl Fn(usize) -> PredictConfig,
    mut each: impl FnMut(usize, &FootIk, &FrameInput<'_>),
) {
    let c = Character::generated();
    let clips = [&c.walk];
    let mut ik = FootIk::new(2).unwrap();
    let n = (seconds * fps as f32) as usize;
    for k in 0..n {
        let t = k as f32 / fps as f32;
        let times = [t % c.walk.length()];
        let legs = [0, 1].map(|s| {
            gait::leg_pose(
                &c.rig,
                s,
                c.walk.ankle_root_space(s, times[0]),
                c.walk.toe_root_space(s, times[0]),
            )
            .foot()
        });
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / fps as f32 },
            root_position: Vec3::new(0.0, 0.0, 1.4 * t),
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * 1.4,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[1.0],
            times: ClipTimes::PerClip(&times),
            legs: &legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: Default::default(),
        };
        ik.update(&input, terrain, &config_at(k)).unwrap();
        each(k, &ik, &input);
    }
}

#[test]
fn flat_ground_prediction_agrees_with_reactive_within_1mm() {
    let terrain = scenes::flat().terrain().unwrap();
    let c = Character::generated();
    let config = PredictConfig::default();
    let r = simulate(
        &terrain,
        &c,
        Schedule::Walk,
        Mode::Reactive,
        60,
        6.0,
        &config,
    )
    .unwrap();
    let p = simulate(
        &terrain,
        &c,
        Schedule::Walk,
        Mode::Predictive,
        60,
        6.0,
        &config,
    )
    .unwrap();
    for (a, b) in r.frames.iter().zip(&p.frames) {
        assert!(
            (a.pelvis - b.pelvis).abs() < 1e-3,
            "pelvis at {}: {} vs {}",
            a.time,
            a.pelvis,
            b.pelvis
        );
        for side in 0..2 {
            let d = a.feet[side].ankle.distance(b.feet[side].ankle);
            assert!(d < 1e-3, "foot {side} at {}: {d} m apart", a.time);
        }
    }
    // Prediction ran (it is not reactive in disguise) and made far fewer terrain queries.
    assert!(p.prediction_queries > 10);
    assert!(
        p.prediction_queries * 5 < r.reactive_traces,
        "{} vs {}",
        p.prediction_queries,
        r.reactive_traces
    );
}

#[test]
fn landing_is_sweep_hit_plus_foot_height_and_reached_on_time() {
    // Curbs of 10 and 20 cm: flat treads, so the foot rests on the box's own contact height.
    let terrain = scenes::single_box(20, 3.37).terrain().unwrap();
    let config = PredictConfig::default();
    let mut checked = 0;
    let mut pending: [Option<Vec3>; 2] = [None; 2];
    let mut arrivals = 0;
    let mut prev_swing = [false; 2];
    walk_frames(&terrain, 60, 7.0, &config, |_, ik| {
        let (out, debug) = (ik.output(), ik.debug());
        for f in 0..2 {
            let d = &debug[f];
            if out.lifted_off(f) {
                if let (Some(plan), Some(hit)) = (d.plan, d.landing.hit) {
                    if hit.status == HitStatus::Clear
                        && hit.normal.y > 0.999
                        && (plan.end_tilt * Vec3::Y).y > 0.999
                    {
                        let sweep = d.landing.sweep.unwrap();
                        let sole = sweep.center.y - sweep.half_extents.y - hit.time_of_impact;
                        assert!(
                            (plan.landing.y - (sole + config.foot_height_modify)).abs() < 1e-4,
                            "{} vs {}",
                            plan.landing.y,
                            sole
                        );
                        checked += 1;
                    }
                }
                pending[f] = d.plan.map(|p| p.landing);
            }
            if prev_swing[f] && !out.in_swing[f] {
                if let Some(landing) = pending[f].take() {
                    let at = out.targets.feet()[f].ankle_world;
                    assert!(
                        at.distance(landing) < 1e-3,
                        "foot {f} touched down at {at}, predicted {landing}"
                    );
                    arrivals += 1;
                }
            }
            prev_swing[f] = out.in_swing[f];
        }
    });
    assert!(checked >= 5, "{checked} landings checked");
    assert!(arrivals >= 5, "{arrivals} arrivals checked");
}

#[test]
fn landings_agree_at_30_60_and_144_hz() {
    let terrain = scenes::bumps(5, 0.6, 2).terrain().unwrap();
    let config = PredictConfig::default();
    let landings = |fps: u32| {
        let mut v: [Vec<Vec3>; 2] = [Vec::new(), Vec::new()];
        walk_frames(&terrain, fps, 6.0, &config, |_, ik| {
            let (out, debug) = (ik.output(), ik.debug());
            for f in 0..2 {
                let d = &debug[f];
                if out.lifted_off(f) {
                    if let Some(p) = d.plan {
                        v[f].push(p.landing);
                    }
                }
            }
        });
        v
    };
    let (a, b, c) = (landings(30), landings(60), landings(144));
    for f in 0..2 {
        let n = a[f].len().min(b[f].len()).min(c[f].len());
        assert!(n >= 5, "foot {f}: {n} landings");
        for i in 0..n {
            assert!(
                a[f][i].distance(b[f][i]) < 5e-3 && b[f][i].distance(c[f][i]) < 5e-3,
                "foot {f} landing {i}: {} {} {}",
                a[f][i],
                b[f][i],
                c[f][i]
            );
        }
    }
}

/// Rejections hand over to reactive IK smoothly: the final offsets change per frame by no more
/// than the blend and the reactive interpolation allow.
#[test]
fn rejections_never_jump() {
    let config = PredictConfig::default();
    let dt = 1.0 / 60.0;
    // A wall too high to step over (transition), a tall block (landing too high / start inside),
    // and a pit (no landing hit).
    let cases = [
        ("wall", scenes::single_box(80, 3.0)),
        ("pit", {
            let mut s = scenes::single_box(10, 3.0);
            for v in &mut s.vertices {
                if v.z > 3.5 {
                    v.y -= 2.0;
                }
            }
            s
        }),
    ];
    for (name, scene) in cases {
        let terrain = scene.terrain().unwrap();
        let mut prev: Option<[Vec3; 2]> = None;
        let mut prev_pelvis = 0.0f32;
        let mut rejections = 0;
        walk_frames(&terrain, 60, 6.0, &config, |k, ik| {
            let (out, debug) = (ik.output(), ik.debug());
            rejections += (0..2)
                .filter(|&f| out.lifted_off(f))
                .filter(|&f| debug[f].rejection.is_some())
                .count();
            let offs = [0, 1].map(|f| out.targets.feet()[f].offset_world);
            if let Some(p) = prev {
                for f in 0..2 {
                    // Reactive IK moves at most 30/s of a gap below 2.5 m; the blend at
                    // feet_interp_speed of the gap between the two.
                    let bound = 2.5 * 30.0 * dt + 2.5 * config.feet_interp_speed * dt;
                    let step = offs[f].distance(p[f]);
                    assert!(
                        step <= bound,
                        "{name}: foot {f} offset jumped {step} m at frame {k}"
                    );
                }
                let pj = (out.targets.pelvis_offset.y - prev_pelvis).abs();
                assert!(
                    pj <= 2.5 * 15.0 * dt + 2.5 * config.feet_interp_speed * dt,
                    "{name}: pelvis jumped {pj} at {k}"
                );
            }
            prev = Some(offs);
            prev_pelvis = out.targets.pelvis_offset.y;
        });
        assert!(
            rejections > 0,
            "{name}: the scene should reject a prediction"
        );
    }
}

/// The reactive baseline inside the solver continues from the predictive targets last shown
/// whenever it starts to run again (it is not traced while prediction holds all the weight), and
/// until then its output is the pose it would continue from. Up a staircase, prediction switched
/// off and on again every second, so reactive IK starts over from feet raised or lowered.
#[test]
fn reactive_ik_takes_over_from_the_predictive_targets_last_shown() {
    let terrain = scenes::bumps(8, 1.5, 7).terrain().unwrap();
    let config_at = |k: usize| PredictConfig {
        is_apply_predict_ik: (k / 60).is_multiple_of(2),
        ..PredictConfig::default()
    };
    let mut last: Option<FrameOutput> = None;
    let (mut restarts, mut following) = (0, 0);
    walk_frames_with_input(&terrain, 60, 8.0, config_at, |k, ik, input| {
        let out = *ik.output();
        let raw = [0, 1].map(|f| input.root_position + input.root_rotation * input.legs[f].ankle);
        if out.reactive_ran {
            if let Some(prev) = last.filter(|p| !p.reactive_ran) {
                let mut expected = ReactiveFootIk::new(2);
                expected.follow(&prev.predictive);
                // The solver's own ankle heights (the configuration's, here).
                let heights = [PredictConfig::default().foot_height_modify; 2];
                let expected = expected
                    .update(
                        input.dt,
                        input.root_position.y,
                        &raw,
                        &heights,
                        &terrain,
                        &ReactiveConfig::default(),
                    )
                    .unwrap();
                assert_eq!(out.reactive, expected, "frame {k}");
                // Not trivially: the feet were off the animation when it took over.
                if prev
                    .predictive
                    .feet()
                    .iter()
                    .any(|f| f.offset_world.y.abs() > 0.01)
                {
                    restarts += 1;
                }
            }
        } else {
            for f in 0..2 {
                let (r, p) = (out.reactive.feet()[f], out.predictive.feet()[f]);
                assert_eq!(r.offset_world, p.offset_world, "frame {k}");
                assert_eq!(r.ankle_world, raw[f] + p.offset_world, "frame {k}");
                assert_eq!(r.tilt, p.tilt, "frame {k}");
            }
            assert_eq!(out.reactive.pelvis_offset, out.predictive.pelvis_offset);
            following += 1;
        }
        last = Some(out);
    });
    assert!(
        restarts >= 2 && following > 0,
        "{restarts} restarts from moved feet, {following} frames following"
    );
}

#[test]
fn rejection_reasons_name_the_obstacle() {
    let terrain = scenes::single_box(80, 3.0).terrain().unwrap();
    let config = PredictConfig::default();
    let mut seen = Vec::new();
    walk_frames(&terrain, 60, 4.0, &config, |_, ik| {
        let (out, debug) = (ik.output(), ik.debug());
        for (f, d) in debug.iter().enumerate() {
            if let Some(r) = d.rejection {
                if out.lifted_off(f) {
                    seen.push(r);
                }
            }
        }
    });
    assert!(
        seen.iter().any(|r| matches!(
            r,
            Rejection::TransitionTooHigh { .. } | Rejection::LandingTooHigh { .. }
        )),
        "{seen:?}"
    );
}

/// A four-footed trot: diagonal pairs swing together, each foot with its own phase curve, the
/// same code path as a biped.
#[test]
fn quadruped_trots_over_bumps_with_four_predicted_feet() {
    let length = 0.8;
    let speed = 1.5;
    let mut feet = Vec::new();
    let mut swings = Vec::new();
    // Feet: 0 front-left, 1 front-right, 2 hind-left, 3 hind-right; diagonals 0+3 and 1+2.
    for (f, (x, z, lift)) in [
        (0.15, 0.5, 0.0),
        (-0.15, 0.5, 0.4),
        (0.15, -0.5, 0.4),
        (-0.15, -0.5, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let _ = f;
        let mut ankle = Vec::new();
        let mut toe = Vec::new();
        for k in 0..=48 {
            let t = length * k as f32 / 48.0;
            let s = ((t - lift) / length).rem_euclid(1.0);
            let half = speed * length * 0.25;
            let (along, h) = if s < 0.5 {
                let u = s * 2.0;
                (
                    -half + 2.0 * half * u,
                    0.08 * (u * core::f32::consts::PI).sin(),
                )
            } else {
                (half - 2.0 * half * (s - 0.5) * 2.0, 0.0)
            };
            let p = Vec3::new(x, 0.06 + h, z + along);
            ankle.push(Key::linear(t, p));
            toe.push(Key::linear(t, p + Vec3::new(0.0, -0.04, 0.06)));
        }
        feet.push(FootCurves {
            ankle_root_space: Vec3Curve::new(ankle).unwrap(),
            toe_root_space: Vec3Curve::new(toe).unwrap(),
        });
        swings.push(vec![FootSwing::new(lift, length * 0.5)]);
    }
    let clip = Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: "trot".into(),
        gait: Gait::Walk,
        direction: Direction::F,
        phases: PhaseCurves::new(length, true, swings).unwrap(),
        feet,
        sync_markers: vec![],
        root_velocity: Vec3::Z * speed,
        root_motion: predict_core::clip::RootMotion::constant(Vec3::Z * speed, length, 0.5),
    };
    let terrain = scenes::bumps(5, 0.6, 2).terrain().unwrap();
    let config = PredictConfig::default()
        .with_foot_height_modify(0.06)
        .with_foot_box_trace_half_size(Vec3::new(0.03, 0.05, 0.04));
    let clips = [&clip];
    let mut ik = FootIk::new(4).unwrap();
    let mut plans = [0; 4];
    for k in 0..360 {
        let t = k as f32 / 60.0;
        let times = [t % length];
        let legs: Vec<LegPose> = (0..4)
            .map(|f| {
                let a = clip.ankle_root_space(f, times[0]);
                LegPose {
                    ankle: a,
                    toe: clip.toe_root_space(f, times[0]),
                }
            })
            .collect();
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
            root_position: Vec3::new(0.0, 0.0, speed * t),
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * speed,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[1.0],
            times: ClipTimes::PerClip(&times),
            legs: &legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: Default::default(),
        };
        let out = *ik.update(&input, &terrain, &config).unwrap();
        assert_eq!(out.targets.feet().len(), 4);
        for f in 0..4 {
            let d = &ik.debug()[f];
            if out.lifted_off(f) && d.plan.is_some() {
                plans[f] += 1;
            }
            assert!(out.targets.feet()[f].ankle_world.is_finite());
        }
    }
    for (f, n) in plans.iter().enumerate() {
        assert!(*n >= 5, "foot {f} planned {n} swings");
    }
}

/// Clips not kept in step (`ClipTimes::Unsynced`, as Bevy plays them), the walk sped up by 1.5:
/// each swing's predicted duration is its remaining clip time over the speed, and the foot
/// touches down where and when it was predicted to.
#[test]
fn an_unsynced_clip_at_its_own_speed_lands_when_predicted() {
    let terrain = scenes::single_box(10, 3.37).terrain().unwrap();
    let config = PredictConfig::default();
    let c = Character::generated();
    let clips = [&c.walk];
    let speed = 1.5f32;
    let mut ik = FootIk::new(2).unwrap();
    let (mut pending, mut prev_swing) = ([None::<(Vec3, f32)>; 2], [false; 2]);
    let (mut lifts, mut arrivals) = (0, 0);
    let fps = 60.0;
    for k in 0..(6.0 * fps) as usize {
        let t = k as f32 / fps;
        let times = [(t * speed) % c.walk.length()];
        let legs = [0, 1].map(|s| {
            gait::leg_pose(
                &c.rig,
                s,
                c.walk.ankle_root_space(s, times[0]),
                c.walk.toe_root_space(s, times[0]),
            )
            .foot()
        });
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / fps },
            root_position: Vec3::new(0.0, 0.0, 1.4 * speed * t),
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * 1.4 * speed,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[1.0],
            times: ClipTimes::Unsynced {
                times: &times,
                speeds: &[speed],
            },
            legs: &legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: Default::default(),
        };
        let out = *ik.update(&input, &terrain, &config).unwrap();
        for f in 0..2 {
            let d = &ik.debug()[f];
            if out.lifted_off(f) {
                let own = c.walk.phases.remaining_swing(f, times[0]);
                assert!(
                    (d.predicted_duration - own / speed).abs() < 1e-4,
                    "foot {f}: {} s predicted, {} s of clip at {speed}×",
                    d.predicted_duration,
                    own
                );
                pending[f] = d.plan.map(|p| (p.landing, t + d.predicted_duration));
                lifts += 1;
            }
            if prev_swing[f] && !out.in_swing[f] {
                if let Some((landing, due)) = pending[f].take() {
                    let at = out.targets.feet()[f].ankle_world;
                    assert!(
                        at.distance(landing) < 1e-3,
                        "foot {f} touched down at {at}, predicted {landing}"
                    );
                    assert!(
                        (t - due).abs() <= 1.0 / fps + 1e-4,
                        "landed at {t}, due {due}"
                    );
                    arrivals += 1;
                }
            }
            prev_swing[f] = out.in_swing[f];
        }
    }
    assert!(
        lifts >= 8 && arrivals >= 6,
        "{lifts} lift-offs, {arrivals} arrivals"
    );
}

/// A walk cross-fading into a run (and a stand into a walk) changes the blend under swings in
/// flight: each is planned again from where the foot is shown. The foot never drops by a jump
/// (it eases down to a lower plan; it rises at once only where the new plan must clear ground
/// the last did not see), the pelvis does not jump, and up the 15 cm stairs the switch lands
/// every foot clear of the steps at 30 and 60 Hz, as a steady walk does.
#[test]
fn a_blend_changing_mid_swing_is_planned_again_without_a_jump() {
    use predict_eval::metrics::measure;
    use predict_eval::sim::{Driver, Walker};

    let c = Character::generated();
    let config = c.config();
    for (scene, schedule) in [
        (scenes::stairs(15, true), Schedule::WalkToRun { at: 2.0 }),
        (
            scenes::flat(),
            Schedule::IdleWalkIdle {
                start: 1.0,
                stop: 5.0,
            },
        ),
    ] {
        let terrain = scene.terrain().unwrap();
        let fps = 60;
        let dt = 1.0 / fps as f32;
        let mut walker = Walker::for_character(&terrain, Mode::Predictive, -1.0, 30.0, &c);
        let mut replans = [0u32; 2];
        let mut last: Option<([f32; 2], f32)> = None;
        let mut replanned_frames = 0;
        // The largest frame-to-frame change of a swinging foot's offset from the animation,
        // and of the pelvis, on frames with and without a re-plan.
        let (mut steady, mut steady_pelvis) = (0.0_f32, 0.0_f32);
        let (mut worst_drop, mut worst_rise, mut worst_pelvis) = (0.0_f32, 0.0_f32, 0.0_f32);
        for k in 0..(schedule.duration() * fps as f32) as usize {
            let t = k as f32 * dt;
            let (move_weight, run_weight) = schedule.weights(t);
            let driver = Driver::Gait {
                character: &c,
                move_weight,
                run_weight,
                heading: schedule.heading(t),
                ahead: None,
            };
            let frame = walker.step(&terrain, driver, &config, dt).unwrap();
            let ik = walker.ik();
            let out = ik.output();
            let offsets = [0, 1].map(|f| out.predictive.feet()[f].offset_world.y);
            // World height (the root rises on the stairs).
            let pelvis = frame.pelvis;
            let now = [0, 1].map(|f| ik.debug()[f].replans);
            if let Some((before, pelvis_before)) = last {
                let dp = (pelvis - pelvis_before).abs();
                for f in 0..2 {
                    if !out.in_swing[f] {
                        continue;
                    }
                    let d = offsets[f] - before[f];
                    if now[f] > replans[f] {
                        replanned_frames += 1;
                        worst_drop = worst_drop.max(-d);
                        worst_rise = worst_rise.max(d);
                    } else {
                        steady = steady.max(d.abs());
                    }
                }
                if (0..2).any(|f| now[f] > replans[f]) {
                    worst_pelvis = worst_pelvis.max(dp);
                } else {
                    steady_pelvis = steady_pelvis.max(dp);
                }
            }
            replans = now;
            last = Some((offsets, pelvis));
        }
        println!(
            "{}: {replanned_frames} re-plans; a foot dropped at most {:.1} mm on one and rose \
             {:.1} mm (steady frames move it up to {:.1} mm), the pelvis {:.1} mm (steady: \
             {:.1} mm)",
            scene.name,
            worst_drop * 1e3,
            worst_rise * 1e3,
            steady * 1e3,
            worst_pelvis * 1e3,
            steady_pelvis * 1e3
        );
        // A re-plan never drops a foot (it eases down); it lifts one at once where the new plan
        // must clear ground the last did not see.
        assert!(
            worst_drop < 0.02,
            "{}: a re-plan dropped a foot",
            scene.name
        );
        assert!(
            worst_pelvis < 0.005,
            "{}: a re-plan moved the pelvis",
            scene.name
        );
        assert!(
            replanned_frames >= 2,
            "{}: {replanned_frames} re-plans",
            scene.name
        );
    }
    // Up the stairs, the switch collides nowhere.
    let stairs = scenes::stairs(15, true).terrain().unwrap();
    let switch = Schedule::WalkToRun { at: 2.0 };
    for fps in [30, 60] {
        let run = simulate(
            &stairs,
            &c,
            switch,
            Mode::Predictive,
            fps,
            switch.duration(),
            &config,
        )
        .unwrap();
        let m = measure(&run, &stairs, &config);
        assert_eq!(m.swing_collision_frames, 0, "{fps} Hz");
        assert!(
            m.penetration_max_mm <= 5.0,
            "{fps} Hz: {}",
            m.penetration_max_mm
        );
    }
}
