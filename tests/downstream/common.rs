#![allow(dead_code)] // each program uses what its features allow
//! What every downstream program does with predict-core, whatever its features: a walk clip and
//! a terrain built in code, a solver stepped over it, its landings checked.

use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait};
use predict_core::config::PredictConfig;
use predict_core::curve::{Key, Vec3Curve};
use predict_core::glam::{Quat, Vec3};
use predict_core::phase::{FootSwing, PhaseCurves};
use predict_core::predict::{ClipTimes, FootIk, FrameInput, LegPose};
use predict_core::terrain::{Terrain, TriangleTerrain};

/// Walking speed of the clip, metres per second.
pub const SPEED: f32 = 1.2;

/// A one-second biped walk: each foot planted for 0.6 s (sliding back at `SPEED`), then swung
/// forward 0.4 s, lifted 8 cm at mid-swing; the ankle 0.1 m above the sole.
pub fn walk_clip() -> Clip {
    let foot = |x: f32, lift: f32| {
        // Stance from z = +0.36 to −0.36 over 0.6 s, then the swing back to the front.
        let at = |t: f32| {
            let u = (t - lift).rem_euclid(1.0);
            let z = if u < 0.4 {
                -0.36 + 0.72 * (u / 0.4)
            } else {
                0.36 - 0.72 * ((u - 0.4) / 0.6)
            };
            let y = if u < 0.4 { 0.1 + 0.08 * (core::f32::consts::PI * u / 0.4).sin() } else { 0.1 };
            Vec3::new(x, y, z)
        };
        let keys = |dz: f32| {
            (0..=40)
                .map(|i| {
                    let t = i as f32 / 40.0;
                    Key::linear(t, at(t) + Vec3::new(0.0, -0.1, dz) * f32::from(dz != 0.0))
                })
                .collect::<Vec<_>>()
        };
        FootCurves {
            ankle_root_space: Vec3Curve::new(keys(0.0)).expect("ankle keys"),
            toe_root_space: Vec3Curve::new(keys(0.15)).expect("toe keys"),
        }
    };
    let clip = Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: "code walk".into(),
        gait: Gait::Walk,
        direction: Direction::F,
        phases: PhaseCurves::biped(1.0, FootSwing::new(0.0, 0.4), FootSwing::new(0.5, 0.4))
            .expect("phases"),
        feet: vec![foot(0.1, 0.0), foot(-0.1, 0.5)],
        sync_markers: Vec::new(),
        root_velocity: Vec3::new(0.0, 0.0, SPEED),
        root_motion: predict_core::clip::RootMotion::constant(Vec3::Z * SPEED, 1.0, 0.9),
    };
    clip.validate().expect("a valid clip");
    clip
}

/// Flat ground at y = 0 from z = −2 m, a 10 cm step up at z = 1.5 m, 4 m wide.
pub fn step_terrain() -> TriangleTerrain {
    let quad = |z0: f32, z1: f32, y: f32, base: u32| {
        (
            [
                Vec3::new(-2.0, y, z0),
                Vec3::new(2.0, y, z0),
                Vec3::new(2.0, y, z1),
                Vec3::new(-2.0, y, z1),
            ],
            [[base, base + 2, base + 1], [base, base + 3, base + 2]],
        )
    };
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (z0, z1, y) in [(-2.0, 1.5, 0.0), (1.5, 6.0, 0.1)] {
        let (v, t) = quad(z0, z1, y, vertices.len() as u32);
        vertices.extend(v);
        triangles.extend(t);
    }
    // The riser.
    let b = vertices.len() as u32;
    vertices.extend([
        Vec3::new(-2.0, 0.0, 1.5),
        Vec3::new(2.0, 0.0, 1.5),
        Vec3::new(2.0, 0.1, 1.5),
        Vec3::new(-2.0, 0.1, 1.5),
    ]);
    triangles.extend([[b, b + 1, b + 2], [b, b + 2, b + 3]]);
    TriangleTerrain::new(vertices, triangles).expect("a valid terrain")
}

/// Walks `clip` over `terrain` for `seconds` at 60 Hz along +Z from z = 0, the root on the
/// ground under it; returns each predicted landing (world ankle target) and the largest pelvis
/// offset seen, after checking that every output is finite.
pub fn walk<T: Terrain + ?Sized>(clip: &Clip, terrain: &T, seconds: f32) -> (Vec<Vec3>, f32) {
    let config = PredictConfig::default();
    let mut ik = FootIk::new(clip.foot_count()).expect("a biped solver");
    let dt = 1.0 / 60.0;
    let mut landings = Vec::new();
    let mut pelvis = 0.0f32;
    let frames = (seconds / dt) as usize;
    for frame in 0..frames {
        let t = frame as f32 * dt;
        let z = SPEED * t;
        let ground = if z >= 1.5 { 0.1 } else { 0.0 };
        let legs: Vec<LegPose> = (0..clip.foot_count())
            .map(|f| LegPose {
                ankle: clip.ankle_root_space(f, t),
                toe: clip.toe_root_space(f, t),
                ..LegPose::default()
            })
            .collect();
        let out = *ik
            .update(
                &FrameInput {
                    dt,
                    root_position: Vec3::new(0.0, ground, z),
                    root_rotation: Quat::IDENTITY,
                    root_velocity: Vec3::new(0.0, 0.0, SPEED),
                    yaw_rate: 0.0,
                    clips: &[clip],
                    weights: &[1.0],
                    times: ClipTimes::PerClip(&[t]),
                    legs: &legs,
                    run_weight: 0.0,
                    moving: true,
                    root_prediction: Default::default(),
                },
                terrain,
                &config,
            )
            .expect("a valid frame");
        for foot in out.targets.feet() {
            assert!(foot.ankle_world.is_finite() && foot.tilt.is_finite());
        }
        assert!(out.targets.pelvis_offset.is_finite());
        pelvis = pelvis.max(out.targets.pelvis_offset.y.abs());
        for f in 0..clip.foot_count() {
            if out.lifted_off(f) {
                if let Some(plan) = &ik.debug()[f].plan {
                    landings.push(plan.landing);
                }
            }
        }
    }
    (landings, pelvis)
}

/// The checks every program makes: landings predicted, each with its ankle 0.1 m above one of
/// the two grounds, those wholly past the step on it.
pub fn check(landings: &[Vec3]) {
    assert!(landings.len() >= 4, "only {} landings predicted", landings.len());
    for l in landings {
        let on = |ground: f32| (l.y - (ground + 0.1)).abs() < 0.02;
        assert!(on(0.0) || on(0.1), "landing {l} is on neither ground");
        assert!(l.z < 1.6 || on(0.1), "landing {l} is past the step but not on it");
    }
    assert!(landings.iter().any(|l| l.z > 1.6), "no landing on the step");
}

/// 10,000 copies of one triangle: a degenerate tree. Built on a thread with a test thread's
/// 2 MiB stack, so a debug build that recursed over the tree would overflow it.
pub fn degenerate_terrain_on_small_stack() {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(|| {
            let v = vec![Vec3::ZERO, Vec3::X, Vec3::Z];
            let terrain = TriangleTerrain::new(v, vec![[0, 1, 2]; 10_000]).expect("terrain");
            assert_eq!(terrain.triangles().len(), 10_000);
        })
        .expect("thread")
        .join()
        .expect("building a degenerate terrain must not overflow a 2 MiB stack");
}
