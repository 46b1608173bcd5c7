//! # predict-core
//!
//! The engine-agnostic core of predictive foot IK: when a character lifts a foot, predict where it
//! will land and the whole swing over the terrain ahead, and plan the pelvis from that, instead of
//! reacting to one trace per foot per frame.
//!
//! The crate is `no_std` + `alloc`; it speaks [`glam`] types and no engine's.
//!
//! - [`curve`]: keyed float and `Vec3` curves (step, linear, cubic Hermite), clamped or looping.
//! - [`phase`]: foot-phase curves (`CurrentAnimTime`, `L_UptoDown`, `R_UptoDown`), their placement
//!   rules and lift-off/landing events.
//! - [`clip`]: a baked clip: length, gait, direction, phases and root-relative foot curves.
//! - [`blend`]: sync groups, direction weights and blend un-mixing.
//! - [`config`]: the predictor's configuration, validated.
//!
//! Conventions: metres, seconds, radians; +Y up, right-handed; a character's root space has +Z
//! forward and +X to the character's left (the glTF convention for a model facing +Z). No
//! coordinate may be farther than [`MAX_COORDINATE`] from the origin.
//!
//! # Example
//!
//! ```
//! use predict_core::phase::{PhaseCurves, FootSwing};
//!
//! // The seed's example clip: 0.77 s, left foot lifts at 0.5 s, right at 0.115 s, each swings 0.385 s.
//! let phases = PhaseCurves::biped(0.77, FootSwing::new(0.5, 0.385), FootSwing::new(0.115, 0.385))?;
//! // 0.1 s after the left lift-off, 0.285 s of the swing remain.
//! assert!((phases.remaining_swing(0, 0.6) - 0.285).abs() < 1e-6);
//! // The right foot is planted then.
//! assert_eq!(phases.remaining_swing(1, 0.6), 0.0);
//! # Ok::<(), predict_core::phase::PhaseError>(())
//! ```
//!
//! # Feature flags
//!
//! - `std` (default): float functions from `std`.
//! - `libm`: float functions from `libm`, for `no_std` targets (`--no-default-features --features libm`).
//! - `serde`: `Serialize`/`Deserialize` for curves, phases, clips and configuration.
//! - `obvhs` (default, needs `std`): build terrain BVHs with the `obvhs` crate.

#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("predict-core needs the `std` or the `libm` feature for its float functions");

extern crate alloc;

mod cache;
mod math;

pub mod blend;
pub mod clip;
pub mod config;
pub mod curve;
pub mod ik;
pub mod phase;
pub mod predict;
pub mod reactive;
pub mod targets;
pub mod terrain;

pub use glam;

/// The largest magnitude of any coordinate the crate takes, world or root space: 1,000 km.
///
/// Past it `f32` steps by more than 6 cm, and the squares and products the queries are made of
/// come within reach of overflow for the next few orders of magnitude; a world that large
/// rebases its origin near the player. The solver refuses a frame with a root, leg, velocity or
/// trajectory position past it ([`predict::SolveError::BadInput`] naming the field), a
/// configuration refuses a length past it ([`config::ConfigProblem::TooLarge`]), and a terrain
/// skips each triangle with a corner past it (counted with the degenerate ones).
pub const MAX_COORDINATE: f32 = 1.0e6;
