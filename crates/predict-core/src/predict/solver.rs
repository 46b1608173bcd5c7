//! [`FootIk`]: the per-character solver, one call per frame.

use alloc::boxed::Box;
use core::fmt;

use glam::{Quat, Vec3, Vec4};

use super::Rejection;
use super::landing::{Landing, LandingQuery, LandingTrace, find_landing, foot_yaw};
use super::smootherstep;
use super::swing::SwingPlan;
use super::transitions::{SwingEnds, SwingProfile, profile_swing};
use crate::MAX_COORDINATE;
use crate::blend::{BlendError, MAX_BLEND_CLIPS, PerClip, SyncGroup};
use crate::clip::Clip;
use crate::config::{ConfigError, PredictConfig};
use crate::ik::ground_tilt;
use crate::math::{cos, sin};
use crate::phase::MAX_FEET;
use crate::reactive::{ReactiveConfig, ReactiveFootIk};
use crate::targets::{FootTarget, IkTargets, approach};
use crate::terrain::Terrain;

/// The animated foot of one leg this frame, root space (+Z forward, +Y up), before any IK: what
/// the solver reads of the pose (the leg's hip and knee are the caller's, for its own IK).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegPose {
    /// Ankle.
    pub ankle: Vec3,
    /// Toe (ball of the foot).
    pub toe: Vec3,
}

/// Where each clip of the blend is in its cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ClipTimes<'a> {
    /// Each clip's own time, seconds, the clips kept in one sync group (a follower plays at
    /// the leader's progress, as Unreal's sync groups and this crate's evaluator play them).
    PerClip(&'a [f32]),
    /// Each clip's own time, seconds, and its own playback speed (1 is its authored pace; 0,
    /// or under a millionth of it, paused), the clips not kept in step: each plays on at its own speed, as Bevy's
    /// `AnimationPlayer` plays the animations of a graph. A swing's real time to landing is each
    /// clip's remaining swing over its speed, blended by the weights. A clip played backwards is
    /// not predicted: give its speed as 0 (a negative speed is refused).
    Unsynced {
        /// Each clip's time, seconds.
        times: &'a [f32],
        /// Each clip's playback speed, finite and not negative.
        speeds: &'a [f32],
    },
    /// Only the blended curve values are known (Unreal's anim graph): `CurrentAnimTime` and each
    /// foot's `UptoDown`; every clip's own values are un-mixed from them (SPEC §3).
    Blended {
        /// The blended `CurrentAnimTime`.
        current_anim_time: f32,
        /// The blended `UptoDown` of each foot.
        up_to_down: &'a [f32],
    },
}

/// A point of a future root trajectory ([`RootPrediction::Trajectory`]): where the root will be
/// and which way it will face, some seconds from this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrajectoryPoint {
    /// Seconds from this frame; positive, and increasing along a trajectory.
    pub time: f32,
    /// The root's position then, world space.
    pub position: Vec3,
    /// The root's yaw then, world space: radians about +Y, 0 facing +Z.
    pub yaw: f32,
}

/// Where the solver takes the root to be when a swinging foot lands (SPEC §4's raw landing is
/// the clips' foot at landing, placed by the root then).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub enum RootPrediction<'a> {
    /// The root moves on at this frame's `root_velocity`, turning at `yaw_rate` with its
    /// velocity (the seed's rule): for characters moved by a capsule and no more known.
    #[default]
    Velocity,
    /// The clips' own root motion over each clip's remaining swing, re-blended with the
    /// weights ([`Clip::root_motion`]): for engines that move characters by root motion. The
    /// vertical still follows `root_velocity`.
    RootMotion,
    /// The caller's future trajectory (a gameplay or motion-matching trajectory), at least one
    /// point: interpolated between its points (from this frame's root before the first), and on
    /// past the last at the last stretch's velocity and rate of turn.
    Trajectory(&'a [TrajectoryPoint]),
}

/// A box of world space, its lower and upper corners: where a lift-off will read the terrain
/// (`FootIk::update_hinted`, with the `internals` feature).
pub(crate) type TerrainBox = (Vec3, Vec3);

/// Where a lift-off due within the next frame will read the terrain, and which feet lift
/// (`FootIk::update_hinted`'s box, with the feet a crowd hints the debug records of).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LiftHint {
    pub(crate) region: TerrainBox,
    /// Bit `f` for foot `f`.
    pub(crate) feet: u8,
}

/// Everything the solver reads in one frame.
#[derive(Clone, Copy, Debug)]
pub struct FrameInput<'a> {
    /// Seconds since the previous frame.
    pub dt: f32,
    /// Root (capsule bottom) position, world space.
    pub root_position: Vec3,
    /// Root rotation, world space.
    pub root_rotation: Quat,
    /// Root linear velocity, world space, metres per second.
    pub root_velocity: Vec3,
    /// Root yaw rate about +Y, radians per second.
    pub yaw_rate: f32,
    /// The clips of the locomotion blend (one sync group).
    pub clips: &'a [&'a Clip],
    /// Their final blend weights (state weight × direction weight).
    pub weights: &'a [f32],
    /// Where the clips are.
    pub times: ClipTimes<'a>,
    /// The animated pose of each leg, in the clips' foot order.
    pub legs: &'a [LegPose],
    /// Walk↔run gait weight: 0 walking, 1 running.
    pub run_weight: f32,
    /// Whether the character is moving (false: idle).
    pub moving: bool,
    /// Where the root is taken to be when a foot lands.
    pub root_prediction: RootPrediction<'a>,
}

/// Why a frame could not be solved (or a solver made).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SolveError {
    /// The configuration is invalid.
    Config(ConfigError),
    /// The blend weights or clip lengths are invalid.
    Blend(BlendError),
    /// A clip has a different number of feet than the legs given.
    FootCount {
        /// Index of the clip.
        clip: usize,
        /// Feet in the clip.
        found: usize,
        /// Legs given.
        expected: usize,
    },
    /// The number of legs given differs from the solver's foot count.
    LegCount {
        /// Legs given.
        found: usize,
        /// Feet of the solver.
        expected: usize,
    },
    /// Per-clip times or blended `UptoDown` values do not match the clips or feet.
    TimesCount {
        /// Values given.
        found: usize,
        /// Values expected.
        expected: usize,
    },
    /// An input field is NaN or infinite, `dt` is negative, the rotation is zero, or a position
    /// or velocity is past [`MAX_COORDINATE`](crate::MAX_COORDINATE); the field is named.
    BadInput(&'static str),
    /// A solver was asked for no feet or more than [`MAX_FEET`].
    SolverFeet {
        /// Feet asked for.
        found: usize,
    },
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Config(e) => e.fmt(f),
            Self::Blend(e) => e.fmt(f),
            Self::FootCount {
                clip,
                found,
                expected,
            } => {
                write!(
                    f,
                    "clip {clip} has {found} feet but {expected} legs were given"
                )
            }
            Self::LegCount { found, expected } => {
                write!(f, "{found} legs given, the solver has {expected} feet")
            }
            Self::TimesCount { found, expected } => {
                write!(f, "{found} clip times given, {expected} expected")
            }
            Self::BadInput(field) => {
                write!(
                    f,
                    "frame input `{field}` is NaN, infinite or out of range (a negative dt, a zero \
                     rotation, a coordinate past MAX_COORDINATE)"
                )
            }
            Self::SolverFeet { found } => {
                write!(
                    f,
                    "a solver drives 1 to {MAX_FEET} feet, {found} were asked for"
                )
            }
        }
    }
}

impl core::error::Error for SolveError {}

impl From<ConfigError> for SolveError {
    fn from(e: ConfigError) -> Self {
        Self::Config(e)
    }
}
impl From<BlendError> for SolveError {
    fn from(e: BlendError) -> Self {
        Self::Blend(e)
    }
}

/// Every step of the last prediction of one foot, for drawing and for tests: read through
/// [`FootIk::debug`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct FootDebug {
    /// Raw landing ankle of the last prediction, world space.
    pub raw_landing: Option<Vec3>,
    /// The landing sweeps and hits.
    pub landing: LandingTrace,
    /// Transition points and the filtered hull.
    pub profile: SwingProfile,
    /// The planned swing, when the prediction was accepted.
    pub plan: Option<SwingPlan>,
    /// Why the last prediction was rejected, if it was.
    pub rejection: Option<Rejection>,
    /// Predicted seconds from the last lift-off to landing.
    pub predicted_duration: f32,
    /// Lift-offs seen so far.
    pub lifts: u32,
    /// Swings planned again mid-air so far (the blend changed under them).
    pub replans: u32,
}

/// One frame's result.
// Laid out for a crowd, whose frames write every output to memory that is not in cache: the
// small per-foot fields first, then the three target records, each with a biped's part first.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
#[non_exhaustive]
pub struct FrameOutput {
    /// Weight of prediction in the final targets, per foot.
    pub predict_alpha: [f32; MAX_FEET],
    /// Each foot's swing progress in `[0, 1]` (0 in stance; the first `foot_count` entries).
    pub swing_progress: [f32; MAX_FEET],
    /// Weight of prediction in the pelvis.
    pub pelvis_alpha: f32,
    /// Whether each foot is in its swing this frame (the first `foot_count` entries).
    pub in_swing: [bool; MAX_FEET],
    /// Whether the reactive baseline traced the terrain this frame.
    pub reactive_ran: bool,
    /// The final targets: reactive and predictive blended.
    pub targets: IkTargets,
    /// The predictive targets alone.
    pub predictive: IkTargets,
    /// The reactive targets alone (when reactive IK did not run this frame, the pose it follows).
    pub reactive: IkTargets,
}

impl FrameOutput {
    /// Whether foot `foot` lifted off this frame (its swing began: in the swing, no progress
    /// yet), the frame its prediction was made. `false` for a foot past the solver's count.
    #[must_use]
    pub fn lifted_off(&self, foot: usize) -> bool {
        foot < MAX_FEET && self.in_swing[foot] && self.swing_progress[foot] == 0.0
    }
}

// 48 bytes, the quaternion first (a biped's two feet in 96 bytes, not two 64-byte records).
#[derive(Clone, Copy, Debug)]
#[repr(C)]
struct FootState {
    /// `ground_tilt(ground_normal)`, kept so a planted frame computes no tilt.
    tilt: Quat,
    ground_normal: Vec3,
    /// Ground (sole) height under the planted foot, world space.
    ground: f32,
    /// Real seconds to landing at lift-off (or at the last re-plan).
    lift_remaining: f32,
    /// Real seconds since lift-off (or the last re-plan).
    swing_clock: f32,
    /// The blend's run weight when the swing was planned.
    plan_run_weight: f32,
    /// After a re-plan: where the last plan put the ankle beyond the new one (never below it),
    /// and its tilt relative to the new one's, eased out over the next `REPLAN_EASE` seconds
    /// (`replan_left` of them left).
    replan_offset: Vec3,
    replan_tilt: Quat,
    replan_left: f32,
    reject_alpha: f32,
    progress: f32,
    in_swing: bool,
    /// Whether prediction holds for this foot (false after a rejection, until a landing is found).
    valid: bool,
}

impl Default for FootState {
    fn default() -> Self {
        Self {
            in_swing: false,
            lift_remaining: 0.0,
            swing_clock: 0.0,
            plan_run_weight: 0.0,
            replan_offset: Vec3::ZERO,
            replan_tilt: Quat::IDENTITY,
            replan_left: 0.0,
            ground: 0.0,
            ground_normal: Vec3::Y,
            tilt: Quat::IDENTITY,
            valid: false,
            reject_alpha: 0.0,
            progress: 0.0,
        }
    }
}

/// The pelvis plan, in world heights: `level` is where the pelvis offset puts the hips'
/// reference (root height plus offset), eased from `from` to `to` over the driving swing. Held in
/// world space so the pelvis does not inherit the root's own vertical motion or a wrong guess of
/// it; the offset is `level − root height` each frame.
#[derive(Clone, Copy, Debug, Default)]
struct PelvisPlan {
    level: Option<f32>,
    from: f32,
    to: f32,
    driver: Option<usize>,
}

/// Ground steeper than this (from horizontal) counts as a slope for the running blend.
const SLOPE_COS: f32 = 0.990_268; // cos 8°

/// Largest ground tilt the predictor gives a foot, radians.
const MAX_TILT: f32 = 0.6;

/// Clearance kept above the filtered path in the middle of a swing, metres.
const SWING_CLEARANCE: f32 = 0.02;

/// A swing is planned again when the blend's time to landing strays from the plan's by more
/// than this share of the planned swing (a clip's speed, a gait or an idle weight changed)...
const REPLAN_DRIFT: f32 = 0.15;
/// ...and by at least this many seconds (a blend that only rounds differently stays planned)...
const REPLAN_DRIFT_MIN: f32 = 0.02;
/// ...or when the run weight moved this far from the plan's (the same timing, another stride).
const REPLAN_RUN_WEIGHT: f32 = 0.25;
/// No re-plan with less than this many seconds of the swing left: too late to reach a new
/// landing smoothly.
const REPLAN_MIN_LEFT: f32 = 0.06;
/// Seconds over which a re-planned swing eases from the last plan's pose to its own.
const REPLAN_EASE: f32 = 0.1;

/// Predictive foot IK for one character, blended with the reactive baseline (SPEC §4, §5).
///
/// Call [`update`](Self::update) once per frame. It allocates nothing, and it queries the terrain
/// only at lift-offs (a landing sweep and one profile) unless reactive IK is blended in.
#[derive(Clone, Debug)]
#[repr(C)]
pub struct FootIk {
    // What every frame touches comes first, together (a crowd walks through thousands of
    // solvers a frame, none of them in cache; every line touched is a miss): flags, weights and
    // feet, then the output (written every frame). Then the plans (read only by a swinging
    // foot), the reactive state (only while reactive IK has weight), its configuration, and the
    // debug record on the heap.
    count: usize,
    initialized: bool,
    /// Whether `reactive` is behind: it last ran before the output's predictive targets, which
    /// it is brought to before it runs again (so a hand-over starts where the feet are).
    reactive_behind: bool,
    was_running: Option<bool>,
    idle_alpha: f32,
    transition_alpha: f32,
    slope_alpha: f32,
    transition_timer: f32,
    pelvis: PelvisPlan,
    /// Per-foot `foot_height_modify`, when the feet differ (a quadruped's paws and hocks).
    foot_heights: Option<[f32; MAX_FEET]>,
    queries: u64,
    feet: [FootState; MAX_FEET],
    /// Written every frame, read by the caller.
    output: FrameOutput,
    /// The swing being flown, per foot (read only in a swing).
    plans: [Option<SwingPlan>; MAX_FEET],
    reactive: ReactiveFootIk,
    reactive_config: ReactiveConfig,
    /// The prediction steps of every foot: written at lift-offs and landings only, so kept on
    /// the heap, out of the way (5.6 KB; inline, it made each solver 8.6 KB instead of 2.8 KB,
    /// and a crowd's frame slower).
    debug: Box<[FootDebug; MAX_FEET]>,
}

impl FootIk {
    /// A solver for a character with `foot_count` feet, 1 to [`MAX_FEET`]. Its one
    /// allocation, the debug record, is made here (and by `clone`), never by a frame.
    ///
    /// ```
    /// use predict_core::predict::{FootIk, SolveError};
    /// assert_eq!(FootIk::new(2)?.foot_count(), 2);
    /// assert!(matches!(FootIk::new(5), Err(SolveError::SolverFeet { found: 5 })));
    /// # Ok::<(), SolveError>(())
    /// ```
    ///
    /// # Errors
    /// [`SolveError::SolverFeet`] for no feet or more than [`MAX_FEET`].
    pub fn new(foot_count: usize) -> Result<Self, SolveError> {
        if !(1..=MAX_FEET).contains(&foot_count) {
            return Err(SolveError::SolverFeet { found: foot_count });
        }
        let count = foot_count;
        Ok(Self {
            feet: [FootState::default(); MAX_FEET],
            plans: [None; MAX_FEET],
            count,
            reactive: ReactiveFootIk::new(count),
            reactive_config: ReactiveConfig::default(),
            pelvis: PelvisPlan::default(),
            idle_alpha: 1.0,
            transition_alpha: 1.0,
            slope_alpha: 1.0,
            transition_timer: 0.0,
            was_running: None,
            initialized: false,
            reactive_behind: false,
            queries: 0,
            foot_heights: None,
            output: FrameOutput {
                targets: IkTargets::new(count),
                predictive: IkTargets::new(count),
                reactive: IkTargets::new(count),
                predict_alpha: [0.0; MAX_FEET],
                pelvis_alpha: 0.0,
                reactive_ran: false,
                in_swing: [false; MAX_FEET],
                swing_progress: [0.0; MAX_FEET],
            },
            debug: Box::new([FootDebug::default(); MAX_FEET]),
        })
    }

    /// Number of feet the solver drives.
    #[must_use]
    pub fn foot_count(&self) -> usize {
        self.count
    }

    /// Gives each foot its own ankle height above the sole, overriding the configuration's
    /// `foot_height_modify` foot by foot: a quadruped's front paws and hind hocks stand at
    /// different heights. Prediction and the reactive baseline both use them.
    ///
    /// ```
    /// use predict_core::predict::FootIk;
    /// let ik = FootIk::new(4)?.with_foot_heights(&[0.15, 0.15, 0.06, 0.06])?;
    /// assert_eq!(ik.foot_height(2, &Default::default()), 0.06);
    /// // One height per foot, finite and not negative.
    /// assert!(FootIk::new(2)?.with_foot_heights(&[0.1]).is_err());
    /// assert!(FootIk::new(2)?.with_foot_heights(&[0.1, f32::NAN]).is_err());
    /// # Ok::<(), predict_core::predict::SolveError>(())
    /// ```
    ///
    /// # Errors
    /// [`SolveError::BadInput`] (`"foot_heights"`) unless there is one finite, non-negative
    /// height per foot.
    pub fn with_foot_heights(mut self, heights: &[f32]) -> Result<Self, SolveError> {
        if heights.len() != self.count || !heights.iter().all(|h| h.is_finite() && *h >= 0.0) {
            return Err(SolveError::BadInput("foot_heights"));
        }
        let mut all = [0.0; MAX_FEET];
        all[..self.count].copy_from_slice(heights);
        self.foot_heights = Some(all);
        Ok(self)
    }

    /// Foot `f`'s ankle height above its sole: its own (see
    /// [`with_foot_heights`](Self::with_foot_heights)) or `config.foot_height_modify`.
    #[must_use]
    pub fn foot_height(&self, f: usize, config: &PredictConfig) -> f32 {
        match self.foot_heights {
            Some(h) if f < self.count => h[f],
            _ => config.foot_height_modify,
        }
    }

    /// The configuration as foot `f` sees it (its own `foot_height_modify`).
    fn foot_config(&self, f: usize, config: &PredictConfig) -> PredictConfig {
        PredictConfig {
            foot_height_modify: self.foot_height(f, config),
            ..*config
        }
    }

    /// Replaces the reactive baseline's constants (ALS's by default).
    #[must_use]
    pub fn with_reactive_config(mut self, config: ReactiveConfig) -> Self {
        self.reactive_config = config;
        self
    }

    /// Hints the processor to start loading the part of this solver's state a frame reads into
    /// its caches, and returns at once: nothing changes. (Not the debug record, nor the reactive
    /// baseline's state, read only while reactive IK has weight.)
    ///
    /// A crowd's solvers are seldom in cache when their frame comes, and each
    /// [`update`](Self::update) would wait on their state's lines. Updating them in turn, call
    /// this a few solvers ahead (two to four: far enough for the loads to arrive, near enough for
    /// them to stay) so that each update finds its state loaded. For one character it is of no
    /// use. On targets without a prefetch instruction (other than x86 with SSE) it does nothing.
    ///
    /// [`CrowdUpdate`](super::CrowdUpdate) does this for every solver of a crowd; this hook (with
    /// the `internals` feature, not covered by semver) is for measuring it.
    ///
    /// ```
    /// # use predict_core::predict::FootIk;
    /// let mut crowd: Vec<FootIk> = (0..100).map(|_| FootIk::new(2).unwrap()).collect();
    /// for i in 0..crowd.len() {
    ///     if let Some(ahead) = crowd.get(i + 3) {
    ///         ahead.prefetch();
    ///     }
    ///     // crowd[i].update(&input, &terrain, &config)?;
    /// }
    /// ```
    #[cfg(feature = "internals")]
    #[inline]
    pub fn prefetch(&self) {
        self.prefetch_state();
    }

    /// [`CrowdUpdate`](super::CrowdUpdate)'s hint of this solver's state into cache (what the
    /// `internals` feature's `prefetch` does).
    #[inline]
    pub(crate) fn prefetch_state(&self) {
        // The header, the feet, the output and a biped's two plans (the first two thirds of the
        // solver); a quadruped's other two plans beside them.
        const BIPED: usize =
            core::mem::offset_of!(FootIk, plans) + 2 * core::mem::size_of::<Option<SwingPlan>>();
        crate::cache::prefetch_ptr(core::ptr::from_ref(self).cast::<[u8; BIPED]>());
        if self.count > 2 {
            crate::cache::prefetch_ptr(self.plans[2..].as_ptr().cast::<[Option<SwingPlan>; 2]>());
        }
    }

    /// Hints the debug records of `feet` (bit `f` for foot `f`) into cache (what their
    /// lift-offs write), as `prefetch_state` does the state.
    #[inline]
    pub(crate) fn prefetch_debug(&self, feet: u8) {
        for (f, debug) in self.debug.iter().enumerate() {
            if feet & (1 << f) != 0 {
                crate::cache::prefetch(debug);
            }
        }
    }

    /// Terrain queries made by the predictor so far (sweeps and profiles; reactive traces are
    /// counted by [`reactive_traces`](Self::reactive_traces)).
    #[must_use]
    pub fn prediction_queries(&self) -> u64 {
        self.queries
    }

    /// Terrain traces made by the reactive baseline inside this solver so far.
    #[must_use]
    pub fn reactive_traces(&self) -> u64 {
        self.reactive.trace_count()
    }

    /// The planned pelvis while a swing drives it: `(from, to)`, the world heights of the hips'
    /// reference (root height plus pelvis offset) at that swing's lift-off and at its landing.
    /// `None` between swings and before the first prediction.
    #[must_use]
    pub fn pelvis_plan(&self) -> Option<(f32, f32)> {
        self.pelvis
            .driver
            .map(|_| (self.pelvis.from, self.pelvis.to))
    }

    /// The last frame's output.
    #[must_use]
    pub fn output(&self) -> &FrameOutput {
        &self.output
    }

    /// The record of every foot's last prediction (one per foot): the raw landing, the landing
    /// sweeps, the transition points and hull, the plan or why it was rejected.
    #[must_use]
    pub fn debug(&self) -> &[FootDebug] {
        &self.debug[..self.count]
    }

    /// Starts loading the cache lines a frame uses (the feet, the output's records, the
    /// swinging feet's plans and hull points), back to back, before the validation and un-mixing
    /// that come first: in a crowd the solver is not in cache, and touched only where each field
    /// is needed, every miss would wait on the one before.
    #[inline(always)]
    fn warm(&self) {
        let n = self.count.min(MAX_FEET);
        let mut s = self.idle_alpha;
        for foot in &self.feet[..n] {
            s += foot.progress;
        }
        let o = &self.output;
        s += o.pelvis_alpha;
        for t in [&o.targets, &o.predictive, &o.reactive] {
            s += t.pelvis_offset.x;
            for f in t.feet() {
                s += f.tilt.x;
            }
        }
        for plan in self.plans[..n].iter().flatten() {
            s += plan.start_tilt.x + plan.spacing + plan.hull.warm();
        }
        core::hint::black_box(s);
    }

    /// Solves one frame.
    ///
    /// # Errors
    /// [`SolveError`] for an invalid configuration, invalid weights or lengths, mismatched foot
    /// or time counts, or a non-finite input. The solver's state is unchanged then.
    pub fn update<T: Terrain + ?Sized>(
        &mut self,
        input: &FrameInput<'_>,
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<&FrameOutput, SolveError> {
        self.solve::<T, false, false>(input, terrain, config)?;
        Ok(&self.output)
    }

    /// As [`update`](Self::update), and where the next frame's update will read the terrain:
    /// when a foot is due to lift off within the next frame (another `dt` of the blend's leading
    /// clip; none on a first frame or with `dt` 0), a box around its path from the planted
    /// foot box to about where it lands (one stride on at the root's velocity; the foot box's
    /// bounds and 4 cm about it, the landing's reach below and the transition boxes' above). A
    /// crowd hands it to `Terrain::prefetch_step` a
    /// few characters before that update ([`CrowdUpdate`](crate::predict::CrowdUpdate) does),
    /// so that the lift-off finds its terrain in cache, and hands the walk to the update
    /// (`Walked`), whose searches inside it then read the leaves it
    /// met. A hint only: turning, a blend or a changing `dt` can move the lift-off out of it,
    /// which costs nothing but the wasted loads (the searches outside it walk the tree). The
    /// same frame as `update` otherwise (the same output, bit for bit).
    ///
    /// # Errors
    /// As [`update`](Self::update).
    #[cfg(feature = "internals")]
    pub fn update_hinted<T: Terrain + ?Sized>(
        &mut self,
        input: &FrameInput<'_>,
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<(&FrameOutput, Option<TerrainBox>), SolveError> {
        let hint = self.solve::<T, true, false>(input, terrain, config)?;
        Ok((&self.output, hint.map(|h| h.region)))
    }

    /// [`update_hinted`](Self::update_hinted) with `config` already validated (a crowd's one
    /// configuration, checked once a frame).
    pub(crate) fn update_hinted_checked<T: Terrain + ?Sized>(
        &mut self,
        input: &FrameInput<'_>,
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<Option<LiftHint>, SolveError> {
        self.solve::<T, true, true>(input, terrain, config)
    }

    /// The frame of [`update`](Self::update); with `HINT`, the hint of
    /// [`update_hinted`](Self::update_hinted) too; with `CHECKED`, `config` known valid.
    #[inline]
    fn solve<T: Terrain + ?Sized, const HINT: bool, const CHECKED: bool>(
        &mut self,
        input: &FrameInput<'_>,
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<Option<LiftHint>, SolveError> {
        // One clip (no blend) is the common frame: made with the clip count a constant, its
        // per-clip loops are one step each. The same arithmetic either way.
        if input.clips.len() == 1 {
            self.solve_clips::<T, HINT, CHECKED, true>(input, terrain, config)
        } else {
            self.solve_clips::<T, HINT, CHECKED, false>(input, terrain, config)
        }
    }

    /// [`solve`](Self::solve); with `ONE`, `input` has one clip.
    fn solve_clips<T: Terrain + ?Sized, const HINT: bool, const CHECKED: bool, const ONE: bool>(
        &mut self,
        input: &FrameInput<'_>,
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<Option<LiftHint>, SolveError> {
        let clips: &[&Clip] = if ONE { &input.clips[..1] } else { input.clips };
        self.warm();
        if !CHECKED {
            config.validate()?;
        }
        validate_input(input)?;
        let n = self.count;
        if input.legs.len() != n {
            return Err(SolveError::LegCount {
                found: input.legs.len(),
                expected: n,
            });
        }
        if clips.len() > MAX_BLEND_CLIPS {
            return Err(BlendError::TooManyClips(clips.len()).into());
        }
        let mut lengths = [0.0f32; MAX_BLEND_CLIPS];
        for (i, c) in clips.iter().enumerate() {
            // The curves' and the phases' feet (the same in a validated clip).
            let found = c.foot_count().max(c.phases.foot_count());
            if c.foot_count() != n || c.phases.foot_count() != n {
                return Err(SolveError::FootCount {
                    clip: i,
                    found,
                    expected: n,
                });
            }
            lengths[i] = c.length();
        }
        let group = SyncGroup::new(&lengths[..clips.len()], input.weights)?;
        // A constant with one clip.
        let clip_count = if ONE { 1 } else { group.len() };
        // Each clip's time (each foot's remaining swing in every clip's own time follows, foot
        // by foot).
        // The clips' own speeds when they are not kept in step.
        let speeds: Option<&[f32]> = match input.times {
            ClipTimes::Unsynced { times, speeds } => {
                if speeds.len() != times.len() {
                    return Err(SolveError::TimesCount {
                        found: speeds.len(),
                        expected: times.len(),
                    });
                }
                Some(speeds)
            }
            _ => None,
        };
        let times: PerClip = match input.times {
            ClipTimes::PerClip(t) | ClipTimes::Unsynced { times: t, .. } => {
                if t.len() != clip_count {
                    return Err(SolveError::TimesCount {
                        found: t.len(),
                        expected: clip_count,
                    });
                }
                let mut wrapped = [0.0f32; MAX_BLEND_CLIPS];
                for (i, c) in clips.iter().enumerate() {
                    wrapped[i] = c.phases.wrap_time(t[i]);
                }
                group.per_clip(&wrapped[..clip_count])
            }
            ClipTimes::Blended {
                current_anim_time,
                up_to_down,
            } => {
                if up_to_down.len() != n {
                    return Err(SolveError::TimesCount {
                        found: up_to_down.len(),
                        expected: n,
                    });
                }
                group.unmix(current_anim_time)
            }
        };
        let root = input.root_position;
        let rot = input.root_rotation.normalize();
        let mut raw = [Vec3::ZERO; MAX_FEET];
        for (f, r) in raw.iter_mut().enumerate().take(n) {
            *r = root + rot * input.legs[f].ankle;
        }
        // Nothing fails past this point: a refused terrain query is a rejected prediction or a
        // reactive trace that met nothing, so an error leaves the solver as it was.

        if !self.initialized {
            self.initialize(input, &raw, terrain, config)?;
        }

        // Lift-offs, landings and swing progress.
        #[allow(clippy::needless_range_loop)] // indexes per-foot arrays and `self` together
        for f in 0..n {
            // Real seconds to landing: followers play at the leader's progress, so a clip's own
            // remaining time r_i lasts r_i·T_L/T_i; averaged over the clips in a swing.
            // (Each clip's remaining swing, made into a `PerClip` only for a lift-off.)
            let mut own = [0.0f32; MAX_BLEND_CLIPS];
            let unmixed;
            let remaining: &[f32] = match input.times {
                ClipTimes::PerClip(_) | ClipTimes::Unsynced { .. } => {
                    for (i, c) in clips.iter().enumerate() {
                        own[i] = c.phases.remaining_swing(f, times[i]);
                    }
                    &own[..clip_count]
                }
                ClipTimes::Blended { up_to_down, .. } => {
                    // No swing has more time left than the blended cycle, nor less than none:
                    // a value past either is read as the end it passed.
                    let left = up_to_down[f].max(0.0).min(group.blended_length());
                    unmixed = group.unmix(left);
                    &unmixed
                }
            };
            let (r_leader, mixed) = swing_timing(&group, remaining, speeds);
            let swinging = mixed > 1e-6 && r_leader > 0.0;
            let was = self.feet[f].in_swing;
            if swinging && !was {
                let config = &self.foot_config(f, config);
                let remaining = group.per_clip(remaining);
                self.lift(
                    f, input, &group, &times, &remaining, speeds, &raw, terrain, config, None,
                );
            } else if swinging && was {
                let foot = &mut self.feet[f];
                foot.swing_clock += input.dt;
                foot.replan_left = (foot.replan_left - input.dt).max(0.0);
                if let Some(plan) = &self.plans[f]
                    && needs_replan(foot, r_leader, input.run_weight)
                {
                    // From where the foot is shown: the ground and tilt the plan has eased to,
                    // and the pose it gives this frame (eased out into the new plan's).
                    let u = foot.progress;
                    let from = SwingStart {
                        sole: plan.start_sole + (plan.end_sole - plan.start_sole) * smootherstep(u),
                        tilt: plan.tilt_at(u),
                    };
                    let fh = self.foot_height(f, config);
                    let toe = root + rot * input.legs[f].toe;
                    let shown = plan.pose_at(raw[f], toe, root.y, u, fh);
                    let config = &self.foot_config(f, config);
                    let remaining = group.per_clip(remaining);
                    self.lift(
                        f,
                        input,
                        &group,
                        &times,
                        &remaining,
                        speeds,
                        &raw,
                        terrain,
                        config,
                        Some(from),
                    );
                    let foot = &mut self.feet[f];
                    if let Some(plan) = &self.plans[f] {
                        let (ankle, tilt) = plan.pose_at(raw[f], toe, root.y, 0.0, fh);
                        // Down eased (the new plan's ground is safe to come down to), up at once
                        // (the new plan lifts the foot over ground the last did not see).
                        let d = shown.0 - ankle;
                        foot.replan_offset = Vec3::new(d.x, d.y.max(0.0), d.z);
                        foot.replan_tilt = shown.1 * tilt.inverse();
                        foot.replan_left = REPLAN_EASE;
                    }
                }
            } else if !swinging && was {
                let config = &self.foot_config(f, config);
                self.land(f, input, &raw, terrain, config);
            }
            let foot = &mut self.feet[f];
            foot.in_swing = swinging;
            foot.progress = if swinging && foot.lift_remaining > 0.0 {
                (1.0 - r_leader / foot.lift_remaining).clamp(0.0, 1.0)
            } else {
                0.0
            };
            self.output.in_swing[f] = swinging;
            self.output.swing_progress[f] = foot.progress;
        }
        let hint = if HINT {
            self.next_lift_region(input, &group, &times, &raw, config)
        } else {
            None
        };

        // Predictive targets.
        let mut predictive = IkTargets::new(n);
        for (f, t) in predictive.feet_mut().iter_mut().enumerate() {
            let fh = self.foot_height(f, config);
            let foot = &self.feet[f];
            // A planted foot's plan is not read (nor its cache line brought in).
            let plan = if foot.in_swing {
                self.plans[f].as_ref()
            } else {
                None
            };
            let (ankle, tilt) = match plan {
                Some(plan) => {
                    let toe = root + rot * input.legs[f].toe;
                    let (ankle, tilt) = plan.pose_at(raw[f], toe, root.y, foot.progress, fh);
                    if foot.replan_left > 0.0 {
                        // Still easing out of the last plan's pose.
                        let w = smootherstep(foot.replan_left / REPLAN_EASE);
                        (
                            ankle + foot.replan_offset * w,
                            Quat::IDENTITY.slerp(foot.replan_tilt, w) * tilt,
                        )
                    } else {
                        (ankle, tilt)
                    }
                }
                _ => (
                    raw[f]
                        + Vec3::Y * (foot.ground - root.y)
                        + (foot.tilt * Vec3::Y - Vec3::Y) * fh,
                    foot.tilt,
                ),
            };
            t.ankle_world = ankle;
            t.offset_world = ankle - raw[f];
            t.tilt = tilt;
        }
        if let Some(d) = self.pelvis.driver {
            let u = self.feet[d].progress;
            self.pelvis.level =
                Some(self.pelvis.from + (self.pelvis.to - self.pelvis.from) * smootherstep(u));
            if !self.feet[d].in_swing {
                self.pelvis.level = Some(self.pelvis.to);
                self.pelvis.driver = None;
            }
        }
        let level = *self.pelvis.level.get_or_insert(root.y);
        predictive.pelvis_offset = Vec3::Y * (level - root.y);

        // Blend weights (SPEC §5), all frame-rate independent.
        let dt = input.dt;
        self.idle_alpha = settle(
            approach(
                self.idle_alpha,
                f32::from(input.moving),
                config.idle_move_interp_speed,
                dt,
            ),
            f32::from(input.moving),
        );
        // A walk↔run switch hands over to reactive IK for `max_trans_time` where a swing's
        // prediction could not follow it: a swing planned under the other gait, too late in
        // its swing to be planned again (the others were, above).
        let running = input.run_weight >= 0.5;
        if self.was_running.is_some_and(|w| w != running)
            && (0..n).any(|f| {
                let foot = &self.feet[f];
                foot.in_swing
                    && self.plans[f].is_some()
                    && (input.run_weight - foot.plan_run_weight).abs() > REPLAN_RUN_WEIGHT
            })
        {
            self.transition_timer = config.max_trans_time;
        }
        self.was_running = Some(running);
        self.transition_timer = (self.transition_timer - dt).max(0.0);
        let trans_target = if self.transition_timer > 0.0 {
            0.0
        } else {
            1.0
        };
        self.transition_alpha = settle(
            approach(
                self.transition_alpha,
                trans_target,
                config.transition_interp_speed,
                dt,
            ),
            trans_target,
        );
        let on_slope = self.feet[..n]
            .iter()
            .any(|f| !f.in_swing && f.ground_normal.y < SLOPE_COS);
        let slope_target = if running && on_slope { 0.0 } else { 1.0 };
        self.slope_alpha = settle(
            approach(self.slope_alpha, slope_target, config.feet_interp_speed, dt),
            slope_target,
        );
        let global = if config.is_apply_predict_ik {
            self.idle_alpha * self.transition_alpha * self.slope_alpha
        } else {
            0.0
        };
        let mut alphas = [0.0f32; MAX_FEET];
        let mut pelvis_alpha = global;
        #[allow(clippy::needless_range_loop)] // indexes per-foot arrays and `self` together
        for f in 0..n {
            let target = if self.feet[f].valid { 1.0 } else { 0.0 };
            let foot = &mut self.feet[f];
            foot.reject_alpha = settle(
                approach(foot.reject_alpha, target, config.feet_interp_speed, dt),
                target,
            );
            alphas[f] = global * foot.reject_alpha;
            pelvis_alpha = pelvis_alpha.min(global * foot.reject_alpha);
        }

        // Reactive IK only runs while it has weight; otherwise it follows the predictive pose so a
        // later hand-over starts where the feet are.
        let need_reactive = alphas[..n].iter().any(|&a| a < 1.0) || pelvis_alpha < 1.0;
        if !need_reactive {
            // What following the predictive targets gives, without writing the reactive state
            // every frame: it catches up only when it runs again. Wholly predictive, the final
            // targets are that same record (each ankle the animated one plus the offset).
            self.reactive_behind = true;
            let out = &mut self.output;
            out.predictive.assign(&predictive);
            for (t, &ankle) in predictive.feet_mut().iter_mut().zip(&raw[..n]) {
                t.ankle_world = ankle + t.offset_world;
            }
            out.reactive.assign(&predictive);
            out.targets.assign(&predictive);
            out.predict_alpha = alphas;
            out.pelvis_alpha = pelvis_alpha;
            out.reactive_ran = false;
            return Ok(hint);
        }
        if self.reactive_behind {
            // The last frame's predictive targets: where the feet were shown.
            self.reactive.follow(&self.output.predictive);
        }
        let mut heights = [0.0f32; MAX_FEET];
        for (f, h) in heights.iter_mut().enumerate().take(n) {
            *h = self.foot_height(f, config);
        }
        let reactive = self.reactive.update_or_miss(
            dt,
            root.y,
            &raw[..n],
            &heights[..n],
            terrain,
            &self.reactive_config,
        );
        self.reactive_behind = false;
        let mut targets = IkTargets::new(n);
        for (f, t) in targets.feet_mut().iter_mut().enumerate() {
            let (p, r) = (predictive.feet()[f], reactive.feet()[f]);
            let a = alphas[f];
            // Wholly one side (the common case) takes it as it is: no blend to round.
            let from = if a >= 1.0 {
                p
            } else if a <= 0.0 {
                r
            } else {
                FootTarget {
                    offset_world: r.offset_world.lerp(p.offset_world, a),
                    tilt: r.tilt.slerp(p.tilt, a),
                    ..p
                }
            };
            t.offset_world = from.offset_world;
            t.ankle_world = raw[f] + t.offset_world;
            t.tilt = from.tilt;
        }
        targets.pelvis_offset = if pelvis_alpha >= 1.0 {
            predictive.pelvis_offset
        } else {
            reactive
                .pelvis_offset
                .lerp(predictive.pelvis_offset, pelvis_alpha)
        };

        let out = &mut self.output;
        out.targets.assign(&targets);
        out.predictive.assign(&predictive);
        out.reactive.assign(&reactive);
        out.predict_alpha = alphas;
        out.pelvis_alpha = pelvis_alpha;
        out.reactive_ran = true;
        Ok(hint)
    }

    /// [`update_hinted`](Self::update_hinted)'s box: the union over the planted feet that the
    /// leading clip swings another `dt` on.
    fn next_lift_region(
        &self,
        input: &FrameInput<'_>,
        group: &SyncGroup,
        times: &PerClip,
        raw: &[Vec3; MAX_FEET],
        config: &PredictConfig,
    ) -> Option<LiftHint> {
        if input.dt <= 0.0 {
            return None;
        }
        let leader = group.leader();
        let phases = &input.clips.get(leader)?.phases;
        // The leader's own time over the next frame.
        let step = match input.times {
            ClipTimes::Unsynced { speeds, .. } => input.dt * speeds.get(leader).copied()?,
            _ => input.dt,
        };
        // Most frames no foot is due: the box's set-up only for those that are.
        let mut lifting = 0u8;
        for (f, foot) in self.feet[..self.count].iter().enumerate() {
            if !foot.in_swing && phases.lifts_within(f, times[leader], step) {
                lifting |= 1 << f;
            }
        }
        if lifting == 0 {
            return None;
        }
        self.lift_region(input, phases, lifting, raw, config)
    }

    /// [`next_lift_region`](Self::next_lift_region)'s box for the feet of `lifting` (bit `f`
    /// for foot `f`).
    #[inline(never)]
    fn lift_region(
        &self,
        input: &FrameInput<'_>,
        phases: &crate::phase::PhaseCurves,
        lifting: u8,
        raw: &[Vec3; MAX_FEET],
        config: &PredictConfig,
    ) -> Option<LiftHint> {
        let velocity = Vec3::new(input.root_velocity.x, 0.0, input.root_velocity.z);
        let half = super::landing::foot_box_half_extents(config);
        // The lift-off's searches, so that a walk of this box covers them: its transition
        // boxes and its landing's gather lie along the path between foot-box centres (midway
        // from ankle to toe), each box's bounds about it, a few centimetres more for the guess
        // of the landing; below, the landing gather's reach (its sweep's start `vth` above the
        // sole, four `vth` down), above, the sweep's start or the transition boxes' top.
        let vth = config.vertical_trace_height;
        let (down, up) = (
            3.0 * vth + config.foot_height_modify + 0.1,
            vth.max(config.transition_height_threshold + 0.02) + 2.0 * half.y + 0.1,
        );
        let mut region: Option<LiftHint> = None;
        #[allow(clippy::needless_range_loop)] // indexes `raw` and the input's legs together
        for f in 0..self.count.min(MAX_FEET) {
            if lifting & (1 << f) == 0 {
                continue;
            }
            // In a steady gait a foot lands one stride on from where it lifted: the root's
            // travel over the cycle, shared among the foot's swings.
            let swings = phases.swings(f).len().max(1) as f32;
            let toe = input.root_position + input.root_rotation * input.legs[f].toe;
            let start = (raw[f] + toe) * 0.5;
            let end = start + velocity * (phases.length() / swings);
            // The foot box's bounds at the foot's yaw (its length along the foot).
            let along = glam::Vec2::new(toe.x - raw[f].x, toe.z - raw[f].z)
                .try_normalize()
                .unwrap_or(glam::Vec2::Y)
                .abs();
            let reach = glam::Vec2::new(
                along.y * half.x + along.x * half.z,
                along.x * half.x + along.y * half.z,
            ) + 0.04;
            let lo = start.min(end) - Vec3::new(reach.x, down, reach.y);
            let hi = start.max(end) + Vec3::new(reach.x, up, reach.y);
            region = Some(region.map_or(
                LiftHint {
                    region: (lo, hi),
                    feet: 1 << f,
                },
                |LiftHint {
                     region: (a, b),
                     feet,
                 }| LiftHint {
                    region: (a.min(lo), b.max(hi)),
                    feet: feet | 1 << f,
                },
            ));
        }
        region
    }

    /// First frame: every planted foot finds its ground; feet already in a swing stay on the
    /// ground under them until their next lift-off.
    fn initialize<T: Terrain + ?Sized>(
        &mut self,
        input: &FrameInput<'_>,
        raw: &[Vec3; MAX_FEET],
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<(), SolveError> {
        let root = input.root_position;
        #[allow(clippy::needless_range_loop)] // indexes per-foot arrays and `self` together
        for f in 0..self.count {
            let toe = root + input.root_rotation * input.legs[f].toe;
            let config = &self.foot_config(f, config);
            // The animated foot may be mid-swing: look for ground under it at root height.
            let ankle = Vec3::new(raw[f].x, root.y + config.foot_height_modify, raw[f].z);
            let found = self.stance_ground(ankle, toe, terrain, config, f);
            let foot = &mut self.feet[f];
            foot.in_swing = false;
            match found {
                Some(l) => {
                    foot.ground = l.sole_height;
                    foot.ground_normal = l.normal;
                    foot.tilt = ground_tilt(l.normal, MAX_TILT);
                    foot.valid = true;
                    foot.reject_alpha = 1.0;
                }
                None => {
                    foot.ground = root.y;
                    foot.valid = false;
                    foot.reject_alpha = 0.0;
                }
            }
        }
        self.idle_alpha = f32::from(input.moving);
        self.was_running = Some(input.run_weight >= 0.5);
        self.initialized = true;
        Ok(())
    }

    fn stance_ground<T: Terrain + ?Sized>(
        &mut self,
        ankle: Vec3,
        toe: Vec3,
        terrain: &T,
        config: &PredictConfig,
        foot: usize,
    ) -> Option<Landing> {
        let yaw = foot_yaw(ankle, toe, 0.0);
        self.queries += 1;
        let mut trace = LandingTrace::default();
        let found = find_landing(
            terrain,
            &LandingQuery {
                ankle_world: ankle,
                toe_world: toe,
                yaw,
            },
            config,
            &mut trace,
        )
        .ok();
        self.debug[foot].landing = trace;
        found
    }

    #[allow(clippy::too_many_arguments)]
    fn lift<T: Terrain + ?Sized>(
        &mut self,
        f: usize,
        input: &FrameInput<'_>,
        group: &SyncGroup,
        times: &PerClip,
        remaining: &PerClip,
        speeds: Option<&[f32]>,
        raw: &[Vec3; MAX_FEET],
        terrain: &T,
        config: &PredictConfig,
        from: Option<SwingStart>,
    ) {
        let r = swing_timing(group, remaining, speeds).0;
        // Step 1: the raw landing, from each clip's own curves at its own landing time.
        let mut ankles = [Vec3::ZERO; MAX_BLEND_CLIPS];
        let mut toes = [Vec3::ZERO; MAX_BLEND_CLIPS];
        for (i, c) in input.clips.iter().enumerate() {
            if group.weights()[i] > 0.0 {
                let t = times[i] + remaining[i];
                ankles[i] = c.ankle_root_space(f, t);
                toes[i] = c.toe_root_space(f, t);
            }
        }
        let ankle_rs = group.reblend(&ankles[..group.len()]);
        let toe_rs = group.reblend(&toes[..group.len()]);
        let (root_at, rot_at) = match input.root_prediction {
            RootPrediction::Velocity => predict_root(input, r),
            RootPrediction::RootMotion => {
                let mut translation = [Vec3::ZERO; MAX_BLEND_CLIPS];
                let mut turn = 0.0;
                for (i, c) in input.clips.iter().enumerate() {
                    let w = group.weights()[i];
                    if w > 0.0 {
                        let d = c.root_motion(times[i], times[i] + remaining[i]);
                        translation[i] = d.translation;
                        turn += w * d.turn;
                    }
                }
                let rot = input.root_rotation.normalize();
                (
                    input.root_position
                        + rot * group.reblend(&translation[..group.len()])
                        + Vec3::Y * (input.root_velocity.y * r),
                    (Quat::from_rotation_y(turn) * rot).normalize(),
                )
            }
            RootPrediction::Trajectory(points) => follow_trajectory(input, points, r),
        };
        let ankle_w = root_at + rot_at * ankle_rs;
        let toe_w = root_at + rot_at * toe_rs;
        let yaw = foot_yaw(ankle_w, toe_w, 0.0);

        let (foot_ground, start_tilt) = match from {
            Some(from) => (from.sole, from.tilt),
            None => (
                self.feet[f].ground,
                ground_tilt(self.feet[f].ground_normal, MAX_TILT),
            ),
        };
        let debug = &mut self.debug[f];
        if from.is_some() {
            debug.replans += 1;
        } else {
            debug.lifts += 1;
        }
        debug.raw_landing = Some(ankle_w);
        debug.predicted_duration = r;
        debug.landing = LandingTrace::default();
        debug.rejection = None;
        self.queries += 1;
        let result = find_landing(
            terrain,
            &LandingQuery {
                ankle_world: ankle_w,
                toe_world: toe_w,
                yaw,
            },
            config,
            &mut debug.landing,
        )
        .and_then(|landing| {
            // The path runs between foot-box centres (midway from ankle to toe): from the
            // planted foot to the predicted landing.
            let toe_now = input.root_position + input.root_rotation * input.legs[f].toe;
            let start = (raw[f] + toe_now) * 0.5;
            let end = landing.ankle_target + (toe_w - ankle_w) * 0.5;
            self.queries += 1;
            let ends = SwingEnds {
                start,
                start_sole: foot_ground,
                end,
                end_sole: landing.sole_height,
                yaw,
            };
            profile_swing(terrain, &ends, config, &mut debug.profile)?;
            let end_tilt = ground_tilt(landing.normal, MAX_TILT);
            let d = end - start;
            let flat = glam::Vec2::new(d.x, d.z);
            Ok(SwingPlan {
                start,
                direction: flat.normalize_or_zero(),
                distance: flat.length(),
                start_sole: foot_ground,
                end_sole: landing.sole_height,
                // Where the plan puts the ankle at touchdown: the raw landing ankle on the
                // landing's ground (as the stance holds it), which keeps the animation's own
                // height of the ankle above its floor then (a heel still coming down).
                landing: ankle_w
                    + Vec3::Y * (landing.sole_height - root_at.y)
                    + (end_tilt * Vec3::Y - Vec3::Y) * config.foot_height_modify,
                duration: r,
                hull: debug.profile.hull,
                start_tilt,
                end_tilt,
                clearance: SWING_CLEARANCE,
                starts_in_air: from.is_some(),
                spacing: debug.profile.spacing,
                foot_half: super::landing::foot_box_half_extents(config),
            })
        });
        let foot = &mut self.feet[f];
        foot.lift_remaining = r;
        foot.swing_clock = 0.0;
        foot.plan_run_weight = input.run_weight;
        foot.replan_left = 0.0;
        match result {
            Ok(plan) => {
                SwingPlan::store(&mut debug.plan, &plan);
                self.plans[f] = Some(plan);
                foot.valid = true;
                // The pelvis: eased over this swing to the lower of the landing and the planted
                // feet, scaled by gait relative to the root's predicted height at landing (only
                // the scaled-away part depends on that guess).
                let root_land = root_at.y;
                let mut lowest = plan.end_sole;
                for (g, other) in self.feet[..self.count].iter().enumerate() {
                    if g != f {
                        // A foot still swinging lands on its planned ground.
                        let ground = match (&self.plans[g], other.in_swing) {
                            (Some(p), true) => p.end_sole,
                            _ => other.ground,
                        };
                        lowest = lowest.min(ground);
                    }
                }
                let offset = lowest - root_land;
                let gait_scale = config.max_pelvis_scale
                    + (config.min_pelvis_scale - config.max_pelvis_scale)
                        * input.run_weight.clamp(0.0, 1.0);
                let k = (offset.abs() / config.vertical_trace_height).clamp(0.0, 1.0);
                let scale = 1.0 + (gait_scale - 1.0) * k;
                self.pelvis.from = self.pelvis.level.unwrap_or(input.root_position.y);
                self.pelvis.to = root_land + offset * scale;
                self.pelvis.driver = Some(f);
            }
            Err(why) => {
                debug.plan = None;
                debug.rejection = Some(why);
                self.plans[f] = None;
                foot.valid = false;
            }
        }
    }

    fn land<T: Terrain + ?Sized>(
        &mut self,
        f: usize,
        input: &FrameInput<'_>,
        raw: &[Vec3; MAX_FEET],
        terrain: &T,
        config: &PredictConfig,
    ) {
        match self.plans[f].take() {
            Some(plan) => {
                let foot = &mut self.feet[f];
                foot.ground = plan.end_sole;
                foot.ground_normal = plan.end_tilt * Vec3::Y;
                foot.tilt = plan.end_tilt;
            }
            None => {
                // After a rejection the foot lands where reactive IK put it: find that ground so
                // prediction can take over again.
                let toe = input.root_position + input.root_rotation * input.legs[f].toe;
                let ankle = Vec3::new(
                    raw[f].x,
                    input.root_position.y + config.foot_height_modify,
                    raw[f].z,
                );
                if let Some(l) = self.stance_ground(ankle, toe, terrain, config, f) {
                    let foot = &mut self.feet[f];
                    foot.ground = l.sole_height;
                    foot.ground_normal = l.normal;
                    foot.tilt = ground_tilt(l.normal, MAX_TILT);
                    foot.valid = true;
                }
            }
        }
    }
}

/// Where a swing planned again mid-air starts: the ground and tilt its plan had eased to.
#[derive(Clone, Copy, Debug)]
struct SwingStart {
    sole: f32,
    tilt: Quat,
}

/// Whether the swing under way no longer follows its plan: the blend's time to landing
/// (`left`, real seconds) strayed from the plan's, or the run weight moved far from the
/// plan's, with time enough left to reach a new landing.
#[inline]
fn needs_replan(foot: &FootState, left: f32, run_weight: f32) -> bool {
    if left < REPLAN_MIN_LEFT {
        return false;
    }
    let expected = foot.lift_remaining - foot.swing_clock;
    let drift = (left - expected).abs();
    drift > (REPLAN_DRIFT * foot.lift_remaining).max(REPLAN_DRIFT_MIN)
        || (run_weight - foot.plan_run_weight).abs() > REPLAN_RUN_WEIGHT
}

/// Real seconds until landing from each clip's own remaining swing time (see `update`), and
/// the blend of the clips' remaining swings (the engine's mixed `UptoDown`,
/// [`SyncGroup::mix`]), in one pass over the clips. In a sync group a clip's remaining time
/// `r` lasts `r·T_leader/T`; unsynced (`speeds`), `r/speed`, and a paused clip gives none.
#[inline(always)]
fn swing_timing(group: &SyncGroup, remaining: &[f32], speeds: Option<&[f32]>) -> (f32, f32) {
    let leader_length = group.lengths()[group.leader()];
    let (mut sum, mut weight, mut mixed) = (0.0, 0.0, 0.0);
    for (i, ((&w, &len), &r)) in group
        .weights()
        .iter()
        .zip(group.lengths())
        .zip(remaining.iter())
        .enumerate()
    {
        mixed += w * r;
        let (num, den) = match speeds {
            None => (leader_length, len),
            // Slower than a millionth of its pace, a clip is paused: its swing would last past
            // what f32 holds.
            Some(s) => (1.0, if s[i] >= 1e-6 { s[i] } else { 0.0 }),
        };
        if w > 0.0 && r > 0.0 && den > 0.0 {
            sum += w * r * num / den;
            weight += w;
        }
    }
    (if weight > 0.0 { sum / weight } else { 0.0 }, mixed)
}

/// Snaps an eased weight onto its target once it is within 1e-4.
#[inline]
fn settle(a: f32, target: f32) -> f32 {
    if (a - target).abs() < 1e-4 { target } else { a }
}

/// The root's world position and rotation `r` seconds ahead, turning at the yaw rate while the
/// velocity turns with it.
fn predict_root(input: &FrameInput<'_>, r: f32) -> (Vec3, Quat) {
    let w = input.yaw_rate;
    let v = input.root_velocity;
    let angle = w * r;
    let rot = Quat::from_rotation_y(angle) * input.root_rotation;
    let flat = Vec3::new(v.x, 0.0, v.z);
    let displacement = if w.abs() < 1e-5 {
        flat * r
    } else {
        // ∫₀ʳ R_y(w·t)·v dt for the horizontal velocity.
        flat * (sin(angle) / w) + Vec3::Y.cross(flat) * ((1.0 - cos(angle)) / w)
    };
    (
        input.root_position + displacement + Vec3::Y * (v.y * r),
        rot,
    )
}

/// The root `r` seconds ahead on `points` (see [`RootPrediction::Trajectory`]); its yaw is
/// turned onto this frame's rotation, so a root that leans keeps leaning.
fn follow_trajectory(input: &FrameInput<'_>, points: &[TrajectoryPoint], r: f32) -> (Vec3, Quat) {
    let rot = input.root_rotation.normalize();
    let forward = rot * Vec3::Z;
    let yaw_now = crate::math::atan2(forward.x, forward.z);
    // The shortest turn from `a` to `b`.
    let turn = |a: f32, b: f32| {
        crate::math::wrap(b - a + core::f32::consts::PI, core::f32::consts::TAU)
            - core::f32::consts::PI
    };
    // (time, position, yaw unwrapped from this frame's) of the last point passed and the one
    // before it; this frame's root first.
    let mut last = (0.0, input.root_position, yaw_now);
    let mut before = last;
    for p in points {
        let next = (p.time, p.position, last.2 + turn(last.2, p.yaw));
        if r <= p.time {
            let u = ((r - last.0) / (next.0 - last.0)).clamp(0.0, 1.0);
            let yaw = last.2 + (next.2 - last.2) * u;
            return (
                last.1.lerp(next.1, u),
                (Quat::from_rotation_y(yaw - yaw_now) * rot).normalize(),
            );
        }
        before = last;
        last = next;
    }
    // Past the last point: on at the last stretch's velocity and rate of turn.
    let span = last.0 - before.0;
    let (v, w) = if span > 0.0 {
        ((last.1 - before.1) / span, (last.2 - before.2) / span)
    } else {
        (Vec3::ZERO, 0.0)
    };
    let extra = r - last.0;
    (
        last.1 + v * extra,
        (Quat::from_rotation_y(last.2 + w * extra - yaw_now) * rot).normalize(),
    )
}

fn validate_input(input: &FrameInput<'_>) -> Result<(), SolveError> {
    if let RootPrediction::Trajectory(points) = input.root_prediction {
        let mut last = 0.0;
        for p in points {
            if !(p.time > last
                && p.time.is_finite()
                && p.position.is_finite()
                && p.position.abs().max_element() <= MAX_COORDINATE
                && p.yaw.is_finite())
            {
                return Err(SolveError::BadInput("root_prediction"));
            }
            last = p.time;
        }
        if points.is_empty() {
            return Err(SolveError::BadInput("root_prediction"));
        }
    }
    if input_is_sound(input) {
        return Ok(());
    }
    name_bad_input(input)
}

/// Whether every number of `input` is finite, `dt` is not negative, the rotation is not zero
/// and no position or velocity is past [`MAX_COORDINATE`], in lanes and with few branches: the
/// check every frame pays. A NaN or infinity anywhere makes its lane's sum NaN or infinite. A
/// sum that overflows from finite numbers (clip times) only sends the frame to
/// [`name_bad_input`], which finds nothing wrong.
#[inline]
fn input_is_sound(input: &FrameInput<'_>) -> bool {
    let mut sum = Vec4::from((input.root_position, input.dt))
        + Vec4::from(input.root_rotation)
        + Vec4::from((input.root_velocity, input.yaw_rate));
    let mut far = input.root_position.abs().max(input.root_velocity.abs());
    for leg in input.legs {
        let (a, t) = (leg.ankle, leg.toe);
        sum += Vec4::new(a.x, a.y, a.z, t.x) + Vec4::new(t.y, t.z, 0.0, 0.0);
        far = far.max(a.abs()).max(t.abs());
    }
    // The least speed, or 0 (a NaN speed makes the sum NaN).
    let mut least_speed = 0.0f32;
    let times: f32 = match input.times {
        ClipTimes::PerClip(t) => t.iter().sum(),
        ClipTimes::Unsynced { times, speeds } => {
            least_speed = speeds.iter().copied().fold(0.0, f32::min);
            times.iter().sum::<f32>() + speeds.iter().sum::<f32>()
        }
        ClipTimes::Blended {
            current_anim_time,
            up_to_down,
        } => current_anim_time + up_to_down.iter().sum::<f32>(),
    };
    (sum + Vec4::new(input.run_weight, times, 0.0, 0.0)).is_finite()
        && input.dt >= 0.0
        && least_speed >= 0.0
        && input.root_rotation.length_squared() >= 1e-12
        && far.max_element() <= MAX_COORDINATE
}

/// The first field of `input` that [`input_is_sound`] refused, as the error naming it (`Ok`
/// when its sums only overflowed).
#[cold]
fn name_bad_input(input: &FrameInput<'_>) -> Result<(), SolveError> {
    if !(input.dt.is_finite() && input.dt >= 0.0) {
        return Err(SolveError::BadInput("dt"));
    }
    let near = |v: Vec3| v.is_finite() && v.abs().max_element() <= MAX_COORDINATE;
    if !near(input.root_position) {
        return Err(SolveError::BadInput("root_position"));
    }
    if !input.root_rotation.is_finite() || input.root_rotation.length_squared() < 1e-12 {
        return Err(SolveError::BadInput("root_rotation"));
    }
    if !near(input.root_velocity) {
        return Err(SolveError::BadInput("root_velocity"));
    }
    if !input.yaw_rate.is_finite() {
        return Err(SolveError::BadInput("yaw_rate"));
    }
    if !input.run_weight.is_finite() {
        return Err(SolveError::BadInput("run_weight"));
    }
    for leg in input.legs {
        if !(near(leg.ankle) && near(leg.toe)) {
            return Err(SolveError::BadInput("legs"));
        }
    }
    match input.times {
        ClipTimes::PerClip(t) | ClipTimes::Unsynced { times: t, .. }
            if t.iter().any(|v| !v.is_finite()) =>
        {
            Err(SolveError::BadInput("times"))
        }
        ClipTimes::Unsynced { speeds, .. }
            if speeds.iter().any(|v| !(v.is_finite() && *v >= 0.0)) =>
        {
            Err(SolveError::BadInput("times.speeds"))
        }
        ClipTimes::Blended {
            current_anim_time,
            up_to_down,
        } if !current_anim_time.is_finite() || up_to_down.iter().any(|v| !v.is_finite()) => {
            Err(SolveError::BadInput("times"))
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input<'a>(legs: &'a [LegPose], times: ClipTimes<'a>) -> FrameInput<'a> {
        FrameInput {
            dt: 1.0 / 60.0,
            root_position: Vec3::new(1.0, 2.0, 3.0),
            root_rotation: Quat::from_rotation_y(0.3),
            root_velocity: Vec3::Z,
            yaw_rate: 0.1,
            clips: &[],
            weights: &[],
            times,
            legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: Default::default(),
        }
    }

    #[test]
    fn each_bad_input_is_named_and_huge_clip_times_pass() {
        let leg = LegPose {
            ankle: Vec3::new(0.1, 0.1, 0.0),
            toe: Vec3::new(0.1, 0.0, 0.15),
        };
        let legs = [leg; 2];
        let times = [0.25];
        let good = input(&legs, ClipTimes::PerClip(&times));
        assert_eq!(validate_input(&good), Ok(()));
        let bad = |f: &dyn Fn(&mut FrameInput<'_>)| {
            let mut i = good;
            f(&mut i);
            validate_input(&i)
        };
        let named = |name| Err(SolveError::BadInput(name));
        assert_eq!(bad(&|i| i.dt = f32::NAN), named("dt"));
        assert_eq!(bad(&|i| i.dt = -0.01), named("dt"));
        assert_eq!(
            bad(&|i| i.root_position.y = f32::INFINITY),
            named("root_position")
        );
        assert_eq!(
            bad(&|i| i.root_rotation.w = f32::NAN),
            named("root_rotation")
        );
        assert_eq!(
            bad(&|i| i.root_rotation = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)),
            named("root_rotation")
        );
        assert_eq!(
            bad(&|i| i.root_velocity.z = f32::NEG_INFINITY),
            named("root_velocity")
        );
        assert_eq!(bad(&|i| i.yaw_rate = f32::NAN), named("yaw_rate"));
        assert_eq!(bad(&|i| i.run_weight = f32::INFINITY), named("run_weight"));
        for part in 0..6 {
            let mut l = legs;
            let v = match part / 3 {
                0 => &mut l[1].ankle,
                _ => &mut l[1].toe,
            };
            v[part % 3] = f32::NAN;
            assert_eq!(
                validate_input(&input(&l, good.times)),
                named("legs"),
                "{part}"
            );
        }
        assert_eq!(
            bad(&|i| i.times = ClipTimes::PerClip(&[f32::NAN])),
            named("times")
        );
        assert_eq!(
            bad(&|i| i.times = ClipTimes::Blended {
                current_anim_time: 0.2,
                up_to_down: &[0.1, f32::INFINITY],
            }),
            named("times")
        );
        assert_eq!(
            bad(&|i| i.times = ClipTimes::Blended {
                current_anim_time: f32::NAN,
                up_to_down: &[0.1],
            }),
            named("times")
        );
        let unsynced = |times: &'static [f32], speeds: &'static [f32]| {
            bad(&|i| i.times = ClipTimes::Unsynced { times, speeds })
        };
        assert_eq!(unsynced(&[0.2, 0.4], &[1.0, 0.0]), Ok(()));
        assert_eq!(unsynced(&[0.2, f32::NAN], &[1.0, 1.0]), named("times"));
        assert_eq!(unsynced(&[0.2, 0.4], &[1.0, -0.5]), named("times.speeds"));
        assert_eq!(unsynced(&[0.2], &[f32::NAN]), named("times.speeds"));
        assert_eq!(unsynced(&[0.2], &[f32::INFINITY]), named("times.speeds"));
        // Positions and velocities past MAX_COORDINATE are refused, each named.
        let far = 2.0 * MAX_COORDINATE;
        assert_eq!(bad(&|i| i.root_position.x = -far), named("root_position"));
        assert_eq!(bad(&|i| i.root_velocity.y = far), named("root_velocity"));
        let huge = [LegPose {
            ankle: Vec3::new(0.1, 0.1, far),
            toe: Vec3::new(0.1, 0.0, 0.15),
        }; 2];
        assert_eq!(validate_input(&input(&huge, good.times)), named("legs"));
        let points = [TrajectoryPoint {
            time: 0.5,
            position: Vec3::new(0.0, 0.0, far),
            yaw: 0.0,
        }];
        let mut i = good;
        i.root_prediction = RootPrediction::Trajectory(&points);
        assert_eq!(validate_input(&i), named("root_prediction"));
        let near = Vec3::splat(MAX_COORDINATE);
        assert_eq!(bad(&|i| i.root_position = near), Ok(()));
        // Finite clip times whose sum overflows are still valid.
        let times = [f32::MAX, f32::MAX];
        let huge = input(&legs, ClipTimes::PerClip(&times));
        assert!(!input_is_sound(&huge));
        assert_eq!(validate_input(&huge), Ok(()));
    }
}
