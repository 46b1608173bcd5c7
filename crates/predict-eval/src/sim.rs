//! A headless locomotion simulation: a character driven along +Z over a terrain by a gait
//! schedule, its clips blended in one sync group and fed to [`FootIk`], legs solved by two-bone IK.
//!
//! The same input drives both modes; only `is_apply_predict_ik` differs.

use predict_core::blend::SyncGroup;
use predict_core::clip::Clip;
use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::ik::{TwoBone, solve_two_bone};
use predict_core::predict::{ClipTimes, FootIk, FrameInput, FrameOutput, LegPose, SolveError};
use predict_core::terrain::{Ray, Terrain, TriangleTerrain};

use crate::gait::{self, GaitParams, Rig};

/// Which foot IK drives the legs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The ALS-style baseline alone.
    Reactive,
    /// Prediction, blended with the baseline as SPEC §5 says.
    Predictive,
}

impl Mode {
    /// `reactive` or `predictive`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Reactive => "reactive",
            Self::Predictive => "predictive",
        }
    }
}

/// A biped: its rig and clips.
#[derive(Clone, Debug)]
pub struct Character {
    /// Name used in reports.
    pub name: String,
    /// Proportions.
    pub rig: Rig,
    /// Standing clip.
    pub idle: Clip,
    /// Forward walk.
    pub walk: Clip,
    /// Forward run.
    pub run: Clip,
}

impl Character {
    /// The project's generated biped.
    #[must_use]
    pub fn generated() -> Self {
        let rig = Rig::default();
        Self {
            name: "generated_biped".into(),
            rig,
            idle: gait::make_idle(&rig),
            walk: gait::make_clip(&rig, &GaitParams::WALK, predict_core::clip::Direction::F),
            run: gait::make_clip(&rig, &GaitParams::RUN, predict_core::clip::Direction::F),
        }
    }
}

impl Character {
    /// The predictor's configuration for this character: the defaults (sized for a human foot),
    /// with the ankle height above the sole — `foot_height_modify`, and the foot box's height —
    /// taken from the character's own legs.
    #[must_use]
    pub fn config(&self) -> PredictConfig {
        let mut c = PredictConfig::default();
        let ankle = self.rig.ankle_height.clamp(0.02, 0.5);
        c.foot_height_modify = ankle;
        c.foot_box_trace_half_size.x = ankle * 0.5;
        c
    }

    /// A biped from a folder of baked clips (`*.clip.json` / `*.clip.bin`, as `curve-bake bake`
    /// writes them): the forward walk and run (any walk or run when there is no forward one; a
    /// folder without a run walks for both). Baked clips carry no leg lengths, so the generated
    /// biped's legs are used, with the ankle and toe heights and the hips' width read from the
    /// walk's curves.
    ///
    /// # Errors
    /// A message naming the folder or the clip file that cannot be read.
    pub fn from_baked_folder(dir: &std::path::Path) -> Result<Self, String> {
        let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut clips = Vec::new();
        let mut paths: Vec<_> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                let n = p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                n.ends_with(".clip.json") || n.ends_with(".clip.bin")
            })
            .collect();
        paths.sort();
        for p in &paths {
            clips.push(curve_bake::read_clip(p).map_err(|e| e.to_string())?);
        }
        let pick = |g: predict_core::clip::Gait| {
            clips
                .iter()
                .find(|c| c.gait == g && c.direction == predict_core::clip::Direction::F)
                .or_else(|| clips.iter().find(|c| c.gait == g))
        };
        let walk = pick(predict_core::clip::Gait::Walk)
            .ok_or_else(|| format!("{}: no walking clip (*.clip.json)", dir.display()))?
            .clone();
        let run = pick(predict_core::clip::Gait::Run)
            .cloned()
            .unwrap_or_else(|| walk.clone());
        if walk.feet.len() != 2 || run.feet.len() != 2 {
            return Err(format!("{}: the evaluator drives bipeds", dir.display()));
        }
        let lowest = |f: &dyn Fn(f32) -> f32| {
            (0..=64)
                .map(|k| f(walk.length() * k as f32 / 64.0))
                .fold(f32::INFINITY, f32::min)
        };
        let rig = Rig {
            ankle_height: lowest(&|t| walk.ankle_root_space(0, t).y).max(0.0),
            toe_height: lowest(&|t| walk.toe_root_space(0, t).y).max(0.0),
            hip_half_width: (walk.ankle_root_space(0, 0.0).x - walk.ankle_root_space(1, 0.0).x)
                .abs()
                .max(0.02)
                * 0.5,
            ..Rig::default()
        };
        let name = dir
            .file_name()
            .map_or_else(|| "baked".to_string(), |s| s.to_string_lossy().into_owned());
        Ok(Self {
            name,
            rig,
            idle: gait::make_idle(&rig),
            walk,
            run,
        })
    }

    /// A biped from a glTF file: its walk and run animations baked on the fly by `curve-bake`
    /// (the first animation with each gait; a file without a run walks for both), its legs as
    /// measured over the walk, and a standing clip made for those legs.
    ///
    /// # Errors
    /// The bake's error naming the file, or a message when no animation walks or the character
    /// does not have two feet (quadrupeds bake, but the evaluator drives bipeds).
    pub fn from_gltf(path: &std::path::Path, unit: Option<f32>) -> Result<Self, String> {
        let options = curve_bake::BakeOptions {
            unit,
            ..curve_bake::BakeOptions::default()
        };
        let file = curve_bake::bake_file(path, &options, &[]).map_err(|e| e.to_string())?;
        // A name that says the gait first (classification defaults unnamed motion to a walk:
        // RobotExpressive's Death would do), then the classified gait.
        let by_name = |word: &str| {
            file.baked
                .iter()
                .find(|b| b.clip.name.to_ascii_lowercase().contains(word))
        };
        let by_gait = |g: predict_core::clip::Gait| file.baked.iter().find(|b| b.clip.gait == g);
        let walk = by_name("walk")
            .or_else(|| by_gait(predict_core::clip::Gait::Walk))
            .or_else(|| file.baked.first())
            .ok_or_else(|| format!("{}: no animation has a gait", path.display()))?;
        let run = by_name("run")
            .or_else(|| by_gait(predict_core::clip::Gait::Run))
            .unwrap_or(walk);
        if walk.clip.feet.len() != 2 || run.clip.feet.len() != 2 {
            return Err(format!(
                "{}: {} feet; the evaluator drives bipeds",
                path.display(),
                walk.clip.feet.len()
            ));
        }
        let l = walk.legs;
        let ankle_height = walk
            .lowest_ankle
            .iter()
            .copied()
            .fold(f32::INFINITY, f32::min);
        let toe_height = walk
            .lowest_toe
            .iter()
            .copied()
            .fold(f32::INFINITY, f32::min);
        // Ankle-to-toe reach at mid-stance of the left foot.
        let stance = walk.clip.phases.swings(0).first().map_or(0.0, |s| {
            s.lift_off + s.duration + 0.5 * (walk.clip.length() - s.duration)
        });
        let d = walk.clip.toe_root_space(0, stance) - walk.clip.ankle_root_space(0, stance);
        let rig = Rig {
            hip_height: l.hip_height,
            hip_half_width: l.hip_half_width,
            thigh: l.thigh,
            shin: l.shin,
            ankle_height: ankle_height.max(0.0),
            toe_length: Vec3::new(d.x, 0.0, d.z).length(),
            toe_height: toe_height.max(0.0),
        };
        let name = path
            .file_stem()
            .map_or_else(|| "gltf".to_string(), |s| s.to_string_lossy().into_owned());
        Ok(Self {
            name,
            rig,
            idle: gait::make_idle(&rig),
            walk: walk.clip.clone(),
            run: run.clip.clone(),
        })
    }
}

/// How the character moves over time: movement (0 idle, 1 moving) and gait (0 walk, 1 run)
/// weights as functions of time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Schedule {
    /// Walk the whole time.
    Walk,
    /// Run the whole time.
    Run,
    /// Walk, switching to a run over 0.4 s at `at` seconds.
    WalkToRun {
        /// Switch time, seconds.
        at: f32,
    },
    /// Stand, walk from `start` to `stop` seconds (0.5 s blends), stand again.
    IdleWalkIdle {
        /// Start of walking.
        start: f32,
        /// End of walking.
        stop: f32,
    },
}

impl Schedule {
    /// `(move weight, run weight)` at time `t`.
    #[must_use]
    pub fn weights(self, t: f32) -> (f32, f32) {
        match self {
            Self::Walk => (1.0, 0.0),
            Self::Run => (1.0, 1.0),
            Self::WalkToRun { at } => (1.0, ((t - at) / 0.4).clamp(0.0, 1.0)),
            Self::IdleWalkIdle { start, stop } => {
                let m = ((t - start) / 0.5)
                    .clamp(0.0, 1.0)
                    .min(((stop - t) / 0.5).clamp(0.0, 1.0));
                (m, 0.0)
            }
        }
    }

    /// Simulated seconds that keep the character on a scene's 12 m path.
    #[must_use]
    pub fn duration(self) -> f32 {
        match self {
            Self::Walk => 8.0,
            Self::Run => 3.4,
            Self::WalkToRun { at } => at + (12.0 - 1.4 * at) / 3.5,
            Self::IdleWalkIdle { stop, .. } => stop + 1.5,
        }
    }

    /// Name used in reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Walk => "walk",
            Self::Run => "run",
            Self::WalkToRun { .. } => "walk_to_run",
            Self::IdleWalkIdle { .. } => "idle_walk_idle",
        }
    }
}

/// One foot in one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FootFrame {
    /// Animated ankle, world space.
    pub raw_ankle: Vec3,
    /// Ankle after IK (the target, clamped to the leg's reach), world space.
    pub ankle: Vec3,
    /// Animated toe, world space.
    pub toe: Vec3,
    /// Hip after the pelvis offset, world space.
    pub hip: Vec3,
    /// Knee after IK, world space.
    pub knee: Vec3,
    /// Ground tilt applied to the foot (`tilt * animated rotation`).
    pub tilt: Quat,
    /// Whether the foot is in a swing.
    pub in_swing: bool,
    /// Whether the IK target was out of the leg's reach.
    pub over_reach: bool,
    /// The predicted landing ankle of the current swing, when prediction planned one.
    pub predicted_landing: Option<Vec3>,
}

/// One simulated frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Frame {
    /// Time, seconds.
    pub time: f32,
    /// Root position, world space.
    pub root: Vec3,
    /// Pelvis height, world space (root + hip height + pelvis offset).
    pub pelvis: f32,
    /// The feet.
    pub feet: [FootFrame; 2],
}

/// A whole run.
#[derive(Clone, Debug)]
pub struct Run {
    /// Frames per second.
    pub fps: u32,
    /// The frames.
    pub frames: Vec<Frame>,
    /// Terrain queries made by the predictor.
    pub prediction_queries: u64,
    /// Traces made by the reactive baseline.
    pub reactive_traces: u64,
}

/// Ground height under `(x, z)`: a ray from high above (`None` over a hole).
#[must_use]
pub fn ground_height<T: Terrain + ?Sized>(terrain: &T, x: f32, z: f32) -> Option<f32> {
    let top = 50.0;
    terrain
        .cast_ray(&Ray::new(Vec3::new(x, top, z), Vec3::NEG_Y, 100.0))
        .ok()
        .flatten()
        .map(|h| h.point.y)
}

/// The root (capsule bottom) height along the path: the ground under `x = 0` sampled every
/// centimetre, smoothed with a raised-cosine window 0.8 m wide (as a capsule gliding over stair
/// noses would be), read back with Catmull–Rom interpolation. Smooth in time, so both modes share
/// a root without jerk of its own.
#[derive(Clone, Debug)]
pub struct RootProfile {
    start: f32,
    step: f32,
    heights: Vec<f32>,
}

impl RootProfile {
    /// Samples the profile over `z ∈ [from, to]`.
    #[must_use]
    pub fn new<T: Terrain + ?Sized>(terrain: &T, from: f32, to: f32) -> Self {
        let step = 0.01;
        let half = 40; // 0.4 m each side
        let n = ((to - from) / step).ceil() as usize + 1;
        let raw: Vec<Option<f32>> = (0..n + 2 * half)
            .map(|i| ground_height(terrain, 0.0, from + (i as f32 - half as f32) * step))
            .collect();
        let window: Vec<f32> = (0..=2 * half)
            .map(|k| {
                0.5 + 0.5 * ((k as f32 - half as f32) / half as f32 * core::f32::consts::PI).cos()
            })
            .collect();
        let heights = (0..n)
            .map(|i| {
                let (mut sum, mut weight) = (0.0, 0.0);
                for (k, w) in window.iter().enumerate() {
                    if let Some(h) = raw[i + k] {
                        sum += h * w;
                        weight += w;
                    }
                }
                if weight > 0.0 { sum / weight } else { 0.0 }
            })
            .collect();
        Self {
            start: from,
            step,
            heights,
        }
    }

    /// Height and its slope `dy/dz` at `z` (clamped to the sampled range).
    #[must_use]
    pub fn at(&self, z: f32) -> (f32, f32) {
        let n = self.heights.len();
        let x = ((z - self.start) / self.step).clamp(0.0, (n - 1) as f32);
        let i = (x.floor() as usize).min(n.saturating_sub(2));
        let s = x - i as f32;
        let h = |j: isize| self.heights[j.clamp(0, n as isize - 1) as usize];
        let (p0, p1, p2, p3) = (
            h(i as isize - 1),
            h(i as isize),
            h(i as isize + 1),
            h(i as isize + 2),
        );
        // Catmull–Rom.
        let a = -0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3;
        let b = p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3;
        let c = -0.5 * p0 + 0.5 * p2;
        let y = ((a * s + b) * s + c) * s + p1;
        let dy = ((3.0 * a * s + 2.0 * b) * s + c) / self.step;
        (y, dy)
    }
}

/// What moves the character: the generated biped's idle/walk/run blend at given weights, or a
/// take played from its start with its own root motion.
#[derive(Clone, Copy, Debug)]
pub enum Driver<'a> {
    /// A [`Character`]'s clips blended by movement and gait weight.
    Gait {
        /// The character.
        character: &'a Character,
        /// 0 standing, 1 moving.
        move_weight: f32,
        /// 0 walking, 1 running.
        run_weight: f32,
    },
    /// A baked take.
    Take(&'a Take),
}

impl Driver<'_> {
    /// The leg proportions.
    #[must_use]
    pub fn rig(&self) -> Rig {
        match self {
            Self::Gait { character, .. } => character.rig,
            Self::Take(take) => take.rig,
        }
    }
}

/// The simulation one frame at a time: the solver's state, the root's progress along the path
/// and the landing each swing predicted. [`simulate`] and [`simulate_take`] loop over it; the
/// viewer steps it live.
#[derive(Clone, Debug)]
pub struct Walker {
    mode: Mode,
    ik: FootIk,
    profile: RootProfile,
    frame: usize,
    // f64 so that a sum of equal steps is exactly `k · dt` (every step's `f32` is exact in it).
    time: f64,
    progress: f32,
    travelled: Vec3,
    predicted: [Option<Vec3>; 2],
}

impl Walker {
    /// A walker at the path's start (`z = 0`) whose root follows the ground under `x = 0` for
    /// `z ∈ [from, to]`.
    #[must_use]
    pub fn new(terrain: &TriangleTerrain, mode: Mode, from: f32, to: f32) -> Self {
        Self {
            mode,
            ik: FootIk::new(2),
            profile: RootProfile::new(terrain, from, to),
            frame: 0,
            time: 0.0,
            progress: 0.0,
            travelled: Vec3::ZERO,
            predicted: [None; 2],
        }
    }

    /// Which foot IK drives the legs.
    #[must_use]
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Switches the foot IK; the solver keeps its state, so the change blends as SPEC §5 says.
    pub fn set_mode(&mut self, mode: Mode) {
        self.mode = mode;
    }

    /// Simulated seconds so far.
    #[must_use]
    pub fn time(&self) -> f32 {
        self.time as f32
    }

    /// Root travel along the path so far, metres.
    #[must_use]
    pub fn travelled(&self) -> Vec3 {
        self.travelled
    }

    /// The solver, for its counters.
    #[must_use]
    pub fn ik(&self) -> &FootIk {
        &self.ik
    }

    /// The solver's full output of the last step: targets of both modes and the debug record of
    /// every prediction step.
    #[must_use]
    pub fn output(&self) -> &FrameOutput {
        self.ik.output()
    }

    /// Runs the solver on one frame's input and records the frame the metrics see.
    fn solve(
        &mut self,
        terrain: &TriangleTerrain,
        input: &FrameInput<'_>,
        config: &PredictConfig,
        time: f32,
        hip_height: f32,
    ) -> Result<Frame, SolveError> {
        let legs: [LegPose; 2] = [input.legs[0], input.legs[1]];
        let output = self.ik.update(input, terrain, config)?;
        Ok(record(
            time,
            input.root_position,
            hip_height,
            &legs,
            output,
            self.mode,
            &mut self.predicted,
        ))
    }

    /// Advances by `dt` seconds (the first step does not advance) and solves the frame.
    ///
    /// # Errors
    /// [`SolveError`] if the solver refuses the frame (an invalid configuration).
    pub fn step(
        &mut self,
        terrain: &TriangleTerrain,
        driver: Driver<'_>,
        config: &PredictConfig,
        dt: f32,
    ) -> Result<Frame, SolveError> {
        let config = PredictConfig {
            is_apply_predict_ik: self.mode == Mode::Predictive,
            ..*config
        };
        let first = self.frame == 0;
        let dt = if first { 0.0 } else { dt };
        let time = self.time + f64::from(dt);
        let t = time as f32;
        let rig = driver.rig();
        let mut legs = [LegPose::default(); 2];
        let frame = match driver {
            Driver::Gait {
                character,
                move_weight: m,
                run_weight: w,
            } => {
                let clips = [&character.idle, &character.walk, &character.run];
                let weights = [(1.0 - m).max(0.0), m * (1.0 - w), m * w];
                // Keep a sliver of idle so the weights never all vanish.
                let weights = if weights.iter().sum::<f32>() <= 0.0 {
                    [1.0, 0.0, 0.0]
                } else {
                    weights
                };
                let lengths = clips.map(Clip::length);
                let group = SyncGroup::new(&lengths, &weights).map_err(SolveError::Blend)?;
                let leader_length = lengths[group.leader()];
                // Followers keep the leader's progress; the root travels what the blended feet
                // cover.
                let speed: f32 = group
                    .weights()
                    .iter()
                    .zip(&clips)
                    .map(|(b, c)| b * c.root_velocity.length() * c.length())
                    .sum::<f32>()
                    / leader_length;
                self.progress = (self.progress + dt / leader_length).rem_euclid(1.0);
                self.travelled.z += speed * dt;
                let times = lengths.map(|l| self.progress * l);
                let (root_y, slope) = self.profile.at(self.travelled.z);
                let root = Vec3::new(0.0, root_y, self.travelled.z);
                for (side, leg) in legs.iter_mut().enumerate() {
                    let ankle = group
                        .reblend(&[0, 1, 2].map(|i| clips[i].ankle_root_space(side, times[i])));
                    let toe =
                        group.reblend(&[0, 1, 2].map(|i| clips[i].toe_root_space(side, times[i])));
                    *leg = gait::leg_pose(&rig, side, ankle, toe);
                }
                let input = FrameInput {
                    dt,
                    root_position: root,
                    root_rotation: Quat::IDENTITY,
                    root_velocity: Vec3::new(0.0, slope * speed, speed),
                    yaw_rate: 0.0,
                    clips: &clips,
                    weights: &weights,
                    times: ClipTimes::PerClip(&times),
                    legs: &legs,
                    run_weight: w,
                    moving: m > 0.05,
                };
                self.solve(terrain, &input, &config, t, rig.hip_height)?
            }
            Driver::Take(take) => {
                let clip = &take.clip;
                let velocity = clip.root_velocity;
                self.travelled = Vec3::new(velocity.x, 0.0, velocity.z) * t;
                let (root_y, slope) = self.profile.at(self.travelled.z);
                let root = Vec3::new(self.travelled.x, root_y, self.travelled.z);
                let times = [t];
                for (side, leg) in legs.iter_mut().enumerate() {
                    *leg = gait::leg_pose(
                        &rig,
                        side,
                        clip.ankle_root_space(side, t),
                        clip.toe_root_space(side, t),
                    );
                }
                let input = FrameInput {
                    dt,
                    root_position: root,
                    root_rotation: Quat::IDENTITY,
                    root_velocity: Vec3::new(velocity.x, slope * velocity.z, velocity.z),
                    yaw_rate: 0.0,
                    clips: &[clip],
                    weights: &[1.0],
                    times: ClipTimes::PerClip(&times),
                    legs: &legs,
                    run_weight: if clip.gait == predict_core::clip::Gait::Walk {
                        0.0
                    } else {
                        1.0
                    },
                    moving: true,
                };
                self.solve(terrain, &input, &config, t, rig.hip_height)?
            }
        };
        self.frame += 1;
        self.time = time;
        Ok(frame)
    }
}

/// Simulates `duration` seconds at `fps` from `z = 0`.
///
/// # Errors
/// [`SolveError`] if the solver refuses a frame (an invalid configuration).
pub fn simulate(
    terrain: &TriangleTerrain,
    character: &Character,
    schedule: Schedule,
    mode: Mode,
    fps: u32,
    duration: f32,
    config: &PredictConfig,
) -> Result<Run, SolveError> {
    let dt = 1.0 / fps as f32;
    let frames = (duration * fps as f32).round() as usize;
    let top_speed = [&character.walk, &character.run]
        .iter()
        .map(|c| c.root_velocity.length())
        .fold(0.0, f32::max);
    let mut walker = Walker::new(terrain, mode, -1.0, top_speed * duration + 2.0);
    let mut out = Vec::with_capacity(frames);
    for k in 0..frames {
        let (move_weight, run_weight) = schedule.weights(k as f32 * dt);
        let driver = Driver::Gait {
            character,
            move_weight,
            run_weight,
        };
        out.push(walker.step(terrain, driver, config, dt)?);
    }
    Ok(Run {
        fps,
        frames: out,
        prediction_queries: walker.ik().prediction_queries(),
        reactive_traces: walker.ik().reactive_traces(),
    })
}

/// One solved frame as the metrics see it: legs solved by two-bone IK onto the targets, the
/// pelvis offset applied, and the landing predicted for each swing remembered until touchdown.
fn record(
    time: f32,
    root: Vec3,
    hip_height: f32,
    legs: &[LegPose; 2],
    output: &predict_core::predict::FrameOutput,
    mode: Mode,
    predicted: &mut [Option<Vec3>; 2],
) -> Frame {
    let targets = output.targets;
    let mut frame = Frame {
        time,
        root,
        pelvis: root.y + hip_height + targets.pelvis_offset.y,
        ..Frame::default()
    };
    for side in 0..2 {
        let debug = &output.debug[side];
        if debug.in_swing {
            if debug.swing_progress == 0.0 || predicted[side].is_none() {
                predicted[side] = if mode == Mode::Predictive {
                    debug.plan.map(|p| p.landing)
                } else {
                    None
                };
            }
        } else {
            predicted[side] = None;
        }
        let leg = legs[side];
        let offset = targets.pelvis_offset;
        let hip = root + leg.hip + offset;
        let bone = TwoBone {
            hip,
            knee: root + leg.knee + offset,
            ankle: root + leg.ankle + offset,
        };
        let solved = solve_two_bone(&bone, targets.feet()[side].ankle_world, Vec3::Z, 0.999);
        frame.feet[side] = FootFrame {
            raw_ankle: root + leg.ankle,
            ankle: solved.ankle,
            toe: root + leg.toe,
            hip,
            knee: solved.knee,
            tilt: targets.feet()[side].tilt,
            in_swing: debug.in_swing,
            over_reach: solved.over_reach,
            predicted_landing: predicted[side],
        };
    }
    frame
}

/// A baked take (motion capture) and the leg proportions measured from it.
#[derive(Clone, Debug)]
pub struct Take {
    /// Name used in reports.
    pub name: String,
    /// The baked, non-looping clip.
    pub clip: Clip,
    /// Proportions: hip positions, bone lengths, hip height.
    pub rig: Rig,
}

impl Take {
    /// Bakes a BVH take with `curve-bake` and measures its legs.
    ///
    /// # Errors
    /// The bake's error, naming the file.
    pub fn from_bvh(path: &std::path::Path) -> Result<Self, curve_bake::BakeError> {
        let baked = curve_bake::bake_bvh(path, &curve_bake::BakeOptions::default())?;
        let l = baked.legs;
        let rig = Rig {
            hip_height: l.hip_height,
            hip_half_width: l.hip_half_width,
            thigh: l.thigh,
            shin: l.shin,
            ..Rig::default()
        };
        Ok(Self {
            name: baked.clip.name.clone(),
            clip: baked.clip,
            rig,
        })
    }
}

/// Plays a take once from its start, its root travelling at the take's own root velocity from
/// `z = 0`, over `terrain`.
///
/// # Errors
/// [`SolveError`] if the solver refuses a frame.
pub fn simulate_take(
    terrain: &TriangleTerrain,
    take: &Take,
    mode: Mode,
    fps: u32,
    config: &PredictConfig,
) -> Result<Run, SolveError> {
    let clip = &take.clip;
    let dt = 1.0 / fps as f32;
    let frames = (clip.length() * fps as f32).floor() as usize;
    let reach = clip.root_velocity.length() * clip.length() + 2.0;
    let mut walker = Walker::new(terrain, mode, -reach, reach);
    let mut out = Vec::with_capacity(frames);
    for _ in 0..frames {
        out.push(walker.step(terrain, Driver::Take(take), config, dt)?);
    }
    Ok(Run {
        fps,
        frames: out,
        prediction_queries: walker.ik().prediction_queries(),
        reactive_traces: walker.ik().reactive_traces(),
    })
}
