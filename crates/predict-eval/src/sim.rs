//! A headless locomotion simulation: a character driven along +Z over a terrain by a gait
//! schedule, its clips blended in one sync group and fed to [`FootIk`], legs solved by two-bone IK.
//!
//! The same input drives both modes; only `is_apply_predict_ik` differs.

use predict_core::blend::{DirectionWeights, HipFacing, SyncGroup};
use predict_core::clip::{Clip, Direction, Gait};
use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::ik::{TwoBone, solve_two_bone};
use predict_core::predict::{
    ClipTimes, FootIk, FrameInput, FrameOutput, LegPose, RootPrediction, SolveError,
    TrajectoryPoint,
};
use predict_core::terrain::{Ray, Terrain, TriangleTerrain};

use crate::gait::{self, GaitParams, Limb, Rig};

/// The most feet the simulation drives (a quadruped's four; the core's limit).
pub const MAX_FEET: usize = predict_core::phase::MAX_FEET;

/// Which foot IK drives the legs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The ALS-style baseline alone.
    Reactive,
    /// Prediction, blended with the baseline as SPEC §5 says.
    Predictive,
    /// No foot IK at all: the animation as it is, on its root (the floor of what the
    /// animation itself plants).
    Raw,
}

impl Mode {
    /// `reactive`, `predictive` or `raw`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Reactive => "reactive",
            Self::Predictive => "predictive",
            Self::Raw => "raw",
        }
    }
}

/// A character: its proportions, legs and clips (two feet or four).
#[derive(Clone, Debug)]
pub struct Character {
    /// Name used in reports.
    pub name: String,
    /// Proportions (a quadruped's hind legs).
    pub rig: Rig,
    /// Each foot's leg, in the clips' foot order.
    pub limbs: Vec<Limb>,
    /// Each foot's ankle height above its sole when they differ (a quadruped's hind hocks stand
    /// higher than its front paws' wrists); `None`: every foot uses
    /// [`Character::config`]'s `foot_height_modify`.
    pub foot_heights: Option<Vec<f32>>,
    /// Standing clip.
    pub idle: Clip,
    /// Forward walk.
    pub walk: Clip,
    /// Forward run.
    pub run: Clip,
    /// Walks and runs in the other directions (`B`, `LF`, `RF`, `LB`, `RB`), as many as the
    /// character has; directional schedules need them.
    pub directional: Vec<Clip>,
}

impl Character {
    /// The project's generated biped.
    #[must_use]
    pub fn generated() -> Self {
        let rig = Rig::default();
        let directional = [GaitParams::WALK, GaitParams::RUN]
            .iter()
            .flat_map(|p| {
                Direction::ALL
                    .iter()
                    .filter(|&&d| d != Direction::F)
                    .map(move |&d| gait::make_clip(&rig, p, d))
            })
            .collect();
        Self {
            name: "generated_biped".into(),
            rig,
            limbs: rig.limbs().to_vec(),
            foot_heights: None,
            idle: gait::make_idle(&rig),
            walk: gait::make_clip(&rig, &GaitParams::WALK, Direction::F),
            run: gait::make_clip(&rig, &GaitParams::RUN, Direction::F),
            directional,
        }
    }

    /// Number of feet.
    #[must_use]
    pub fn foot_count(&self) -> usize {
        self.limbs.len()
    }

    /// The clip of `gait` (walk or run) travelling `direction`, if the character has it.
    #[must_use]
    pub fn clip(&self, gait: Gait, direction: Direction) -> Option<&Clip> {
        if direction == Direction::F {
            return match gait {
                Gait::Walk => Some(&self.walk),
                Gait::Run => Some(&self.run),
                _ => None,
            };
        }
        self.directional
            .iter()
            .find(|c| c.gait == gait && c.direction == direction)
    }

    /// Whether the character has every clip `schedule` plays.
    ///
    /// # Errors
    /// A message naming the character and the first missing clip.
    pub fn supports(&self, schedule: Schedule) -> Result<(), String> {
        for &direction in schedule.directions() {
            for gait in [Gait::Walk, Gait::Run] {
                if self.clip(gait, direction).is_none() {
                    return Err(format!(
                        "{}: no {} clip travelling {direction:?} (schedule {})",
                        self.name,
                        gait.name(),
                        schedule.name()
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The walks and runs in other directions than forward among `clips`, the first of each.
fn directional_clips<'a>(clips: impl Iterator<Item = &'a Clip>) -> Vec<Clip> {
    let mut out: Vec<Clip> = Vec::new();
    for c in clips {
        if matches!(c.gait, Gait::Walk | Gait::Run)
            && c.direction != Direction::F
            && !out
                .iter()
                .any(|o| o.gait == c.gait && o.direction == c.direction)
        {
            out.push(c.clone());
        }
    }
    out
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
            return Err(format!(
                "{}: a folder of baked clips drives bipeds only (baked clips carry no leg measures); load a quadruped from its glTF",
                dir.display()
            ));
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
            limbs: rig.limbs().to_vec(),
            foot_heights: None,
            idle: gait::make_idle(&rig),
            directional: directional_clips(clips.iter()),
            walk,
            run,
        })
    }

    /// A character from a glTF file, biped or quadruped: its walk and run animations baked on
    /// the fly by `curve-bake` (the first animation with each gait; a file without a run walks
    /// for both), its legs as measured over the walk, and a standing clip made for those legs.
    ///
    /// # Errors
    /// The bake's error naming the file, or a message when no animation walks or the character
    /// has more than [`MAX_FEET`] feet.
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
        let feet = walk.clip.feet.len();
        if !(2..=MAX_FEET).contains(&feet) || run.clip.feet.len() != feet {
            return Err(format!(
                "{}: {feet} feet in {}, {} in {}; the evaluator drives 2 to {MAX_FEET}",
                path.display(),
                walk.clip.name,
                run.clip.feet.len(),
                run.clip.name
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
        let idle = if feet == 2 {
            gait::make_idle(&rig)
        } else {
            // Each foot stands under its own hip, at its lowest, the toe as at mid-stance.
            let stand: Vec<(Vec3, Vec3)> = walk
                .limbs
                .iter()
                .enumerate()
                .map(|(f, limb)| {
                    let ankle = Vec3::new(limb.hip.x, walk.lowest_ankle[f].max(0.0), limb.hip.z);
                    let mid = walk.clip.phases.swings(f).first().map_or(0.0, |s| {
                        s.lift_off + s.duration + 0.5 * (walk.clip.length() - s.duration)
                    });
                    let d = walk.clip.toe_root_space(f, mid) - walk.clip.ankle_root_space(f, mid);
                    (ankle, ankle + d)
                })
                .collect();
            gait::make_stand(&stand)
        };
        let limbs = if feet == 2 {
            // A biped's two legs as its rig has them: one pair of proportions, knees forward.
            rig.limbs().to_vec()
        } else {
            walk.limbs.clone()
        };
        let foot_heights = (feet > 2).then(|| {
            walk.lowest_ankle
                .iter()
                .map(|h| h.clamp(0.02, 0.5))
                .collect()
        });
        Ok(Self {
            name,
            rig,
            limbs,
            foot_heights,
            idle,
            walk: walk.clip.clone(),
            run: run.clip.clone(),
            directional: directional_clips(file.baked.iter().map(|b| &b.clip)),
        })
    }
}

/// How the character moves over time: movement (0 idle, 1 moving) and gait (0 walk, 1 run)
/// weights, and the travel direction relative to the body, as functions of time. The root always
/// travels along +Z; a directional schedule turns the body instead.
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
    /// Walk or run the whole time with the clips of one direction: for `LF` the body faces
    /// 90° to the right of the path and strafes left along it, for `B` it walks backward.
    Strafe {
        /// The direction the clips travel, relative to the body.
        direction: Direction,
        /// Run instead of walk.
        run: bool,
    },
    /// Walk or run along the path while the body turns steadily left, once round every
    /// `period` seconds: the travel direction relative to the body sweeps through `F`, `RF`,
    /// `RB`, `B`, `LB`, `LF` (the hips turn backward between 60° and 120° off forward). The
    /// velocity stays on the path while the body turns, which the predictor does not model (it
    /// turns the velocity with the body, SPEC §4.1).
    Spin {
        /// Seconds per whole turn.
        period: f32,
        /// Run instead of walk.
        run: bool,
    },
    /// Walk forward weaving left and right: the body's yaw swings ±`amplitude` radians every
    /// `period` seconds and the velocity turns with it (a curved path, as SPEC §4.1 predicts).
    Slalom {
        /// Peak yaw off the path, radians.
        amplitude: f32,
        /// Seconds per left–right cycle.
        period: f32,
    },
}

/// Which way the body faces and the character travels relative to it, and how fast the body
/// turns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Heading {
    /// Travel direction in root space, radians from +Z (forward) toward +X (left).
    pub angle: f32,
    /// The body's yaw in the world, radians about +Y (0 faces +Z).
    pub yaw: f32,
    /// 0: sideways motion uses the hips-forward clips (`LF`, `RF`); 1: the hips-backward ones
    /// (`LB`, `RB`); between, both.
    pub hips_back: f32,
    /// The body's yaw rate, radians per second (counter-clockwise seen from above).
    pub yaw_rate: f32,
}

impl Heading {
    /// A heading straight along one direction's clips.
    #[must_use]
    pub fn of(direction: Direction) -> Self {
        use core::f32::consts::{FRAC_PI_2, PI};
        let (angle, hips_back) = match direction {
            Direction::F => (0.0, 0.0),
            Direction::B => (PI, 0.0),
            Direction::LF => (FRAC_PI_2, 0.0),
            Direction::RF => (-FRAC_PI_2, 0.0),
            Direction::LB => (FRAC_PI_2, 1.0),
            Direction::RB => (-FRAC_PI_2, 1.0),
        };
        Self {
            angle,
            yaw: 0.0 - angle,
            hips_back,
            yaw_rate: 0.0,
        }
    }

    /// The travel direction in root space.
    #[must_use]
    pub fn travel(&self) -> Vec3 {
        Vec3::new(self.angle.sin(), 0.0, self.angle.cos())
    }

    /// The body's rotation in the world.
    #[must_use]
    pub fn rotation(&self) -> Quat {
        Quat::from_rotation_y(self.yaw)
    }

    /// Weights of the six directional clips, indexed by [`Direction::index`] (ALS's velocity
    /// blend, the hips-forward and hips-backward blends mixed by `hips_back`).
    #[must_use]
    pub fn weights(&self) -> [f32; 6] {
        let v = self.travel();
        let front = DirectionWeights::from_velocity(v, HipFacing::Forward).0;
        let h = self.hips_back.clamp(0.0, 1.0);
        if h == 0.0 {
            return front;
        }
        let back = DirectionWeights::from_velocity(v, HipFacing::Backward).0;
        core::array::from_fn(|i| front[i] * (1.0 - h) + back[i] * h)
    }
}

impl Schedule {
    /// Whether the body turns (a slalom or a spin): its path ahead is then handed to the solver
    /// as a trajectory, where the velocity of the moment would mislead it.
    #[must_use]
    pub fn turns(self) -> bool {
        matches!(self, Self::Slalom { .. } | Self::Spin { .. })
    }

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
            Self::Strafe { run, .. } | Self::Spin { run, .. } => (1.0, if run { 1.0 } else { 0.0 }),
            Self::Slalom { .. } => (1.0, 0.0),
        }
    }

    /// The travel direction relative to the body at time `t`.
    #[must_use]
    pub fn heading(self, t: f32) -> Heading {
        use core::f32::consts::{PI, TAU};
        match self {
            Self::Strafe { direction, .. } => Heading::of(direction),
            Self::Spin { period, .. } => {
                // The body turns left at a constant rate, so the path swings to its right.
                let turned = (TAU * t / period).rem_euclid(TAU);
                let angle = if turned > PI { TAU - turned } else { -turned };
                let off = angle.abs();
                let u = ((off - PI / 3.0) / (PI / 3.0)).clamp(0.0, 1.0);
                Heading {
                    angle,
                    yaw: turned,
                    hips_back: u * u * (3.0 - 2.0 * u),
                    yaw_rate: TAU / period,
                }
            }
            Self::Slalom { amplitude, period } => {
                let w = TAU / period;
                Heading {
                    yaw: amplitude * (w * t).sin(),
                    yaw_rate: amplitude * w * (w * t).cos(),
                    ..Heading::default()
                }
            }
            _ => Heading::default(),
        }
    }

    /// The directions whose clips the schedule plays.
    #[must_use]
    pub fn directions(self) -> &'static [Direction] {
        match self {
            Self::Strafe { direction, .. } => match direction {
                Direction::F => &[Direction::F],
                Direction::B => &[Direction::B],
                Direction::LF => &[Direction::LF],
                Direction::RF => &[Direction::RF],
                Direction::LB => &[Direction::LB],
                Direction::RB => &[Direction::RB],
            },
            Self::Spin { .. } => &Direction::ALL,
            _ => &[Direction::F],
        }
    }

    /// Simulated seconds that keep the character on a scene's 12 m path.
    #[must_use]
    pub fn duration(self) -> f32 {
        match self {
            Self::Walk | Self::Strafe { run: false, .. } | Self::Slalom { .. } => 8.0,
            Self::Run | Self::Strafe { run: true, .. } => 3.4,
            Self::WalkToRun { at } => at + (12.0 - 1.4 * at) / 3.5,
            Self::IdleWalkIdle { stop, .. } => stop + 1.5,
            // Diagonal blends travel at about 0.8 of the clips' speed on average.
            Self::Spin { run: false, .. } => 10.0,
            Self::Spin { run: true, .. } => 4.0,
        }
    }

    /// Name used in reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        const WALKS: [&str; 6] = [
            "walk_F", "walk_B", "walk_LF", "walk_RF", "walk_LB", "walk_RB",
        ];
        const RUNS: [&str; 6] = ["run_F", "run_B", "run_LF", "run_RF", "run_LB", "run_RB"];
        match self {
            Self::Walk => "walk",
            Self::Run => "run",
            Self::WalkToRun { .. } => "walk_to_run",
            Self::IdleWalkIdle { .. } => "idle_walk_idle",
            Self::Strafe { direction, run } => {
                if run {
                    RUNS[direction.index()]
                } else {
                    WALKS[direction.index()]
                }
            }
            Self::Spin { run: false, .. } => "walk_spin",
            Self::Spin { run: true, .. } => "run_spin",
            Self::Slalom { .. } => "walk_slalom",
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
    /// The ankle's height above the sole (`foot_height_modify`, or the foot's own).
    pub foot_height: f32,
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
    /// Root (body) rotation, world space.
    pub rotation: Quat,
    /// Pelvis height, world space (root + hip height + pelvis offset).
    pub pelvis: f32,
    /// The feet: the first [`Frame::foot_count`] are the character's (use [`Frame::feet`]).
    pub feet: [FootFrame; MAX_FEET],
    /// How many feet the character has.
    pub foot_count: usize,
}

impl Frame {
    /// The character's feet, in the clips' foot order.
    #[must_use]
    pub fn feet(&self) -> &[FootFrame] {
        &self.feet[..self.foot_count]
    }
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
        /// Travel direction relative to the body.
        heading: Heading,
        /// The schedule ahead, when the root's path is known beyond this frame: the solver is
        /// then handed the trajectory it gives ([`RootPrediction::Trajectory`]); otherwise it
        /// predicts from the velocity.
        ahead: Option<Schedule>,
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

    /// Each foot's leg.
    #[must_use]
    pub fn limbs(&self) -> &[Limb] {
        match self {
            Self::Gait { character, .. } => &character.limbs,
            Self::Take(take) => &take.limbs,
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
    predicted: [Option<Vec3>; MAX_FEET],
    /// Where a take's root starts (its placement on the scene's path).
    take_origin: Vec3,
    /// What a take's lift-offs predict the root from.
    take_prediction: TakePrediction,
}

/// What the solver predicts a take's root from at each lift-off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TakePrediction {
    /// The take's own root motion over the remaining swing ([`RootPrediction::RootMotion`]).
    #[default]
    RootMotion,
    /// The root's velocity and yaw rate at lift-off ([`RootPrediction::Velocity`]).
    Velocity,
}

/// Seconds either side of a take's frame over which its root's motion is averaged into the
/// velocity a character controller would report: about a step.
const CAPSULE_WINDOW: f32 = 0.25;

/// Seconds of the path ahead a known schedule hands the solver, and the spacing of its points.
const TRAJECTORY_AHEAD: f32 = 1.5;
const TRAJECTORY_STEP: f32 = 0.05;

impl Walker {
    /// A biped walker at the path's start (`z = 0`) whose root follows the ground under `x = 0`
    /// for `z ∈ [from, to]`.
    #[must_use]
    pub fn new(terrain: &TriangleTerrain, mode: Mode, from: f32, to: f32) -> Self {
        Self::with_feet(terrain, mode, from, to, 2)
    }

    /// A walker for `character` as [`Walker::new`] makes one for the generated biped: as many
    /// feet as it has, each at its own ankle height when the feet differ.
    ///
    /// # Panics
    /// If the character has no feet, more than [`MAX_FEET`], or invalid foot heights (the
    /// [`Character`] constructors never make such).
    #[must_use]
    pub fn for_character(
        terrain: &TriangleTerrain,
        mode: Mode,
        from: f32,
        to: f32,
        character: &Character,
    ) -> Self {
        let mut w = Self::with_feet(terrain, mode, from, to, character.foot_count());
        if let Some(h) = &character.foot_heights {
            w.ik =
                w.ik.with_foot_heights(h)
                    .expect("one finite height per foot");
        }
        w
    }

    /// A walker as [`Walker::new`] for a character with `feet` feet.
    ///
    /// # Panics
    /// If `feet` is 0 or more than [`MAX_FEET`].
    #[must_use]
    pub fn with_feet(
        terrain: &TriangleTerrain,
        mode: Mode,
        from: f32,
        to: f32,
        feet: usize,
    ) -> Self {
        assert!(
            (1..=MAX_FEET).contains(&feet),
            "a walker drives 1 to {MAX_FEET} feet, not {feet}"
        );
        Self {
            mode,
            ik: FootIk::new(feet).expect("1 to MAX_FEET feet, checked above"),
            profile: RootProfile::new(terrain, from, to),
            frame: 0,
            time: 0.0,
            progress: 0.0,
            travelled: Vec3::ZERO,
            predicted: [None; MAX_FEET],
            take_origin: Vec3::ZERO,
            take_prediction: TakePrediction::RootMotion,
        }
    }

    /// A walker for `take`, placed on the path so that its travel crosses the scene's first
    /// obstacle a third of the way along (where the take is under way, however it starts and
    /// stops); on a scene without one it starts at `z = 0`.
    #[must_use]
    pub fn for_take(terrain: &TriangleTerrain, mode: Mode, take: &Take) -> Self {
        let travel = take.travel();
        let start = first_obstacle(terrain).map_or(0.0, |z| z - travel / 3.0);
        let mut w = Self::with_feet(
            terrain,
            mode,
            start - 2.0,
            start + travel + 2.0,
            take.limbs.len(),
        );
        w.take_origin = Vec3::new(0.0, 0.0, start);
        w
    }

    /// Predicts a take's root at each lift-off from `source` (its root motion by default).
    #[must_use]
    pub fn with_take_prediction(mut self, source: TakePrediction) -> Self {
        self.take_prediction = source;
        self
    }

    /// The path `schedule` gives the root over the next [`TRAJECTORY_AHEAD`] seconds from time
    /// `t`, at `speed`: the body's yaw and the direction of travel it schedules, the clips'
    /// `drift` off their heading as now, the root on the ground.
    fn trajectory(
        &self,
        schedule: Schedule,
        t: f32,
        speed: f32,
        drift: f32,
    ) -> Vec<TrajectoryPoint> {
        let steps = (TRAJECTORY_AHEAD / TRAJECTORY_STEP).round() as usize;
        let mut at = self.travelled;
        (1..=steps)
            .map(|k| {
                let ahead = k as f32 * TRAJECTORY_STEP;
                let h = schedule.heading(t + ahead);
                let path = Quat::from_rotation_y(h.yaw + h.angle) * Vec3::Z;
                at += path * (speed * TRAJECTORY_STEP);
                TrajectoryPoint {
                    time: ahead,
                    position: Vec3::new(at.x, self.profile.at(at.z).0, at.z),
                    yaw: h.yaw - drift,
                }
            })
            .collect()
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

    /// The solver's output of the last step: targets of both modes, swing states and blend
    /// weights (the record of every prediction step is [`FootIk::debug`], through
    /// [`ik`](Self::ik)).
    #[must_use]
    pub fn output(&self) -> &FrameOutput {
        self.ik.output()
    }

    /// Runs the solver on one frame's input and records the frame the metrics see.
    fn solve(
        &mut self,
        terrain: &TriangleTerrain,
        input: &FrameInput<'_>,
        poses: &[gait::LimbPose],
        config: &PredictConfig,
        time: f32,
        driver: &Driver<'_>,
    ) -> Result<Frame, SolveError> {
        let mut heights = [0.0; MAX_FEET];
        for (f, h) in heights.iter_mut().enumerate().take(input.legs.len()) {
            *h = self.ik.foot_height(f, config);
        }
        self.ik.update(input, terrain, config)?;
        Ok(record(
            time,
            input,
            driver.rig().hip_height,
            (driver.limbs(), poses, &heights),
            &self.ik,
            self.mode,
            &mut self.predicted,
        ))
    }

    /// Advances by `dt` seconds (the first step does not advance) and solves the frame.
    ///
    /// # Errors
    /// [`SolveError`] if the solver refuses the frame (an invalid configuration).
    ///
    /// # Panics
    /// If the driver's foot count is not the walker's.
    pub fn step(
        &mut self,
        terrain: &TriangleTerrain,
        driver: Driver<'_>,
        config: &PredictConfig,
        dt: f32,
    ) -> Result<Frame, SolveError> {
        let config = PredictConfig {
            // The raw animation shows no IK; its solver runs as the predictive one does (for the
            // swing states the metrics read) without reactive traces.
            is_apply_predict_ik: self.mode != Mode::Reactive,
            ..*config
        };
        use core::f32::consts::{PI, TAU};
        let first = self.frame == 0;
        let dt = if first { 0.0 } else { dt };
        let time = self.time + f64::from(dt);
        let t = time as f32;
        let limbs = driver.limbs();
        let feet = limbs.len();
        assert_eq!(
            feet,
            self.ik.foot_count(),
            "the walker was made for another foot count"
        );
        let mut poses = [gait::LimbPose::default(); MAX_FEET];
        let poses = &mut poses[..feet];
        let mut legs = [LegPose::default(); MAX_FEET];
        let legs = &mut legs[..feet];
        let frame = match driver {
            Driver::Gait {
                character,
                move_weight: m,
                run_weight: w,
                heading,
                ahead,
            } => {
                let directions = heading.weights();
                let mut clips = vec![&character.idle, &character.walk, &character.run];
                let f = directions[Direction::F.index()];
                let mut weights = vec![(1.0 - m).max(0.0), m * (1.0 - w) * f, m * w * f];
                // The other directions join while they weigh anything (the core blends at most
                // 12 clips, and keeps no state per clip between frames).
                for c in &character.directional {
                    let share = if c.gait == Gait::Run { w } else { 1.0 - w };
                    let weight = m * share * directions[c.direction.index()];
                    if weight > 0.0 {
                        clips.push(c);
                        weights.push(weight);
                    }
                }
                // Keep a sliver of idle so the weights never all vanish.
                if weights.iter().sum::<f32>() <= 0.0 {
                    weights.iter_mut().for_each(|x| *x = 0.0);
                    weights[0] = 1.0;
                }
                let lengths: Vec<f32> = clips.iter().map(|c| c.length()).collect();
                let group = SyncGroup::new(&lengths, &weights).map_err(SolveError::Blend)?;
                let leader_length = lengths[group.leader()];
                // Followers keep the leader's progress; the root travels what the blended feet
                // cover: the blended clips' own velocity, root space.
                let blended = group
                    .weights()
                    .iter()
                    .zip(&clips)
                    .map(|(b, c)| c.root_velocity * *b * c.length())
                    .sum::<Vec3>()
                    / leader_length;
                let flat = Vec3::new(blended.x, 0.0, blended.z);
                let speed = flat.length();
                // The clips may drift off the heading (a baked walk rarely runs straight along
                // +Z): turn the body by that drift, so the path runs where the schedule says.
                let (travel, drift) = if speed > 0.0 {
                    let d = flat.x.atan2(flat.z) - heading.angle;
                    // Into (−π, π]: a backward walk's −0 sideways component reads as −π.
                    let d = if d > PI {
                        d - TAU
                    } else if d <= -PI {
                        d + TAU
                    } else {
                        d
                    };
                    (flat / speed, d)
                } else {
                    (heading.travel(), 0.0)
                };
                self.progress = (self.progress + dt / leader_length).rem_euclid(1.0);
                let rotation = Quat::from_rotation_y(heading.yaw - drift);
                let path = rotation * travel;
                self.travelled.x += path.x * speed * dt;
                self.travelled.z += path.z * speed * dt;
                let times: Vec<f32> = lengths.iter().map(|l| self.progress * l).collect();
                // Extruded scenes are level across the path, so off-centre roots share its profile.
                let (root_y, slope) = self.profile.at(self.travelled.z);
                let root = Vec3::new(self.travelled.x, root_y, self.travelled.z);
                let mut ankles = Vec::with_capacity(clips.len());
                let mut toes = Vec::with_capacity(clips.len());
                for (side, (pose, leg)) in poses.iter_mut().zip(legs.iter_mut()).enumerate() {
                    ankles.clear();
                    toes.clear();
                    for (c, &ct) in clips.iter().zip(&times) {
                        ankles.push(c.ankle_root_space(side, ct));
                        toes.push(c.toe_root_space(side, ct));
                    }
                    *pose =
                        gait::limb_pose(&limbs[side], group.reblend(&ankles), group.reblend(&toes));
                    *leg = pose.foot();
                }
                let velocity = path * speed;
                let trajectory = match ahead {
                    Some(schedule) => self.trajectory(schedule, t, speed, drift),
                    None => Vec::new(),
                };
                let input = FrameInput {
                    dt,
                    root_position: root,
                    root_rotation: rotation,
                    root_velocity: Vec3::new(velocity.x, slope * velocity.z, velocity.z),
                    yaw_rate: heading.yaw_rate,
                    clips: &clips,
                    weights: &weights,
                    times: ClipTimes::PerClip(&times),
                    legs,
                    run_weight: w,
                    moving: m > 0.05,
                    root_prediction: if trajectory.is_empty() {
                        RootPrediction::Velocity
                    } else {
                        RootPrediction::Trajectory(&trajectory)
                    },
                };
                self.solve(terrain, &input, poses, &config, t, &driver)?
            }
            Driver::Take(take) => {
                let clip = &take.clip;
                // The take played by its own root motion from where it was placed, its body
                // turned so that its travel runs along +Z; the root on the scene's ground.
                let place = Quat::from_rotation_y(take.placement_yaw());
                let moved = clip.root_motion(0.0, t);
                let rotation = place * moved.rotation();
                let at = self.take_origin + place * moved.translation;
                self.travelled = Vec3::new(at.x, 0.0, at.z);
                let (root_y, slope) = self.profile.at(at.z);
                let root = Vec3::new(at.x, root_y, at.z);
                // The root's velocity and rate of turn as a character controller's capsule has
                // them: its motion over the stride about this time (the hips' sway within a step
                // is not the character's velocity), within the take.
                let (a, b) = (
                    (t - CAPSULE_WINDOW).max(0.0),
                    (t + CAPSULE_WINDOW).min(clip.length()),
                );
                let h = (b - a).max(1e-3);
                let next = clip.root_motion(a, b);
                let frame = place * clip.root_motion(0.0, a).rotation();
                let velocity = frame * next.translation / h;
                let times = [t];
                for (side, (pose, leg)) in poses.iter_mut().zip(legs.iter_mut()).enumerate() {
                    *pose = gait::limb_pose(
                        &limbs[side],
                        clip.ankle_root_space(side, t),
                        clip.toe_root_space(side, t),
                    );
                    *leg = pose.foot();
                }
                let input = FrameInput {
                    dt,
                    root_position: root,
                    root_rotation: rotation,
                    root_velocity: Vec3::new(velocity.x, slope * velocity.z, velocity.z),
                    yaw_rate: next.turn / h,
                    clips: &[clip],
                    weights: &[1.0],
                    times: ClipTimes::PerClip(&times),
                    legs,
                    run_weight: if clip.gait == Gait::Walk { 0.0 } else { 1.0 },
                    moving: true,
                    root_prediction: match self.take_prediction {
                        TakePrediction::RootMotion => RootPrediction::RootMotion,
                        TakePrediction::Velocity => RootPrediction::Velocity,
                    },
                };
                self.solve(terrain, &input, poses, &config, t, &driver)?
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
///
/// # Panics
/// If the character lacks a clip the schedule plays (see [`Character::supports`]): those
/// directions would silently play nothing.
pub fn simulate(
    terrain: &TriangleTerrain,
    character: &Character,
    schedule: Schedule,
    mode: Mode,
    fps: u32,
    duration: f32,
    config: &PredictConfig,
) -> Result<Run, SolveError> {
    if let Err(missing) = character.supports(schedule) {
        panic!("{missing}");
    }
    let dt = 1.0 / fps as f32;
    let frames = (duration * fps as f32).round() as usize;
    let top_speed = [&character.walk, &character.run]
        .iter()
        .map(|c| c.root_velocity.length())
        .fold(0.0, f32::max);
    let mut walker =
        Walker::for_character(terrain, mode, -1.0, top_speed * duration + 2.0, character);
    let mut out = Vec::with_capacity(frames);
    for k in 0..frames {
        let (move_weight, run_weight) = schedule.weights(k as f32 * dt);
        let driver = Driver::Gait {
            character,
            move_weight,
            run_weight,
            heading: schedule.heading(k as f32 * dt),
            ahead: schedule.turns().then_some(schedule),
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
    input: &FrameInput<'_>,
    hip_height: f32,
    (limbs, poses, foot_heights): (&[Limb], &[gait::LimbPose], &[f32; MAX_FEET]),
    ik: &FootIk,
    mode: Mode,
    predicted: &mut [Option<Vec3>; MAX_FEET],
) -> Frame {
    let output = ik.output();
    let (root, rotation) = (input.root_position, input.root_rotation);
    let targets = if mode == Mode::Raw {
        // The animated ankles where they are, untilted; the pelvis where the animation has it.
        let mut raw = predict_core::targets::IkTargets::new(input.legs.len());
        for (t, leg) in raw.feet_mut().iter_mut().zip(input.legs) {
            t.ankle_world = root + rotation * leg.ankle;
        }
        raw
    } else {
        output.targets
    };
    let mut frame = Frame {
        time,
        root,
        rotation,
        pelvis: root.y + hip_height + targets.pelvis_offset.y,
        foot_count: input.legs.len(),
        ..Frame::default()
    };
    for (side, leg) in poses.iter().enumerate() {
        let in_swing = output.in_swing[side];
        if in_swing {
            if output.swing_progress[side] == 0.0 || predicted[side].is_none() {
                predicted[side] = if mode == Mode::Predictive {
                    ik.debug()[side].plan.map(|p| p.landing)
                } else {
                    None
                };
            }
        } else {
            predicted[side] = None;
        }
        let offset = targets.pelvis_offset;
        let world = |p: Vec3| root + rotation * p;
        let hip = world(leg.hip) + offset;
        let bone = TwoBone {
            hip,
            knee: world(leg.knee) + offset,
            ankle: world(leg.ankle) + offset,
        };
        let pole = rotation * gait::limb_pole(&limbs[side], leg.ankle, leg.toe);
        let target = &targets.feet()[side];
        let solved = solve_two_bone(&bone, target.ankle_world, pole, 0.999);
        frame.feet[side] = FootFrame {
            raw_ankle: world(leg.ankle),
            ankle: solved.ankle,
            toe: world(leg.toe),
            hip,
            knee: solved.knee,
            tilt: target.tilt,
            foot_height: foot_heights[side],
            in_swing,
            over_reach: solved.over_reach,
            predicted_landing: predicted[side],
        };
    }
    frame
}

/// Where the ground along the path (`x = 0`) first leaves the height it starts at by more than
/// a centimetre, from `z = −1` on: a scene's first step, slope, bump or box. `None` for level
/// ground.
#[must_use]
pub fn first_obstacle(terrain: &TriangleTerrain) -> Option<f32> {
    let ground = |z: f32| {
        terrain
            .cast_ray(&Ray::new(Vec3::new(0.0, 100.0, z), Vec3::NEG_Y, 200.0))
            .ok()
            .flatten()
            .map(|h| h.point.y)
    };
    let (mut z, end) = (-1.0f32, 60.0f32);
    let start = ground(z)?;
    while z < end {
        z += 0.02;
        if ground(z).is_some_and(|h| (h - start).abs() > 0.01) {
            return Some(z);
        }
    }
    None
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
    /// The two legs.
    pub limbs: Vec<Limb>,
}

impl Take {
    /// The yaw that turns the take's start onto the path: its mean travel along +Z.
    #[must_use]
    pub fn placement_yaw(&self) -> f32 {
        let v = self.clip.root_velocity;
        if v.x == 0.0 && v.z == 0.0 {
            0.0
        } else {
            -v.x.atan2(v.z)
        }
    }

    /// The predictor's configuration for this take: the defaults, with the ankle height above
    /// the sole (`foot_height_modify`) and the foot box's height the take's own.
    #[must_use]
    pub fn config(&self) -> PredictConfig {
        let mut c = PredictConfig::default();
        let ankle = self.rig.ankle_height.clamp(0.02, 0.5);
        c.foot_height_modify = ankle;
        c.foot_box_trace_half_size.x = ankle * 0.5;
        c
    }

    /// How far the take's root travels along the path, metres.
    #[must_use]
    pub fn travel(&self) -> f32 {
        let whole = self.clip.root_motion(0.0, self.clip.length());
        (Quat::from_rotation_y(self.placement_yaw()) * whole.translation)
            .z
            .max(0.0)
    }

    /// Bakes a BVH take with `curve-bake` and measures its legs.
    ///
    /// # Errors
    /// The bake's error, naming the file.
    pub fn from_bvh(path: &std::path::Path) -> Result<Self, curve_bake::BakeError> {
        let baked = curve_bake::bake_bvh(path, &curve_bake::BakeOptions::default())?;
        let l = baked.legs;
        let lowest = |v: &[f32]| v.iter().copied().fold(f32::INFINITY, f32::min).max(0.0);
        let rig = Rig {
            hip_height: l.hip_height,
            hip_half_width: l.hip_half_width,
            thigh: l.thigh,
            shin: l.shin,
            ankle_height: lowest(&baked.lowest_ankle),
            toe_height: lowest(&baked.lowest_toe),
            ..Rig::default()
        };
        Ok(Self {
            name: baked.clip.name.clone(),
            clip: baked.clip,
            rig,
            limbs: rig.limbs().to_vec(),
        })
    }
}

/// Plays a take once from its start by its own root motion, placed on the path as
/// [`Walker::for_take`] places it, over `terrain`, its lift-offs predicting the root from
/// `prediction`.
///
/// # Errors
/// [`SolveError`] if the solver refuses a frame.
pub fn simulate_take(
    terrain: &TriangleTerrain,
    take: &Take,
    mode: Mode,
    prediction: TakePrediction,
    fps: u32,
    config: &PredictConfig,
) -> Result<Run, SolveError> {
    let clip = &take.clip;
    let dt = 1.0 / fps as f32;
    let frames = (clip.length() * fps as f32).floor() as usize;
    let mut walker = Walker::for_take(terrain, mode, take).with_take_prediction(prediction);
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
