//! Blend un-mixing (SPEC §3) and direction weights.
//!
//! Engines that only expose curve values *after* blending (Unreal's anim graph) give one
//! `CurrentAnimTime` value `C` for a whole sync group. All clips of a group share progress: the
//! leader (highest weight) plays at its own speed and each follower `n` is scaled to match, so
//! `F_n = (T_n/T_L)·L`, and blending gives `C = Σ B_i·F_i`, hence
//! `L = C·T_L / Σ T_i·B_i` and every clip's own value is `F_n = C·T_n / Σ T_i·B_i`.
//! [`SyncGroup`] does that, and also takes per-clip times directly for engines (Bevy) that
//! expose them.
//!
//! ```
//! use predict_core::blend::SyncGroup;
//!
//! // A 1.0 s walk at weight 0.75 and a 0.6 s run at 0.25, both 40 % through their cycle.
//! let group = SyncGroup::new(&[1.0, 0.6], &[0.75, 0.25])?;
//! let blended = 0.75 * 0.4 + 0.25 * 0.24;
//! let times = group.unmix(blended);
//! assert!((times[0] - 0.4).abs() < 1e-6 && (times[1] - 0.24).abs() < 1e-6);
//! assert_eq!(group.leader(), 0);
//! # Ok::<(), predict_core::blend::BlendError>(())
//! ```

mod direction;
mod unmix;

use core::fmt;

pub use direction::{DirectionWeights, HipFacing};
pub use unmix::{PerClip, SyncGroup};

/// The most clips one sync group may hold (six directions × two gaits).
pub const MAX_BLEND_CLIPS: usize = 12;

/// Why blend weights or lengths were refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BlendError {
    /// No clips were given.
    Empty,
    /// More clips than [`MAX_BLEND_CLIPS`].
    TooManyClips(usize),
    /// Lengths and weights have different counts.
    CountMismatch {
        /// Number of lengths.
        lengths: usize,
        /// Number of weights.
        weights: usize,
    },
    /// A weight is negative, NaN or infinite.
    BadWeight {
        /// Index of the clip.
        index: usize,
    },
    /// A clip length is not positive and finite.
    BadLength {
        /// Index of the clip.
        index: usize,
    },
    /// Every weight is zero.
    ZeroTotalWeight,
}

impl fmt::Display for BlendError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Empty => f.write_str("blend has no clips"),
            Self::TooManyClips(n) => write!(
                f,
                "blend has {n} clips, at most {MAX_BLEND_CLIPS} are supported"
            ),
            Self::CountMismatch { lengths, weights } => {
                write!(f, "blend has {lengths} clip lengths but {weights} weights")
            }
            Self::BadWeight { index } => {
                write!(f, "blend weight of clip {index} is negative or not finite")
            }
            Self::BadLength { index } => {
                write!(f, "length of clip {index} is not a positive finite number")
            }
            Self::ZeroTotalWeight => f.write_str("every blend weight is zero"),
        }
    }
}

impl core::error::Error for BlendError {}
