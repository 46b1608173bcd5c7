//! A baked locomotion clip: what prediction needs from one animation (SPEC §2).
//!
//! The bone curves are positions *relative to the root bone*, in root space (+Z forward, +X
//! left, +Y up), sampled from the raw, un-IK'd animation; the root's own motion over the clip is
//! [`RootMotion`].

pub mod binary;
mod root_motion;

pub use root_motion::{MAX_ROOT_MOTION_CYCLES, RootDelta, RootMotion};

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;

use glam::Vec3;

use crate::curve::Vec3Curve;
use crate::phase::{PhaseCurves, SyncMarker};

/// The clip schema this build reads and writes. Bumped when the layout changes; version 2 added
/// the root motion.
pub const CLIP_SCHEMA_VERSION: u32 = 2;

/// A locomotion gait.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Gait {
    /// Standing.
    Idle,
    /// Walking.
    #[default]
    Walk,
    /// Running.
    Run,
    /// Sprinting or dashing.
    Sprint,
}

impl Gait {
    /// The gait's name as used in folder names (`Walk`, `Run`, …).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Idle => "Idle",
            Self::Walk => "Walk",
            Self::Run => "Run",
            Self::Sprint => "Sprint",
        }
    }
}

/// One of the six directional clips of a locomotion blend space.
///
/// `LF`/`RF` strafe left/right with the hips facing forward, `LB`/`RB` with them facing back (as in
/// ALS's six-direction blend).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Direction {
    /// Forward.
    F,
    /// Backward.
    B,
    /// Left, hips forward.
    LF,
    /// Right, hips forward.
    RF,
    /// Left, hips backward.
    LB,
    /// Right, hips backward.
    RB,
}

impl Direction {
    /// All six directions, in the order of [`DirectionWeights`](crate::blend::DirectionWeights).
    pub const ALL: [Self; 6] = [Self::F, Self::B, Self::LF, Self::RF, Self::LB, Self::RB];

    /// The suffix used in folder names: `F`, `B`, `LF`, `RF`, `LB`, `RB`.
    #[must_use]
    pub const fn suffix(self) -> &'static str {
        match self {
            Self::F => "F",
            Self::B => "B",
            Self::LF => "LF",
            Self::RF => "RF",
            Self::LB => "LB",
            Self::RB => "RB",
        }
    }

    /// Index into [`Direction::ALL`].
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Parses a suffix, case-insensitively; `L` and `R` are accepted for `LF` and `RF` (SPEC §2.3).
    #[must_use]
    pub fn parse(s: &str) -> Option<Self> {
        let up = |a: &str| s.eq_ignore_ascii_case(a);
        Some(if up("F") {
            Self::F
        } else if up("B") {
            Self::B
        } else if up("LF") || up("L") {
            Self::LF
        } else if up("RF") || up("R") {
            Self::RF
        } else if up("LB") {
            Self::LB
        } else if up("RB") {
            Self::RB
        } else {
            return None;
        })
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.suffix())
    }
}

/// The root-relative curves of one foot.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FootCurves {
    /// Ankle (`Foot`/`Ankle` joint) position relative to the root, root space, metres.
    pub ankle_root_space: Vec3Curve,
    /// Toe (`Toes`/`Ball` joint) position relative to the root, root space, metres.
    pub toe_root_space: Vec3Curve,
}

/// A baked clip. Build it with public fields, then [`validate`](Self::validate) it; a clip read
/// with serde (or [`Clip::from_binary`]) is validated as it is read, so a file that disagrees
/// with itself is refused there, not when a frame uses it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "ClipFields"))]
pub struct Clip {
    /// Layout version; [`CLIP_SCHEMA_VERSION`] for clips this build writes.
    pub schema_version: u32,
    /// The source clip's name.
    pub name: String,
    /// Gait of the clip.
    pub gait: Gait,
    /// Direction of the clip.
    pub direction: Direction,
    /// When each foot lifts and lands; its length is the clip's length.
    pub phases: PhaseCurves,
    /// Per foot, in the order of `phases`: ankle and toe curves.
    pub feet: Vec<FootCurves>,
    /// Sync markers, if the source has them.
    #[cfg_attr(feature = "serde", serde(default))]
    pub sync_markers: Vec<SyncMarker>,
    /// The clip's mean root velocity in the root space of its start, metres per second.
    #[cfg_attr(feature = "serde", serde(default))]
    pub root_velocity: Vec3,
    /// The root's motion over the clip ([`root_motion`](Self::root_motion) reads it).
    pub root_motion: RootMotion,
}

/// [`Clip`]'s fields as read, before [`Clip::validate`]: what serde deserialises a clip through.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ClipFields {
    schema_version: u32,
    name: String,
    gait: Gait,
    direction: Direction,
    phases: PhaseCurves,
    feet: Vec<FootCurves>,
    #[serde(default)]
    sync_markers: Vec<SyncMarker>,
    #[serde(default)]
    root_velocity: Vec3,
    /// Optional here so that a clip of an older schema, which has none, is refused for its
    /// version rather than for a missing field.
    #[serde(default)]
    root_motion: Option<RootMotion>,
}

#[cfg(feature = "serde")]
impl TryFrom<ClipFields> for Clip {
    type Error = ClipError;

    fn try_from(f: ClipFields) -> Result<Self, ClipError> {
        if f.schema_version != CLIP_SCHEMA_VERSION {
            return Err(ClipError::SchemaVersion {
                found: f.schema_version,
            });
        }
        let root_motion = f.root_motion.ok_or(ClipError::MissingRootMotion)?;
        let clip = Self {
            schema_version: f.schema_version,
            name: f.name,
            gait: f.gait,
            direction: f.direction,
            phases: f.phases,
            feet: f.feet,
            sync_markers: f.sync_markers,
            root_velocity: f.root_velocity,
            root_motion,
        };
        clip.validate()?;
        Ok(clip)
    }
}

/// Why a clip is not usable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ClipError {
    /// The clip was written by a newer or unknown schema.
    SchemaVersion {
        /// Version found.
        found: u32,
    },
    /// The phases and the foot curves disagree on the number of feet.
    FootCount {
        /// Feet in the phases.
        phases: usize,
        /// Feet with curves.
        curves: usize,
    },
    /// A sync marker names a foot the clip does not have, or its time is outside the clip.
    BadMarker {
        /// Index of the marker.
        marker: usize,
    },
    /// The root velocity is not finite.
    NonFiniteRootVelocity,
    /// The clip has no root motion (a file of this schema must).
    MissingRootMotion,
    /// The root motion's translation leaves the ground plane (its `y` is not 0).
    RootMotionOffGround,
}

impl fmt::Display for ClipError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::SchemaVersion { found } => {
                write!(
                    f,
                    "clip schema version {found} is not supported (this build reads \
                     {CLIP_SCHEMA_VERSION}): bake the clip again with this version of curve-bake"
                )
            }
            Self::FootCount { phases, curves } => {
                write!(
                    f,
                    "phases have {phases} feet but foot curves are given for {curves}"
                )
            }
            Self::BadMarker { marker } => write!(
                f,
                "sync marker {marker} names no foot or lies outside the clip"
            ),
            Self::NonFiniteRootVelocity => f.write_str("root velocity is not finite"),
            Self::MissingRootMotion => f.write_str("clip has no `root_motion`"),
            Self::RootMotionOffGround => {
                f.write_str("root motion translation has a non-zero `y` (it runs along the ground)")
            }
        }
    }
}

impl core::error::Error for ClipError {}

impl Clip {
    /// Checks what the field types cannot: schema version, foot counts, markers, root velocity
    /// and motion.
    ///
    /// # Errors
    /// The first [`ClipError`] found.
    pub fn validate(&self) -> Result<(), ClipError> {
        if self.schema_version != CLIP_SCHEMA_VERSION {
            return Err(ClipError::SchemaVersion {
                found: self.schema_version,
            });
        }
        if self.feet.len() != self.phases.foot_count() {
            return Err(ClipError::FootCount {
                phases: self.phases.foot_count(),
                curves: self.feet.len(),
            });
        }
        let length = self.length();
        if let Some(marker) = self
            .sync_markers
            .iter()
            .position(|m| m.foot >= self.feet.len() || !(m.time >= 0.0 && m.time <= length))
        {
            return Err(ClipError::BadMarker { marker });
        }
        if !self.root_velocity.is_finite() {
            return Err(ClipError::NonFiniteRootVelocity);
        }
        if self
            .root_motion
            .translation
            .keys()
            .iter()
            .any(|k| k.value.y != 0.0 || k.in_tangent.y != 0.0 || k.out_tangent.y != 0.0)
        {
            return Err(ClipError::RootMotionOffGround);
        }
        Ok(())
    }

    /// The root's motion from clip time `t0` to `t1`: its ground-plane translation and turn, in
    /// the root space it had at `t0` ([`RootMotion::between`]: a looping clip wraps, forward
    /// through its seam; any other clamps to its length).
    ///
    /// ```
    /// # use predict_core::clip::RootMotion;
    /// # use predict_core::glam::Vec3;
    /// // An in-place loop of 1.1 s at 1.4 m/s.
    /// let motion = RootMotion::constant(Vec3::new(0.0, 0.0, 1.4), 1.1, 0.9);
    /// let d = motion.between(0.9, 0.2, 1.1, true); // 0.4 s on, through the seam
    /// assert!((d.translation.z - 0.56).abs() < 1e-5 && d.turn == 0.0);
    /// ```
    #[must_use]
    pub fn root_motion(&self, t0: f32, t1: f32) -> RootDelta {
        self.root_motion
            .between(t0, t1, self.length(), self.phases.is_looping())
    }

    /// Reads a clip in the binary format ([`binary`]), validated.
    ///
    /// # Errors
    /// [`binary::BinaryClipError`] naming the byte offset of what is wrong.
    pub fn from_binary(bytes: &[u8]) -> Result<Self, binary::BinaryClipError> {
        binary::decode(bytes)
    }

    /// The clip in the binary format ([`binary`]): about a tenth of its pretty JSON.
    #[must_use]
    pub fn to_binary(&self) -> Vec<u8> {
        binary::encode(self)
    }

    /// Clip length, seconds.
    #[must_use]
    pub fn length(&self) -> f32 {
        self.phases.length()
    }

    /// Number of feet.
    #[must_use]
    pub fn foot_count(&self) -> usize {
        self.feet.len()
    }

    /// Ankle of `foot` relative to the root at clip time `time` (looping clips wrap, others clamp).
    ///
    /// # Panics
    /// If `foot` is not below [`foot_count`](Self::foot_count).
    #[inline]
    #[must_use]
    pub fn ankle_root_space(&self, foot: usize, time: f32) -> Vec3 {
        self.sample(&self.feet[foot].ankle_root_space, time)
    }

    /// Toe of `foot` relative to the root at clip time `time`.
    ///
    /// # Panics
    /// If `foot` is not below [`foot_count`](Self::foot_count).
    #[inline]
    #[must_use]
    pub fn toe_root_space(&self, foot: usize, time: f32) -> Vec3 {
        self.sample(&self.feet[foot].toe_root_space, time)
    }

    fn sample(&self, curve: &Vec3Curve, time: f32) -> Vec3 {
        if self.phases.is_looping() {
            curve.sample_looping(time)
        } else {
            curve.sample_clamped(time)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_parse_accepts_short_forms() {
        assert_eq!(Direction::parse("l"), Some(Direction::LF));
        assert_eq!(Direction::parse("R"), Some(Direction::RF));
        assert_eq!(Direction::parse("rb"), Some(Direction::RB));
        assert_eq!(Direction::parse("X"), None);
        for d in Direction::ALL {
            assert_eq!(Direction::parse(d.suffix()), Some(d));
            assert_eq!(Direction::ALL[d.index()], d);
        }
    }
}
