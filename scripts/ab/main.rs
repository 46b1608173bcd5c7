//! Two builds of `predict-core` in one process, timed in alternation: `a` (a base revision) and
//! `b` (the working tree), so that the host's drift (this machine's load moves a benchmark by
//! tens of per cent between runs minutes apart) touches both alike. `scripts/ab-bench.sh` makes
//! the two crates, builds this harness twice (the second time with the slots swapped, since a
//! crate's place in the binary alone moves its speed by a few per cent) and runs it.
//!
//! Modes (argument 1; argument 2 is the number of rounds):
//! - `crowd`: the bench's 10,000 walkers on its 1M-triangle terrain, one 60 Hz frame a round,
//!   every walker's input sampled before the timed loop (the updates alone);
//! - `crowdstep`: the same with each walker's input sampled right before its update, as
//!   `crowd/10k_60hz` does;
//! - `flock`: the same walkers' solvers in one `Vec<FootIk>`, a `CrowdUpdate` frame a round
//!   (what `crowd/10k_60hz` times);
//! - `seq`: the lift-offs of the crowd's next frame, each on a clone, one after another (warm
//!   caches, but branches no predictor has learnt);
//! - `lift`, `flat`, `stairs`: `predict/lift_event`, `predict/lift_event_without_transitions`
//!   and `predict/lift_event_stairs`, the same lift-off repeated on 200 clones a round;
//! - `cold`: `lift` on 4,000 clones a round (35 MB of solvers and debug records, more than the
//!   last-level cache holds), so that most lift-offs write to state out of cache, as a crowd's do;
//! - `frame`: `predict/frame`, one solver's mid-swing frame repeated 2,000 times a round.
//!
//! Prints `b/a`, the median over rounds of each round's ratio.

use std::hint::black_box;

macro_rules! harness {
    ($m:ident, $c:ident) => {
        pub mod $m {
            use glam::Vec3;
            use std::hint::black_box;
            use $c::clip::Clip;
            use $c::config::PredictConfig;
            use $c::predict::{FootIk, LegPose};
            use $c::terrain::TriangleTerrain;

            /// The walk, terrain and poses of `crates/predict-core/benches/predict.rs`.
            mod workload {
                use $c as pc;
                include!("workload.rs");
            }
            use workload::{
                CYCLE, SPEED, crowd_walker, frame_input as input, height, heightfield, pose,
                stairs, stairs_height, walk,
            };

            const DT: f32 = 1.0 / 60.0;

            /// `FootIk::new`'s result as a solver, whether the revision returns the solver or
            /// a `Result` of it.
            trait Made {
                fn made(self) -> FootIk;
            }
            impl Made for FootIk {
                fn made(self) -> FootIk {
                    self
                }
            }
            impl<E: std::fmt::Debug> Made for Result<FootIk, E> {
                fn made(self) -> FootIk {
                    self.unwrap()
                }
            }

            struct Walker {
                ik: FootIk,
                start: Vec3,
                offset: f32,
            }

            /// One walker's input at time `t`: clip time, leg pose, root.
            type Sampled = (f32, [LegPose; 2], Vec3);

            pub struct Crowd {
                clip: Clip,
                config: PredictConfig,
                terrain: TriangleTerrain,
                walkers: Vec<Walker>,
                t: f32,
                inputs: Vec<Sampled>,
                /// Prediction queries of the last frame (both builds must do the same work).
                pub queries: u64,
            }

            impl Crowd {
                pub fn new(n: usize) -> Self {
                    let walkers = (0..n)
                        .map(|i| {
                            let (start, offset) = crowd_walker(i);
                            Walker {
                                ik: FootIk::new(2).made(),
                                start,
                                offset,
                            }
                        })
                        .collect();
                    let mut c = Self {
                        clip: walk(),
                        config: PredictConfig::default(),
                        terrain: heightfield(725),
                        walkers,
                        t: 0.0,
                        inputs: Vec::new(),
                        queries: 0,
                    };
                    c.sample();
                    c.run(0.0);
                    c
                }

                fn sample_one(&self, w: &Walker) -> Sampled {
                    let ct = (self.t + w.offset) % CYCLE;
                    let mut root = w.start + Vec3::Z * (SPEED * self.t);
                    root.y = height(root.x, root.z);
                    (ct, pose(&self.clip, ct), root)
                }

                fn sample(&mut self) {
                    self.inputs = self.walkers.iter().map(|w| self.sample_one(w)).collect();
                }

                fn run(&mut self, dt: f32) {
                    let clips = [&self.clip];
                    for (w, (ct, legs, root)) in self.walkers.iter_mut().zip(&self.inputs) {
                        let times = [*ct];
                        let i = input(&clips, &times, legs, *root, dt);
                        black_box(w.ik.update(&i, &self.terrain, &self.config).unwrap());
                    }
                }

                fn advance(&mut self) {
                    self.t += DT;
                    if self.t > 14.0 {
                        self.t = DT;
                    }
                }

                fn count_queries(&self) -> u64 {
                    self.walkers.iter().map(|w| w.ik.prediction_queries()).sum()
                }

                /// One frame, inputs sampled first; seconds of the updates alone.
                pub fn frame(&mut self) -> f64 {
                    self.advance();
                    self.sample();
                    let q = self.count_queries();
                    let start = std::time::Instant::now();
                    self.run(DT);
                    let took = start.elapsed().as_secs_f64();
                    self.queries = self.count_queries() - q;
                    took
                }

                /// One frame, each input sampled right before its update; seconds of both.
                pub fn frame_sampling(&mut self) -> f64 {
                    self.advance();
                    let q = self.count_queries();
                    let clips = [&self.clip];
                    let start = std::time::Instant::now();
                    for k in 0..self.walkers.len() {
                        let (ct, legs, root) = self.sample_one(&self.walkers[k]);
                        let times = [ct];
                        let i = input(&clips, &times, &legs, root, DT);
                        let w = &mut self.walkers[k];
                        black_box(w.ik.update(&i, &self.terrain, &self.config).unwrap());
                    }
                    let took = start.elapsed().as_secs_f64();
                    self.queries = self.count_queries() - q;
                    took
                }

                /// The walkers that lift a foot next frame (solvers as they are before it).
                fn lifters(&mut self) -> Vec<(FootIk, usize)> {
                    self.advance();
                    self.sample();
                    let clips = [&self.clip];
                    let mut out = Vec::new();
                    for (k, w) in self.walkers.iter().enumerate() {
                        let (ct, legs, root) = &self.inputs[k];
                        let mut probe = w.ik.clone();
                        let times = [*ct];
                        let i = input(&clips, &times, legs, *root, DT);
                        probe.update(&i, &self.terrain, &self.config).unwrap();
                        if probe.prediction_queries() > w.ik.prediction_queries() {
                            out.push((w.ik.clone(), k));
                        }
                    }
                    out
                }
            }

            /// The crowd's walkers in one `Vec<FootIk>`, stepped by `CrowdUpdate` (what
            /// `crowd/10k_60hz` times).
            pub struct Flock {
                crowd: Crowd,
                solvers: Vec<FootIk>,
                frame: $c::predict::CrowdUpdate,
            }

            impl Flock {
                pub fn new(n: usize) -> Self {
                    let crowd = Crowd::new(n);
                    let solvers = crowd.walkers.iter().map(|w| w.ik.clone()).collect();
                    Self {
                        crowd,
                        solvers,
                        frame: $c::predict::CrowdUpdate::new(),
                    }
                }

                /// One `CrowdUpdate` frame, inputs sampled first; seconds of the frame alone.
                pub fn frame(&mut self) -> f64 {
                    let c = &mut self.crowd;
                    c.advance();
                    c.sample();
                    let q: u64 = self.solvers.iter().map(FootIk::prediction_queries).sum();
                    let clips = [&c.clip];
                    let times: Vec<[f32; 1]> = c.inputs.iter().map(|s| [s.0]).collect();
                    let start = std::time::Instant::now();
                    self.frame
                        .update(
                            &mut self.solvers,
                            |k| input(&clips, &times[k], &c.inputs[k].1, c.inputs[k].2, DT),
                            &c.terrain,
                            &c.config,
                        )
                        .unwrap();
                    let took = start.elapsed().as_secs_f64();
                    c.queries = self
                        .solvers
                        .iter()
                        .map(FootIk::prediction_queries)
                        .sum::<u64>()
                        - q;
                    took
                }

                pub fn queries(&self) -> u64 {
                    self.crowd.queries
                }
            }

            /// The lift-offs of a crowd's next frame, replayed one after another on clones.
            pub struct Sequence {
                crowd: Crowd,
                lifters: Vec<(FootIk, usize)>,
                pool: Vec<FootIk>,
            }

            impl Sequence {
                pub fn new() -> Self {
                    let mut crowd = Crowd::new(10_000);
                    for _ in 0..30 {
                        crowd.frame();
                    }
                    let lifters = crowd.lifters();
                    Self {
                        crowd,
                        lifters,
                        pool: Vec::new(),
                    }
                }

                pub fn len(&self) -> usize {
                    self.lifters.len()
                }

                /// Seconds per lift-off, over one pass of all of them.
                pub fn pass(&mut self) -> f64 {
                    self.pool = self.lifters.iter().map(|(ik, _)| ik.clone()).collect();
                    let c = &self.crowd;
                    let clips = [&c.clip];
                    let start = std::time::Instant::now();
                    for (ik, (_, k)) in self.pool.iter_mut().zip(&self.lifters) {
                        let (ct, legs, root) = &c.inputs[*k];
                        let times = [*ct];
                        let i = input(&clips, &times, legs, *root, DT);
                        black_box(ik.update(&i, &c.terrain, &c.config).unwrap());
                    }
                    start.elapsed().as_secs_f64() / self.lifters.len() as f64
                }
            }

            /// `predict/lift_event`'s lift-off (or, `flat`, without transition sweeps).
            pub struct Lift {
                clip: Clip,
                config: PredictConfig,
                terrain: TriangleTerrain,
                before: FootIk,
                at: Sampled,
                pool: Vec<FootIk>,
            }

            impl Lift {
                /// `flat`: without transition sweeps; `on_stairs`: `lift_event_stairs`'s.
                pub fn new(flat: bool, on_stairs: bool) -> Self {
                    let clip = walk();
                    let mut config = PredictConfig::default();
                    if flat {
                        config.transition_sub_section_length = 100.0;
                    }
                    let (terrain, start, ground): (_, _, fn(f32, f32) -> f32) = if on_stairs {
                        (stairs(), Vec3::new(0.1, 0.0, 0.0), stairs_height)
                    } else {
                        (heightfield(257), Vec3::new(12.0, 0.0, 4.0), height)
                    };
                    let at = |t: f32| {
                        let ct = t % CYCLE;
                        let mut root = start + Vec3::Z * (SPEED * t);
                        root.y = ground(root.x, root.z);
                        (ct, pose(&clip, ct), root)
                    };
                    let mut before = FootIk::new(2).made();
                    let lift_frame = (CYCLE / DT).ceil() as usize;
                    let clips = [&clip];
                    for k in 0..lift_frame {
                        let (ct, legs, root) = at(k as f32 * DT);
                        let dt = if k == 0 { 0.0 } else { DT };
                        let times = [ct];
                        let i = input(&clips, &times, &legs, root, dt);
                        before.update(&i, &terrain, &config).unwrap();
                    }
                    let at = at(lift_frame as f32 * DT);
                    Self {
                        clip,
                        config,
                        terrain,
                        before,
                        at,
                        pool: Vec::new(),
                    }
                }

                /// `predict/frame`'s solver and input: the walker after the lift-off, then a
                /// frame 0.2 s into that swing (repeated, it changes only eased weights).
                pub fn mid_swing(mut self) -> Frame {
                    let clips = [&self.clip];
                    let (ct, legs, root) = &self.at;
                    let times = [*ct];
                    let i = input(&clips, &times, legs, *root, DT);
                    self.before.update(&i, &self.terrain, &self.config).unwrap();
                    let t = (CYCLE / DT).ceil() * DT + 0.2;
                    let ct = t % CYCLE;
                    let mut root = Vec3::new(12.0, 0.0, 4.0) + Vec3::Z * (SPEED * t);
                    root.y = height(root.x, root.z);
                    let at = (ct, pose(&self.clip, ct), root);
                    let times = [ct];
                    let i = input(&clips, &times, &at.1, root, DT);
                    self.before.update(&i, &self.terrain, &self.config).unwrap();
                    Frame { lift: self, at }
                }

                /// Seconds per lift-off over 200 clones.
                pub fn batch(&mut self) -> f64 {
                    self.batch_of(200)
                }

                /// Seconds per lift-off over `n` clones (4,000 of them, 35 MB, leave the first
                /// ones' state out of cache, as a crowd's is).
                pub fn batch_of(&mut self, n: usize) -> f64 {
                    self.pool = (0..n).map(|_| self.before.clone()).collect();
                    let clips = [&self.clip];
                    let (ct, legs, root) = &self.at;
                    let times = [*ct];
                    let i = input(&clips, &times, legs, *root, DT);
                    let start = std::time::Instant::now();
                    for ik in &mut self.pool {
                        black_box(ik.update(&i, &self.terrain, &self.config).unwrap());
                    }
                    start.elapsed().as_secs_f64() / n as f64
                }
            }

            /// `predict/frame`: one solver's mid-swing frame, repeated.
            pub struct Frame {
                lift: Lift,
                at: Sampled,
            }

            impl Frame {
                /// Seconds per frame over 2,000 updates.
                pub fn batch(&mut self) -> f64 {
                    let l = &mut self.lift;
                    let clips = [&l.clip];
                    let (ct, legs, root) = &self.at;
                    let times = [*ct];
                    let start = std::time::Instant::now();
                    for _ in 0..2000 {
                        let i = input(&clips, &times, legs, *root, DT);
                        black_box(
                            l.before
                                .update(black_box(&i), &l.terrain, &l.config)
                                .unwrap(),
                        );
                    }
                    start.elapsed().as_secs_f64() / 2000.0
                }
            }
        }
    };
}

harness!(slot_a, a);
harness!(slot_b, b);

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs `a` and `b` alternately (which goes first alternates too) for `rounds` rounds.
fn alternate(
    rounds: usize,
    mut a: impl FnMut() -> f64,
    mut b: impl FnMut() -> f64,
    check: impl Fn(),
) -> (f64, f64, f64) {
    let (mut ta, mut tb, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..rounds {
        let (x, y) = if r % 2 == 0 {
            let x = a();
            (x, b())
        } else {
            let y = b();
            (a(), y)
        };
        check();
        ta.push(x);
        tb.push(y);
        ratio.push(y / x);
    }
    (median(&mut ta), median(&mut tb), median(&mut ratio))
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_else(|| "crowd".into());
    let rounds: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(150);
    let (unit, scale, (ta, tb, ratio)) = match mode.as_str() {
        "crowd" | "crowdstep" => {
            let step = mode == "crowdstep";
            let a = std::cell::RefCell::new(slot_a::Crowd::new(10_000));
            let b = std::cell::RefCell::new(slot_b::Crowd::new(10_000));
            let frame_a = || {
                let mut c = a.borrow_mut();
                if step { c.frame_sampling() } else { c.frame() }
            };
            let frame_b = || {
                let mut c = b.borrow_mut();
                if step { c.frame_sampling() } else { c.frame() }
            };
            let check = || {
                assert_eq!(
                    a.borrow().queries,
                    b.borrow().queries,
                    "both must do the same work"
                )
            };
            (
                "ms a frame",
                1e3,
                alternate(rounds, frame_a, frame_b, check),
            )
        }
        "flock" => {
            let a = std::cell::RefCell::new(slot_a::Flock::new(10_000));
            let b = std::cell::RefCell::new(slot_b::Flock::new(10_000));
            let check = || {
                assert_eq!(
                    a.borrow().queries(),
                    b.borrow().queries(),
                    "both must do the same work"
                )
            };
            let r = alternate(
                rounds,
                || a.borrow_mut().frame(),
                || b.borrow_mut().frame(),
                check,
            );
            ("ms a frame", 1e3, r)
        }
        "seq" => {
            let (mut a, mut b) = (slot_a::Sequence::new(), slot_b::Sequence::new());
            assert_eq!(a.len(), b.len(), "both must replay the same lift-offs");
            eprintln!("{} lift-offs", a.len());
            let r = alternate(rounds, || a.pass(), || b.pass(), || ());
            ("us a lift-off", 1e6, r)
        }
        "lift" | "flat" | "stairs" => {
            let (flat, on_stairs) = (mode == "flat", mode == "stairs");
            let (mut a, mut b) = (
                slot_a::Lift::new(flat, on_stairs),
                slot_b::Lift::new(flat, on_stairs),
            );
            let r = alternate(rounds, || a.batch(), || b.batch(), || ());
            ("us a lift-off", 1e6, r)
        }
        "cold" => {
            let (mut a, mut b) = (
                slot_a::Lift::new(false, false),
                slot_b::Lift::new(false, false),
            );
            let r = alternate(rounds, || a.batch_of(4000), || b.batch_of(4000), || ());
            ("us a lift-off", 1e6, r)
        }
        "frame" => {
            let mut a = slot_a::Lift::new(false, false).mid_swing();
            let mut b = slot_b::Lift::new(false, false).mid_swing();
            let r = alternate(rounds, || a.batch(), || b.batch(), || ());
            ("ns a frame", 1e9, r)
        }
        other => {
            eprintln!(
                "unknown mode {other:?}: crowd, crowdstep, flock, seq, lift, cold, flat, stairs or frame"
            );
            std::process::exit(2);
        }
    };
    println!(
        "{mode}: a {:.2} {unit}, b {:.2} {unit}, b/a {ratio:.3} (median of {rounds} rounds)",
        ta * scale,
        tb * scale
    );
    black_box(());
}
