//! What a new user trips on, each refused with an error instead of a panic or a silent fault:
//! clips read from JSON are validated, too many clips or feet are refused, a frame that fails
//! leaves the solver as it was, a terrain that refuses queries never fails a frame half-way, and
//! reactive IK stands each foot at the solver's own ankle height.

use predict_core::blend::BlendError;
use predict_core::clip::Clip;
use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::phase::MAX_FEET;
use predict_core::predict::{ClipTimes, FootIk, FrameInput, LegPose, Rejection, SolveError};
use predict_core::reactive::{ReactiveConfig, ReactiveFootIk};
use predict_core::terrain::{
    BoxSweep, ProfileQuery, Ray, RayHit, SweepHit, Terrain, TerrainError, TriangleTerrain,
};
use predict_eval::gait;
use predict_eval::scenes;
use predict_eval::sim::Character;

/// The generated biped's walk at clip time `t`, its root at `z`.
fn legs(c: &Character, t: f32) -> [LegPose; 2] {
    [0, 1].map(|s| {
        gait::leg_pose(
            &c.rig,
            s,
            c.walk.ankle_root_space(s, t),
            c.walk.toe_root_space(s, t),
        )
        .foot()
    })
}

/// Frame `k` of a 60 Hz walk along +Z at 1.4 m/s.
fn walk_input<'a>(
    clips: &'a [&'a Clip],
    times: &'a [f32; 1],
    legs: &'a [LegPose],
    k: usize,
) -> FrameInput<'a> {
    let t = k as f32 / 60.0;
    FrameInput {
        dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
        root_position: Vec3::new(0.0, 0.0, 1.4 * t),
        root_rotation: Quat::IDENTITY,
        root_velocity: Vec3::Z * 1.4,
        yaw_rate: 0.0,
        clips,
        weights: &[1.0],
        times: ClipTimes::PerClip(times),
        legs,
        run_weight: 0.0,
        moving: true,
        root_prediction: Default::default(),
    }
}

#[test]
fn a_clip_whose_phases_and_curves_disagree_is_refused_when_read() {
    let c = Character::generated();
    let mut json: serde_json::Value = serde_json::to_value(&c.walk).unwrap();
    let feet = json["feet"].as_array().unwrap().clone();
    json["feet"] = serde_json::Value::Array([feet.clone(), feet].concat());
    let err = serde_json::from_value::<Clip>(json.clone()).unwrap_err();
    assert!(
        err.to_string()
            .contains("phases have 2 feet but foot curves are given for 4"),
        "{err}"
    );
    // The same through curve-bake's reader, which names the file.
    let path = std::env::temp_dir().join(format!("bad-feet-{}.clip.json", std::process::id()));
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    let err = curve_bake::read_clip(&path).unwrap_err().to_string();
    std::fs::remove_file(&path).ok();
    assert!(
        err.contains(&path.display().to_string()) && err.contains("feet"),
        "{err}"
    );
    // And a clip built in code with the same fault is refused by the solver, not a panic.
    let mut bad = c.walk.clone();
    bad.feet.truncate(1);
    let clips = [&bad];
    let legs = legs(&c, 0.0);
    let mut ik = FootIk::new(2).unwrap();
    let err = ik
        .update(
            &walk_input(&clips, &[0.0], &legs, 0),
            &scenes::flat().terrain().unwrap(),
            &PredictConfig::default(),
        )
        .unwrap_err();
    assert!(
        matches!(err, SolveError::FootCount { clip: 0, .. }),
        "{err}"
    );
}

#[test]
fn more_clips_than_a_blend_holds_are_refused() {
    let c = Character::generated();
    let terrain = scenes::flat().terrain().unwrap();
    let legs = legs(&c, 0.0);
    let mut ik = FootIk::new(2).unwrap();
    for (clips, weights) in [(13, 12), (13, 13), (40, 1)] {
        let clips = vec![&c.walk; clips];
        let weights = vec![1.0 / weights as f32; weights];
        let times = vec![0.0; clips.len()];
        let input = FrameInput {
            clips: &clips,
            weights: &weights,
            times: ClipTimes::PerClip(&times),
            ..walk_input(&[], &[0.0], &legs, 0)
        };
        let err = ik
            .update(&input, &terrain, &PredictConfig::default())
            .unwrap_err();
        assert_eq!(
            err,
            SolveError::Blend(BlendError::TooManyClips(clips.len())),
            "{err}"
        );
    }
}

#[test]
fn a_solver_for_no_feet_or_too_many_is_refused() {
    for n in [0, MAX_FEET + 1, 100] {
        let err = FootIk::new(n).unwrap_err();
        assert_eq!(err, SolveError::SolverFeet { found: n });
        assert!(err.to_string().contains(&n.to_string()), "{err}");
    }
    for n in 1..=MAX_FEET {
        assert_eq!(FootIk::new(n).unwrap().foot_count(), n);
    }
}

/// A frame refused for its input leaves the solver exactly as it was: the frames after it give
/// what they give without it, bit for bit, whatever the reason (a NaN, a root past `f32`'s
/// range, a blend with too many clips).
#[test]
fn a_refused_frame_leaves_the_solver_as_it_was() {
    let c = Character::generated();
    let terrain = scenes::stairs(15, true).terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk];
    let many = vec![&c.walk; 13];
    let mut ik = FootIk::new(2).unwrap();
    let mut twin = FootIk::new(2).unwrap();
    let mut refused = 0;
    for k in 0..360 {
        let times = [(k as f32 / 60.0) % c.walk.length()];
        let legs = legs(&c, times[0]);
        let input = walk_input(&clips, &times, &legs, k);
        let far = legs.map(|l| LegPose {
            ankle: l.ankle + Vec3::Z * f32::MAX * 0.5,
            ..l
        });
        if k % 7 == 3 {
            let bad = match k % 3 {
                0 => FrameInput {
                    root_velocity: Vec3::NAN,
                    ..input
                },
                // Finite, but the world ankle is not: the root near `f32::MAX`, the leg
                // reaching on past it.
                1 => FrameInput {
                    root_position: Vec3::new(0.0, 0.0, f32::MAX * 0.75),
                    legs: &far,
                    ..input
                },
                _ => FrameInput {
                    clips: &many,
                    ..input
                },
            };
            let before = *ik.output();
            assert!(ik.update(&bad, &terrain, &config).is_err(), "frame {k}");
            assert_eq!(*ik.output(), before, "frame {k}: the output changed");
            refused += 1;
        }
        let a = *ik.update(&input, &terrain, &config).unwrap();
        let b = *twin.update(&input, &terrain, &config).unwrap();
        assert_eq!(a, b, "frame {k}: a refused frame changed the solver");
        assert_eq!(ik.debug(), twin.debug(), "frame {k}");
    }
    assert!(refused > 40);
}

/// A terrain of the game's own that refuses every query after some point (an engine's physics
/// world torn down, say): no frame fails half-way; prediction is rejected (`Rejection::Query`)
/// and reactive IK finds no ground, and every output stays finite.
struct Refusing<'a> {
    inner: &'a TriangleTerrain,
    refuse: std::cell::Cell<bool>,
}

impl Terrain for Refusing<'_> {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        if self.refuse.get() {
            return Err(TerrainError::NonFiniteQuery("refused"));
        }
        self.inner.sweep_box(sweep)
    }
    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        if self.refuse.get() {
            return Err(TerrainError::NonFiniteQuery("refused"));
        }
        self.inner.cast_ray(ray)
    }
    fn profile(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<SweepHit>],
    ) -> Result<(), TerrainError> {
        if self.refuse.get() {
            return Err(TerrainError::NonFiniteQuery("refused"));
        }
        self.inner.profile(query, out)
    }
}

#[test]
fn a_terrain_that_refuses_queries_never_fails_a_frame() {
    let c = Character::generated();
    let stairs = scenes::stairs(15, true).terrain().unwrap();
    let terrain = Refusing {
        inner: &stairs,
        refuse: std::cell::Cell::new(false),
    };
    let clips = [&c.walk];
    let (mut ik, mut reactive_only) = (FootIk::new(2).unwrap(), FootIk::new(2).unwrap());
    let reactive = PredictConfig {
        is_apply_predict_ik: false,
        ..PredictConfig::default()
    };
    let mut rejected = 0;
    for k in 0..300 {
        terrain.refuse.set(k >= 120);
        let times = [(k as f32 / 60.0) % c.walk.length()];
        let legs = legs(&c, times[0]);
        let input = walk_input(&clips, &times, &legs, k);
        let out = *ik
            .update(&input, &terrain, &PredictConfig::default())
            .unwrap();
        let r = *reactive_only.update(&input, &terrain, &reactive).unwrap();
        for o in [out, r] {
            assert!(o.targets.pelvis_offset.is_finite());
            assert!(o.targets.feet().iter().all(|f| f.ankle_world.is_finite()));
        }
        if k >= 120 {
            for f in 0..2 {
                if out.lifted_off(f) {
                    assert_eq!(ik.debug()[f].rejection, Some(Rejection::Query), "frame {k}");
                    rejected += 1;
                }
            }
        }
    }
    assert!(rejected >= 4, "{rejected} lift-offs rejected");
    // Reactive IK with its ground gone lets the feet settle back onto the animation.
    let last = reactive_only.output().targets;
    assert!(last.feet().iter().all(|f| f.offset_world.length() < 1e-3));
}

/// On a 20° slope the reactive offset depends on the ankle height (`(hit + n·h) − (floor +
/// up·h)`): inside the solver it is each foot's own, the one prediction uses.
#[test]
fn reactive_ik_uses_the_solvers_ankle_heights() {
    let c = Character::generated();
    let slope = scenes::slope(20, true).terrain().unwrap();
    let clips = [&c.walk];
    let config = PredictConfig {
        is_apply_predict_ik: false,
        ..PredictConfig::default()
    };
    let heights = [0.06, 0.18];
    let mut ik = FootIk::new(2).unwrap().with_foot_heights(&heights).unwrap();
    let mut baseline = ReactiveFootIk::new(2);
    let mut differs = false;
    for k in 0..120 {
        let times = [(k as f32 / 60.0) % c.walk.length()];
        let legs = legs(&c, times[0]);
        let mut input = walk_input(&clips, &times, &legs, k);
        // On the slope (it rises from z = 2 m).
        input.root_position.z += 3.0;
        input.root_position.y = (input.root_position.z - 2.0) * 20.0_f32.to_radians().tan();
        let out = *ik.update(&input, &slope, &config).unwrap();
        let raw = [0, 1].map(|f| input.root_position + legs[f].ankle);
        let expected = baseline
            .update(
                input.dt,
                input.root_position.y,
                &raw,
                &heights,
                &slope,
                &ReactiveConfig::default(),
            )
            .unwrap();
        assert_eq!(out.reactive, expected, "frame {k}");
        let same = ReactiveFootIk::new(2)
            .update(
                1.0,
                input.root_position.y,
                &raw,
                &[0.1, 0.1],
                &slope,
                &ReactiveConfig::default(),
            )
            .unwrap();
        differs |= (same.feet()[1].offset_world - expected.feet()[1].offset_world).length() > 1e-3;
    }
    assert!(differs, "the ankle height changed nothing on a 20° slope");
}
