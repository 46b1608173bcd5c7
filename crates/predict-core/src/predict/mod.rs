//! The predictor (SPEC §4) and its blending with reactive IK (SPEC §5).
//!
//! At the frame a foot lifts, [`FootIk`] predicts its whole swing:
//!
//! 1. **Raw landing** ([`landing`]): each clip's own ankle curve at its landing time, re-blended,
//!    moved with the root's predicted transform at landing (linear and turning).
//! 2. **Actual landing**: a foot-box sweep down through the raw landing point, within
//!    `vertical_trace_height`; a sweep that starts inside geometry is retried from
//!    `enable_trace_height` above.
//! 3. **Transition points** ([`transitions`]): one batched profile of foot boxes along the path,
//!    every `transition_sub_section_length`; a point higher than `transition_height_threshold`
//!    above the endpoints rejects the prediction.
//! 4. **Filtering** ([`hull`]): the upper convex hull of start, transition points and end.
//! 5. **Swing and pelvis** ([`swing`]): each frame the animated foot, shifted between the start and
//!    landing ground heights, lifted to stay on or above the hull; the pelvis eased over the swing
//!    to the offset planned from the predicted landing and the stance feet.
//!
//! Between lift-offs a frame costs no terrain query at all while prediction is fully applied.

mod crowd;
pub mod hull;
pub mod landing;
mod solver;
pub mod swing;
pub mod transitions;

use core::fmt;

pub use crowd::{CrowdError, CrowdUpdate};
pub use solver::{
    ClipTimes, FootDebug, FootIk, FrameInput, FrameOutput, LegPose, RootPrediction, SolveError,
    TrajectoryPoint,
};

/// Why a prediction was not applied; the foot falls back to reactive IK smoothly.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Rejection {
    /// The landing sweep found no ground within `vertical_trace_height` of the raw landing.
    NoLandingHit,
    /// The sweep started inside geometry and the surface above is more than
    /// `vertical_trace_height` higher than the raw landing.
    LandingTooHigh {
        /// Height of the surface above the raw landing sole, metres.
        height: f32,
    },
    /// A transition point is more than `transition_height_threshold` above the swing's endpoints.
    TransitionTooHigh {
        /// Progress along the swing of the point, metres.
        progress: f32,
        /// Its height above the higher endpoint, metres.
        height: f32,
    },
    /// A terrain query was refused (a non-finite pose).
    Query,
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NoLandingHit => {
                f.write_str("no ground within vertical_trace_height of the raw landing")
            }
            Self::LandingTooHigh { height } => {
                write!(f, "landing surface {height:.3} m above the raw landing")
            }
            Self::TransitionTooHigh { progress, height } => {
                write!(
                    f,
                    "obstacle {height:.3} m high at {progress:.3} m along the swing"
                )
            }
            Self::Query => f.write_str("a terrain query was refused"),
        }
    }
}

/// Quintic smootherstep `6u⁵ − 15u⁴ + 10u³` on `[0, 1]`: zero first and second derivatives at
/// both ends, so eased heights add no jerk spike at lift-off or landing.
#[inline]
#[must_use]
pub fn smootherstep(u: f32) -> f32 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (u * (u * 6.0 - 15.0) + 10.0)
}
