//! The crowd loop (`CrowdUpdate`): the very updates `FootIk::update` makes, hints that cover the
//! next frame's lift-offs, a terrain prefetch that walks to the leaves and changes nothing, and
//! failures reported without stopping the others.

use predict_core::clip::Clip;
use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::{ClipTimes, CrowdUpdate, FootIk, FrameInput, LegPose, SolveError};
use predict_core::terrain::{
    BoxSweep, BruteForceTerrain, ProfileQuery, RegionPrefetch, Terrain, TrianglePatch,
    TriangleTerrain, Walked,
};
use predict_eval::gait;
use predict_eval::scenes;
use predict_eval::sim::Character;
use predict_tests::strategies::heightfield;

/// One walker's frame `k` at 60 Hz: a straight walk along +Z from `(x, 0, z0)`, `offset`
/// seconds into its cycle.
struct Walker {
    x: f32,
    z0: f32,
    offset: f32,
}

struct Frame {
    root: Vec3,
    times: [f32; 1],
    legs: [LegPose; 2],
    dt: f32,
}

impl Frame {
    fn new(c: &Character, w: &Walker, k: usize) -> Self {
        let t = k as f32 / 60.0;
        let times = [(t + w.offset) % c.walk.length()];
        let legs = [0, 1].map(|s| {
            gait::leg_pose(
                &c.rig,
                s,
                c.walk.ankle_root_space(s, times[0]),
                c.walk.toe_root_space(s, times[0]),
            )
            .foot()
        });
        Self {
            root: Vec3::new(w.x, 0.0, w.z0 + 1.4 * t),
            times,
            legs,
            dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
        }
    }

    fn input<'a>(&'a self, clips: &'a [&'a Clip]) -> FrameInput<'a> {
        FrameInput {
            dt: self.dt,
            root_position: self.root,
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * 1.4,
            yaw_rate: 0.0,
            clips,
            weights: &[1.0],
            times: ClipTimes::PerClip(&self.times),
            legs: &self.legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: Default::default(),
        }
    }
}

fn walkers(n: usize) -> Vec<Walker> {
    (0..n)
        .map(|i| Walker {
            x: -1.0 + 2.0 * (i % 5) as f32 / 4.0,
            z0: 0.3 * (i / 5) as f32,
            offset: i as f32 * 0.137,
        })
        .collect()
}

#[test]
fn a_crowd_frame_is_each_solvers_own_update() {
    let c = Character::generated();
    let terrain = scenes::bumps(8, 0.8, 3).terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk];
    let crowd = walkers(30);
    let mut together: Vec<FootIk> = crowd.iter().map(|_| FootIk::new(2).unwrap()).collect();
    let mut alone = together.clone();
    let mut frame = CrowdUpdate::new();
    for k in 0..240 {
        let frames: Vec<Frame> = crowd.iter().map(|w| Frame::new(&c, w, k)).collect();
        frame
            .update(
                &mut together,
                |i| frames[i].input(&clips),
                &terrain,
                &config,
            )
            .unwrap();
        for (ik, f) in alone.iter_mut().zip(&frames) {
            ik.update(&f.input(&clips), &terrain, &config).unwrap();
        }
        for (i, (a, b)) in together.iter().zip(&alone).enumerate() {
            assert_eq!(a.output(), b.output(), "walker {i}, frame {k}");
            assert_eq!(a.debug(), b.debug(), "walker {i}, frame {k}");
            assert_eq!(a.prediction_queries(), b.prediction_queries());
        }
    }
    assert!(together.iter().all(|ik| ik.prediction_queries() > 4));
    // Lift-offs were handed their regions walked whole (their landings and transition points
    // read from the walks' leaves), and each gave the update's very answers above.
    let (handed, whole) = frame.walks();
    assert!(
        whole > 20 && whole <= handed,
        "{handed} handed, {whole} whole"
    );
}

#[test]
fn a_hint_covers_the_next_frames_lift_off() {
    let c = Character::generated();
    let terrain = scenes::bumps(8, 0.8, 5).terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk];
    let w = Walker {
        x: 0.2,
        z0: 0.0,
        offset: 0.31,
    };
    let mut ik = FootIk::new(2).unwrap();
    let mut plain = FootIk::new(2).unwrap();
    let mut last_hint: Option<(Vec3, Vec3)> = None;
    let (mut lift_offs, mut covered, mut hints) = (0, 0, 0);
    // 9 s: 12.6 m of the bumps' 14, every landing on the terrain.
    for k in 0..540 {
        let f = Frame::new(&c, &w, k);
        let lifts_before = [0, 1].map(|s| ik.debug()[s].lifts);
        let (out, hint) = ik
            .update_hinted(&f.input(&clips), &terrain, &config)
            .unwrap();
        let out = *out;
        // The hinted update is the plain one.
        assert_eq!(
            &out,
            plain.update(&f.input(&clips), &terrain, &config).unwrap()
        );
        for s in 0..2 {
            // (Frame 1 can lift a foot too, after a first frame that hints nothing: its `dt` is 0.)
            if ik.debug()[s].lifts == lifts_before[s] || k < 2 {
                continue;
            }
            lift_offs += 1;
            let (lo, hi) = last_hint
                .unwrap_or_else(|| panic!("frame {k}: no hint before foot {s}'s lift-off"));
            let inside = |p: Vec3| p.cmpge(lo).all() && p.cmple(hi).all();
            // The raw landing the landing sweep went down through, and the path's ends the
            // profile went along.
            let d = &ik.debug()[s];
            assert!(d.rejection.is_none(), "frame {k}: {:?}", d.rejection);
            let raw = d.raw_landing.expect("a raw landing at every lift-off");
            let q = d.profile.query.expect("a profile on bumps");
            if inside(raw) && inside(q.start) && inside(q.end) {
                covered += 1;
            }
        }
        hints += usize::from(hint.is_some());
        last_hint = hint;
    }
    assert!(lift_offs >= 15, "{lift_offs} lift-offs");
    assert_eq!(
        covered, lift_offs,
        "lift-offs inside the hint the frame before"
    );
    // A hint only on the frame before a lift-off, not every frame.
    assert!(
        hints <= lift_offs + 2,
        "{hints} hints for {lift_offs} lift-offs"
    );
}

#[test]
fn no_hint_on_a_first_frame_or_while_standing() {
    let c = Character::generated();
    let terrain = scenes::flat().terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk];
    let w = Walker {
        x: 0.0,
        z0: 0.0,
        offset: 0.0,
    };
    let mut ik = FootIk::new(2).unwrap();
    let f = Frame::new(&c, &w, 0);
    assert_eq!(
        ik.update_hinted(&f.input(&clips), &terrain, &config)
            .unwrap()
            .1,
        None
    );
    // dt 0 after that: the clip does not move on, so no foot is due to lift.
    let mut still = Frame::new(&c, &w, 5);
    still.dt = 0.0;
    assert_eq!(
        ik.update_hinted(&still.input(&clips), &terrain, &config)
            .unwrap()
            .1,
        None
    );
}

/// A grid terrain of `n × n` one-metre quads, heights 0–0.4 m.
fn grid(n: usize) -> TriangleTerrain {
    let heights: Vec<f32> = (0..=n)
        .flat_map(|i| (0..=n).map(move |j| ((i * 7 + j * 3) % 5) as f32 * 0.1))
        .collect();
    let m = heightfield(n + 1, n + 1, 1.0, &heights);
    TriangleTerrain::new(m.vertices, m.triangles).unwrap()
}

/// Steps `region` on `terrain` to its end, a level a step (never more steps than the tree has
/// levels and two); the steps taken.
fn walk_to_end(terrain: &TriangleTerrain, region: &mut RegionPrefetch) -> usize {
    let mut steps = 0;
    while terrain.prefetch_step(region) {
        steps += 1;
        assert!(
            steps <= terrain.depth() + 2,
            "a step a level: {steps} steps"
        );
    }
    assert!(region.is_done());
    steps
}

#[test]
fn a_region_prefetch_walks_the_tree_down_and_ends() {
    let terrain = grid(64);
    let mut region = RegionPrefetch::new(Vec3::new(10.0, -1.0, 10.0), Vec3::new(12.0, 1.0, 11.0));
    assert!(!region.is_done());
    let steps = walk_to_end(&terrain, &mut region);
    // The root, a level or more of nodes, then the leaves' corners.
    assert!(steps >= 3, "{steps} steps, depth {}", terrain.depth());
    // Once done, it stays done.
    assert!(!terrain.prefetch_step(&mut region));
    // It met few leaves, so it knows them all: it covers what lies in its box, and a
    // transition profile and a gather there give, from those leaves, the tree's answers.
    assert!(region.covers(region.min(), region.max()));
    assert!(!region.covers(region.min(), region.max() + Vec3::X));
    let walked = Walked {
        terrain: &terrain,
        region: Some(&region),
    };
    let query = ProfileQuery {
        start: Vec3::new(10.3, 0.8, 10.2),
        end: Vec3::new(11.7, 0.8, 10.8),
        count: 12,
        half_extents: Vec3::new(0.06, 0.05, 0.13),
        yaw: 0.4,
        max_distance: 0.9,
        max_distance_last: 0.9,
    };
    let (mut got, mut want) = ([None; 12], [None; 12]);
    walked.profile_times(&query, &mut got).unwrap();
    terrain.profile_times(&query, &mut want).unwrap();
    assert_eq!(got, want);
    assert!(want.iter().all(Option::is_some), "{want:?}");
    let (lo, hi) = (Vec3::new(10.5, -0.9, 10.2), Vec3::new(11.5, 1.0, 10.9));
    let (mut a, mut b) = (TrianglePatch::new(), TrianglePatch::new());
    assert!(walked.gather(lo, hi, &mut a) && terrain.gather(lo, hi, &mut b));
    assert!(!a.is_empty() && a.len() == b.len());
    let down = BoxSweep::vertical(Vec3::new(11.0, 0.8, 10.5), Vec3::splat(0.1), 0.3, 1.0);
    assert_eq!(a.sweep_box(&down), b.sweep_box(&down));
    assert!(b.sweep_box(&down).unwrap().unwrap().is_some());

    // A box over the whole terrain: a level wider than the frontier keeps its first
    // `PREFETCH_FRONTIER` nodes, and the walk still ends.
    let mut all = RegionPrefetch::new(Vec3::splat(-1.0), Vec3::splat(65.0));
    assert!(walk_to_end(&terrain, &mut all) >= 3);
    // It dropped nodes, so it covers nothing: every query goes to the tree.
    assert!(!all.covers(Vec3::splat(10.0), Vec3::splat(10.5)));

    // A box beside the terrain meets no node: the first step ends it.
    let mut away = RegionPrefetch::new(Vec3::splat(100.0), Vec3::splat(101.0));
    assert!(!terrain.prefetch_step(&mut away));
    assert!(away.is_done());
    // A box with a NaN bound meets nothing.
    let mut nan = RegionPrefetch::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::splat(1.0));
    assert!(!terrain.prefetch_step(&mut nan));
    assert!(!nan.covers(Vec3::splat(0.5), Vec3::splat(0.6)));

    // A terrain without a tree loads nothing (the trait's default).
    let brute: BruteForceTerrain = terrain.to_brute_force();
    let mut none = RegionPrefetch::new(Vec3::ZERO, Vec3::splat(64.0));
    assert!(!brute.prefetch_step(&mut none));
    assert!(none.is_done());
    assert!(!none.covers(Vec3::ONE, Vec3::splat(2.0)));
}

#[test]
fn a_failed_update_is_reported_and_the_others_still_run() {
    let c = Character::generated();
    let terrain = scenes::flat().terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk];
    let crowd = walkers(6);
    let mut solvers: Vec<FootIk> = crowd.iter().map(|_| FootIk::new(2).unwrap()).collect();
    let mut frame = CrowdUpdate::new();
    let mut frames: Vec<Frame> = crowd.iter().map(|w| Frame::new(&c, w, 0)).collect();
    frames[2].root.x = f32::NAN;
    frames[4].root.y = f32::INFINITY;
    let err = frame
        .update(&mut solvers, |i| frames[i].input(&clips), &terrain, &config)
        .unwrap_err();
    assert_eq!(err.index, 2);
    assert_eq!(err.failed, 2);
    assert!(matches!(err.error, SolveError::BadInput(_)), "{err}");
    assert!(err.to_string().contains("crowd member 2"), "{err}");
    for (i, ik) in solvers.iter().enumerate() {
        // The good ones found their ground; the failed ones kept their fresh state.
        assert_eq!(ik.prediction_queries() > 0, i != 2 && i != 4, "solver {i}");
    }
}

#[test]
fn a_bad_configuration_fails_every_update_and_changes_none() {
    let c = Character::generated();
    let terrain = scenes::flat().terrain().unwrap();
    let config = PredictConfig {
        vertical_trace_height: -1.0,
        ..PredictConfig::default()
    };
    let clips = [&c.walk];
    let crowd = walkers(4);
    let mut solvers: Vec<FootIk> = crowd.iter().map(|_| FootIk::new(2).unwrap()).collect();
    let frames: Vec<Frame> = crowd.iter().map(|w| Frame::new(&c, w, 0)).collect();
    let err = CrowdUpdate::new()
        .update(&mut solvers, |i| frames[i].input(&clips), &terrain, &config)
        .unwrap_err();
    // What each solver's own update says.
    let own = FootIk::new(2)
        .unwrap()
        .update(&frames[0].input(&clips), &terrain, &config)
        .unwrap_err();
    assert_eq!((err.index, err.error, err.failed), (0, own, 4));
    assert!(solvers.iter().all(|ik| ik.prediction_queries() == 0));
    // An empty crowd has nothing to fail.
    assert!(
        CrowdUpdate::new()
            .update(&mut [], |i| frames[i].input(&clips), &terrain, &config)
            .is_ok()
    );
}
