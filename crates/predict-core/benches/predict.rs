//! Predictor benchmarks: one whole prediction at a lift-off, one ordinary frame, the reactive
//! baseline's frame, and a crowd of 10,000 characters for one 60 Hz frame on a 1M-triangle
//! terrain, all on one core.
//!
//! Run: `cargo bench -p predict-core --bench predict`.

use core::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use glam::Vec3;
use predict_core::clip::Clip;
use predict_core::config::PredictConfig;
use predict_core::phase::MAX_FEET;
use predict_core::predict::{CrowdUpdate, FootDebug, FootIk, FrameInput, LegPose};
use predict_core::reactive::{ReactiveConfig, ReactiveFootIk};
use predict_core::terrain::{
    MAX_PROFILE_SAMPLES, RegionPrefetch, Terrain, TriangleTerrain, Walked,
};

/// The walk, its terrain, leg poses and inputs, shared with `sweep.rs` and `scripts/ab/main.rs`.
mod workload {
    use predict_core as pc;
    include!("common/workload.rs");
}
use workload::{
    CYCLE, SPEED, crowd_walker, frame_input, height, heightfield, pose, stairs, stairs_height, walk,
};

/// Where a character walks: along +Z from `start`, `offset` seconds into its cycle, its root on
/// `ground`.
#[derive(Clone, Copy)]
struct Path {
    start: Vec3,
    offset: f32,
    ground: fn(f32, f32) -> f32,
}

/// One character: its solver and its path.
#[derive(Clone)]
struct Walker {
    ik: FootIk,
    path: Path,
}

/// Steps a walker to time `t` (seconds since its start), one 60 Hz frame.
fn step(
    w: &mut Walker,
    clip: &Clip,
    terrain: &TriangleTerrain,
    config: &PredictConfig,
    t: f32,
    dt: f32,
) {
    let input = Sampled::new(&w.path, clip, t, dt);
    black_box(w.ik.update(&input.input(), terrain, config).unwrap());
}

/// One frame's input to a walker's solver, sampled beforehand: the predict benches time
/// `FootIk::update` alone, as an engine calls it with the pose its animation already made.
struct Sampled<'a> {
    clips: [&'a Clip; 1],
    times: [f32; 1],
    legs: [LegPose; 2],
    root: Vec3,
    dt: f32,
}

impl<'a> Sampled<'a> {
    /// The input at time `t` on path `w` (what [`step`] gives a walker's solver).
    fn new(w: &Path, clip: &'a Clip, t: f32, dt: f32) -> Self {
        let clip_t = (t + w.offset) % CYCLE;
        let mut root = w.start + Vec3::Z * (SPEED * t);
        root.y = (w.ground)(root.x, root.z);
        Self {
            clips: [clip],
            times: [clip_t],
            legs: pose(clip, clip_t),
            root,
            dt,
        }
    }

    fn input(&self) -> FrameInput<'_> {
        frame_input(&self.clips, &self.times, &self.legs, self.root, self.dt)
    }
}

/// A walker from `start` on `ground`, stepped to the frame before the left foot's second
/// lift-off (t = 1.1 s), and the time of that lift-off.
fn before_lift(
    clip: &Clip,
    terrain: &TriangleTerrain,
    config: &PredictConfig,
    start: Vec3,
    ground: fn(f32, f32) -> f32,
    dt: f32,
) -> (Walker, f32) {
    let mut w = Walker {
        ik: FootIk::new(2).unwrap(),
        path: Path {
            start,
            offset: 0.0,
            ground,
        },
    };
    let lift_frame = (CYCLE / dt).ceil() as usize;
    for k in 0..lift_frame {
        step(
            &mut w,
            clip,
            terrain,
            config,
            k as f32 * dt,
            if k == 0 { 0.0 } else { dt },
        );
    }
    let t_lift = lift_frame as f32 * dt;
    let mut probe = w.clone();
    step(&mut probe, clip, terrain, config, t_lift, dt);
    assert!(
        probe.ik.prediction_queries() > w.ik.prediction_queries(),
        "the benchmarked frame must be a lift-off"
    );
    (w, t_lift)
}

fn benches(c: &mut Criterion) {
    let clip = walk();
    let config = PredictConfig::default();
    let dt = 1.0 / 60.0;
    let terrain = heightfield(257);

    let (w, t_lift) = before_lift(
        &clip,
        &terrain,
        &config,
        Vec3::new(12.0, 0.0, 4.0),
        height,
        dt,
    );
    let mut probe = w.clone();
    step(&mut probe, &clip, &terrain, &config, t_lift, dt);
    if let Some(q) = probe.ik.debug()[0].profile.query {
        eprintln!(
            "lift event: a profile of {} boxes over {:.2} m; FootIk is {} bytes ({} of them the output), its debug record {} more on the heap",
            q.count,
            q.start.distance(q.end),
            core::mem::size_of::<FootIk>(),
            core::mem::size_of::<predict_core::predict::FrameOutput>(),
            core::mem::size_of::<[FootDebug; MAX_FEET]>()
        );
    }
    let stair_terrain = stairs();
    let (on_stairs, t_stairs) = before_lift(
        &clip,
        &stair_terrain,
        &config,
        Vec3::new(0.1, 0.0, 0.0),
        stairs_height,
        dt,
    );

    // Each lift-off steps a fresh clone of the solver in place (`iter_batched_ref`), as an
    // engine calls `update` on the solver it keeps; the clones are made and dropped untimed
    // (taken by value and returned, each timed lift-off would also move the 3 KB solver in and
    // out of the routine).
    let mut g = c.benchmark_group("predict");
    let lift = Sampled::new(&w.path, &clip, t_lift, dt);
    let lift_stairs = Sampled::new(&on_stairs.path, &clip, t_stairs, dt);
    for (before, input, terrain) in [
        (&w.ik, &lift, &terrain),
        (&on_stairs.ik, &lift_stairs, &stair_terrain),
    ] {
        let mut check = before.clone();
        check.update(&input.input(), terrain, &config).unwrap();
        assert!(
            check.prediction_queries() > before.prediction_queries(),
            "the sampled input must be the lift-off"
        );
    }
    g.bench_function("lift_event", |b| {
        b.iter_batched_ref(
            || w.ik.clone(),
            |ik| {
                black_box(ik.update(&lift.input(), &terrain, &config).unwrap());
            },
            BatchSize::SmallInput,
        )
    });
    // The lift-off onto the first treads of a staircase (big level faces).
    g.bench_function("lift_event_stairs", |b| {
        b.iter_batched_ref(
            || on_stairs.ik.clone(),
            |ik| {
                black_box(
                    ik.update(&lift_stairs.input(), &stair_terrain, &config)
                        .unwrap(),
                );
            },
            BatchSize::SmallInput,
        )
    });
    // The same lift-off without transition sweeps (one section: no profile query), to show
    // what the profile costs within a lift event.
    let flat_config = PredictConfig {
        transition_sub_section_length: 100.0,
        ..config
    };
    g.bench_function("lift_event_without_transitions", |b| {
        b.iter_batched_ref(
            || w.ik.clone(),
            |ik| {
                black_box(ik.update(&lift.input(), &terrain, &flat_config).unwrap());
            },
            BatchSize::SmallInput,
        )
    });
    // Mid-swing, no lift-off: the same frame again changes nothing but the eased weights.
    let mut mid = Walker {
        ik: probe.ik.clone(),
        ..w
    };
    let t_mid = t_lift + 0.2;
    step(&mut mid, &clip, &terrain, &config, t_mid, dt);
    let frame = Sampled::new(&mid.path, &clip, t_mid, dt);
    g.bench_function("frame", |b| {
        b.iter(|| {
            mid.ik
                .update(black_box(&frame.input()), &terrain, &config)
                .unwrap();
            black_box(mid.ik.output());
        })
    });
    g.finish();

    let mut g = c.benchmark_group("reactive");
    let mut reactive = ReactiveFootIk::new(2);
    let rc = ReactiveConfig::default();
    let root = Vec3::new(12.0, height(12.0, 6.0), 6.0);
    let ankles = [
        root + Vec3::new(0.1, 0.1, 0.2),
        root + Vec3::new(-0.1, 0.1, -0.2),
    ];
    g.bench_function("frame", |b| {
        b.iter(|| {
            black_box(
                reactive
                    .update(dt, root.y, black_box(&ankles), &[0.1, 0.1], &terrain, &rc)
                    .unwrap(),
            )
        })
    });
    g.finish();

    // 10,000 walkers spread over a 1M-triangle terrain (72 m square), phases staggered, their
    // solvers in one `Vec<FootIk>` (as an engine would keep them, and as `CrowdUpdate` takes
    // them) that every crowd row steps.
    let big = heightfield(725);
    let paths: Vec<Path> = (0..10_000)
        .map(|i| {
            let (start, offset) = crowd_walker(i);
            Path {
                start,
                offset,
                ground: height,
            }
        })
        .collect();
    let mut solvers: Vec<FootIk> = paths.iter().map(|_| FootIk::new(2).unwrap()).collect();
    let mut t = 0.0f32;
    for (ik, p) in solvers.iter_mut().zip(&paths) {
        let input = Sampled::new(p, &clip, 0.0, 0.0);
        ik.update(&input.input(), &big, &config).unwrap();
    }
    let mut g = c.benchmark_group("crowd");
    g.sample_size(10);
    // Walk 20 m, then start over (positions stay on the terrain).
    let next = |t: &mut f32| {
        *t += dt;
        if *t > 14.0 {
            *t = dt;
        }
    };
    // Every walker's `FootIk::update` for one frame, as the `predict/*` rows time it: the
    // frame's inputs (each walker's pose sampled from the clip, its root on the ground) are made
    // before the timed loop, as an engine's animation makes them. `10k_60hz` runs the frame
    // through `CrowdUpdate`, the crate's crowd loop: each solver's state hinted into cache three
    // walkers ahead, and each lift-off hinted the frame before has its debug record and terrain
    // loaded from sixteen walkers ahead.
    // `10k_60hz_state_prefetch` is the simpler loop, each solver hinted three
    // walkers on (`FootIk::prefetch`) and no terrain; `10k_60hz_no_prefetch` the same without
    // the hint, each update waiting on its solver's lines.
    let mut inputs: Vec<Sampled<'_>> = Vec::with_capacity(paths.len());
    let mut frame = CrowdUpdate::new();
    /// Which loop a crowd row times.
    #[derive(Clone, Copy)]
    enum Frame {
        Crowd,
        Plain(Option<usize>),
    }
    for (name, run) in [
        ("10k_60hz", Frame::Crowd),
        ("10k_60hz_state_prefetch", Frame::Plain(Some(3))),
        ("10k_60hz_no_prefetch", Frame::Plain(None)),
    ] {
        g.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut took = core::time::Duration::ZERO;
                for _ in 0..iters {
                    next(&mut t);
                    inputs.clear();
                    inputs.extend(paths.iter().map(|p| Sampled::new(p, &clip, t, dt)));
                    let start = std::time::Instant::now();
                    match run {
                        Frame::Crowd => frame
                            .update(&mut solvers, |i| inputs[i].input(), &big, &config)
                            .unwrap(),
                        Frame::Plain(ahead) => {
                            update_crowd(&mut solvers, &inputs, &big, &config, ahead);
                        }
                    }
                    took += start.elapsed();
                }
                took
            })
        });
    }
    // The same frame with each walker's input sampled just before its update, in the timed
    // loop.
    g.bench_function("10k_60hz_sampling_too", |b| {
        b.iter(|| {
            next(&mut t);
            for (ik, p) in solvers.iter_mut().zip(&paths) {
                let input = Sampled::new(p, &clip, t, dt);
                black_box(ik.update(&input.input(), &big, &config).unwrap());
            }
        })
    });
    g.finish();
    let queries: u64 = solvers.iter().map(FootIk::prediction_queries).sum();
    let traces: u64 = solvers.iter().map(FootIk::reactive_traces).sum();
    eprintln!("crowd: {queries} prediction queries, {traces} reactive traces in total");
    let crowd = CrowdRun {
        paths: &paths,
        clip: &clip,
        terrain: &big,
        config: &config,
        dt,
    };
    crowd_prefetch(&mut solvers, &crowd, t);
    crowd_terrain_hint(&mut solvers, &crowd, t + 100.0 * dt);
    crowd_split(&mut solvers, &crowd, t + 250.0 * dt);
    crowd_seen_once(&mut solvers, &crowd, t + 320.0 * dt);
}

/// What the crowd's printed comparisons share: the walkers' paths, the clip, the 1M-triangle
/// terrain, the configuration and the frame's `dt`.
#[derive(Clone, Copy)]
struct CrowdRun<'a> {
    paths: &'a [Path],
    clip: &'a Clip,
    terrain: &'a TriangleTerrain,
    config: &'a PredictConfig,
    dt: f32,
}

/// Every walker's update for one frame, in turn, from its sampled input; with `ahead`, the solver
/// that many walkers on is first hinted into the cache.
fn update_crowd(
    solvers: &mut [FootIk],
    inputs: &[Sampled<'_>],
    terrain: &TriangleTerrain,
    config: &PredictConfig,
    ahead: Option<usize>,
) {
    for i in 0..solvers.len() {
        if let Some(next) = ahead.and_then(|a| solvers.get(i + a)) {
            next.prefetch();
        }
        black_box(
            solvers[i]
                .update(&inputs[i].input(), terrain, config)
                .unwrap(),
        );
    }
}

/// The median of `v` (sorting it), 0 for none.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// What `FootIk::prefetch` gives a crowd (printed, not a criterion figure): 100 more frames, the
/// solvers hinted three ahead in every other frame, so that the host's drift touches both kinds
/// alike (separate benchmark runs move by more than the difference); medians of each kind.
fn crowd_prefetch(solvers: &mut [FootIk], crowd: &CrowdRun<'_>, mut t: f32) {
    let CrowdRun {
        paths,
        clip,
        terrain,
        config,
        dt,
    } = *crowd;
    use std::time::Instant;
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for frame in 0..100 {
        t += dt;
        let inputs: Vec<Sampled<'_>> = paths.iter().map(|p| Sampled::new(p, clip, t, dt)).collect();
        let hint = frame % 2 == 0;
        let start = Instant::now();
        update_crowd(solvers, &inputs, terrain, config, hint.then_some(3));
        let took = start.elapsed().as_secs_f64() * 1e3;
        if hint {
            with.push(took)
        } else {
            without.push(took)
        }
    }
    let (a, b) = (median(&mut with), median(&mut without));
    eprintln!(
        "crowd: frames with the solvers hinted three ahead {a:.2} ms, without {b:.2} ms (medians of 50 alternating frames each, the updates alone): {:.3}",
        a / b
    );
}

/// What `CrowdUpdate`'s terrain loading gives a crowd (printed, not a criterion figure): 50
/// rounds of three more frames, a `CrowdUpdate` frame untimed (so the next has the last frame's
/// hints), a `CrowdUpdate` frame timed, and a frame of the loop with the solvers alone hinted
/// three ahead (`10k_60hz_state_prefetch`'s) timed; the updates alone.
fn crowd_terrain_hint(solvers: &mut [FootIk], crowd: &CrowdRun<'_>, mut t: f32) {
    let CrowdRun {
        paths,
        clip,
        terrain,
        config,
        dt,
    } = *crowd;
    use std::time::Instant;
    let mut frame = CrowdUpdate::new();
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for _ in 0..50 {
        for timed in [false, true, true] {
            t += dt;
            let inputs: Vec<Sampled<'_>> =
                paths.iter().map(|p| Sampled::new(p, clip, t, dt)).collect();
            let start = Instant::now();
            if with.len() == without.len() {
                frame
                    .update(solvers, |i| inputs[i].input(), terrain, config)
                    .unwrap();
            } else {
                update_crowd(solvers, &inputs, terrain, config, Some(3));
            }
            let took = start.elapsed().as_secs_f64() * 1e3;
            if !timed {
                continue;
            }
            if with.len() == without.len() {
                with.push(took);
            } else {
                without.push(took);
            }
        }
    }
    let (a, b) = (median(&mut with), median(&mut without));
    eprintln!(
        "crowd: CrowdUpdate frames (terrain loaded ahead) {a:.2} ms, the solvers alone hinted {b:.2} ms (medians of 50 rounds each, the updates alone): {:.3}",
        a / b
    );
}

/// Where a crowd frame's time goes (printed, not a criterion figure): 60 more frames with each
/// walker's update timed on its own (its input sampled before the timer starts, and the solver
/// three on hinted into the cache, as in `crowd/10k_60hz_state_prefetch`), split into
/// walkers with a lift-off that frame and the rest; then the next frame's lift-offs replayed one
/// walker at a time with everything in cache.
fn crowd_split(solvers: &mut [FootIk], crowd: &CrowdRun<'_>, mut t: f32) {
    let CrowdRun {
        paths,
        clip,
        terrain,
        config,
        dt,
    } = *crowd;
    use std::time::Instant;
    const FRAMES: usize = 60;
    let (mut lift, mut rest) = (Vec::new(), Vec::new());
    for _ in 0..FRAMES {
        t += dt;
        for i in 0..solvers.len() {
            // The update alone, as `crowd/10k_60hz_state_prefetch` times it (its solver hinted
            // into the cache three walkers before).
            if let Some(ahead) = solvers.get(i + 3) {
                ahead.prefetch();
            }
            let ik = &mut solvers[i];
            let before = ik.prediction_queries();
            let input = Sampled::new(&paths[i], clip, t, dt);
            let start = Instant::now();
            black_box(ik.update(&input.input(), terrain, config).unwrap());
            let took = start.elapsed().as_secs_f64() * 1e6;
            if ik.prediction_queries() > before {
                lift.push(took);
            } else {
                rest.push(took);
            }
        }
    }
    let (lifts, others) = (lift.len(), rest.len());
    let (sum_lift, sum_rest): (f64, f64) = (lift.iter().sum(), rest.iter().sum());
    eprintln!(
        "crowd split over {FRAMES} frames: {:.1} lift-offs a frame, {:.1} us each (median), {:.2} ms a frame; {} other walkers, {:.3} us each (median), {:.2} ms a frame",
        lifts as f64 / FRAMES as f64,
        median(&mut lift),
        sum_lift / 1e3 / FRAMES as f64,
        others / FRAMES,
        median(&mut rest),
        sum_rest / 1e3 / FRAMES as f64,
    );
    // The next frame's lift-offs, each replayed 20 times on a clone with a warm cache.
    t += dt;
    let mut hot = Vec::new();
    let mut lifting = Vec::new();
    for (ik, p) in solvers.iter().zip(paths) {
        let input = Sampled::new(p, clip, t, dt);
        let mut probe = ik.clone();
        probe.update(&input.input(), terrain, config).unwrap();
        if probe.prediction_queries() == ik.prediction_queries() {
            continue;
        }
        lifting.push((ik.clone(), *p));
        let mut best = f64::MAX;
        for _ in 0..20 {
            let mut x = ik.clone();
            let start = Instant::now();
            black_box(x.update(&input.input(), terrain, config).unwrap());
            best = best.min(start.elapsed().as_secs_f64() * 1e6);
        }
        hot.push(best);
    }
    eprintln!(
        "crowd: the next frame's {} lift-offs replayed in cache: {:.1} us each (median of each one's best of 20)",
        hot.len(),
        median(&mut hot)
    );
    // The same lift-offs one after another, ten times over: warm caches but, unlike one
    // lift-off repeated (as `predict/lift_event` is), branches no predictor has learnt.
    let mut passes = Vec::new();
    for _ in 0..10 {
        let mut clones = lifting.clone();
        let inputs: Vec<Sampled<'_>> = clones
            .iter()
            .map(|(_, p)| Sampled::new(p, clip, t, dt))
            .collect();
        let start = Instant::now();
        for ((ik, _), input) in clones.iter_mut().zip(&inputs) {
            black_box(ik.update(&input.input(), terrain, config).unwrap());
        }
        passes.push(start.elapsed().as_secs_f64() * 1e6 / clones.len().max(1) as f64);
    }
    eprintln!(
        "crowd: the same {} lift-offs one after another: {:.1} us each (median of 10 passes)",
        lifting.len(),
        median(&mut passes)
    );
}

/// What a crowd's lift-off pays for branches no predictor has learnt (printed, not a criterion
/// figure): the next frame's lift-offs, each on a clone, with the caches emptied (256 MB
/// written) before each pass and the lift-off's hinted terrain walked into cache
/// (`Terrain::prefetch_step` to the end) just before it and handed to it (`Walked`, as
/// `CrowdUpdate` does), then timed: as they are; after the same profile query ran once on a
/// twin terrain (the same tree in other memory, so that only the branches' history is shared;
/// its region walked as well); after the whole lift-off ran once on the twin.
fn crowd_seen_once(solvers: &mut [FootIk], crowd: &CrowdRun<'_>, t: f32) {
    let CrowdRun {
        paths,
        clip,
        terrain,
        config,
        dt,
    } = *crowd;
    use std::time::Instant;
    let twin = heightfield(725);
    // One frame's hints, then the next frame's lift-offs: the solver before it, its hint and
    // the profile query it ran.
    let mut hints = Vec::with_capacity(solvers.len());
    for (ik, p) in solvers.iter_mut().zip(paths) {
        let input = Sampled::new(p, clip, t, dt);
        hints.push(ik.update_hinted(&input.input(), terrain, config).unwrap().1);
    }
    let mut lifts = Vec::new();
    for ((ik, p), hint) in solvers.iter().zip(paths).zip(&hints) {
        let input = Sampled::new(p, clip, t + dt, dt);
        let mut probe = ik.clone();
        probe.update(&input.input(), terrain, config).unwrap();
        let lifted =
            (0..probe.foot_count()).find(|&f| probe.debug()[f].lifts > ik.debug()[f].lifts);
        if let (Some(f), Some(region)) = (lifted, hint)
            && let Some(query) = probe.debug()[f].profile.query
        {
            lifts.push((ik.clone(), *p, *region, query));
        }
    }
    let mut junk = vec![0u8; 256 << 20];
    let mut times: [Vec<f64>; 3] = Default::default();
    for round in 0..30 {
        let variant = round % 3;
        for b in junk.iter_mut().step_by(64) {
            *b = b.wrapping_add(1);
        }
        for (ik, p, (min, max), query) in &lifts {
            let input = Sampled::new(p, clip, t + dt, dt);
            let mut x = ik.clone();
            let mut region = RegionPrefetch::new(*min, *max);
            while terrain.prefetch_step(&mut region) {}
            let mut twin_region = RegionPrefetch::new(*min, *max);
            if variant > 0 {
                while twin.prefetch_step(&mut twin_region) {}
            }
            match variant {
                1 => {
                    let mut out = [None; MAX_PROFILE_SAMPLES];
                    twin.profile_times_in(&twin_region, query, &mut out[..query.count])
                        .unwrap();
                    black_box(&out);
                }
                2 => {
                    let mut y = ik.clone();
                    let walked = Walked {
                        terrain: &twin,
                        region: Some(&twin_region),
                    };
                    black_box(y.update(&input.input(), &walked, config).unwrap());
                }
                _ => {}
            }
            // Time for the walk's last loads to arrive.
            let wait = Instant::now();
            while wait.elapsed().as_nanos() < 1500 {}
            let walked = Walked {
                terrain,
                region: Some(&region),
            };
            let start = Instant::now();
            black_box(x.update(&input.input(), &walked, config).unwrap());
            times[variant].push(start.elapsed().as_secs_f64() * 1e6);
        }
    }
    black_box(&junk);
    let [walked, profile_seen, seen] = &mut times;
    eprintln!(
        "crowd: the next frame's {} lift-offs, each with its hinted terrain walked into cache and handed to it: {:.1} us each; after its profile query ran once on a twin terrain: {:.1} us; after the whole lift-off did: {:.1} us (medians over 10 passes)",
        lifts.len(),
        median(walked),
        median(profile_seen),
        median(seen)
    );
}

criterion_group! {
    name = predict;
    config = Criterion::default().warm_up_time(core::time::Duration::from_millis(500)).measurement_time(core::time::Duration::from_secs(3));
    targets = benches
}
criterion_main!(predict);
