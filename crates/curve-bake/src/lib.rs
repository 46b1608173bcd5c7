//! # curve-bake
//!
//! Turns locomotion clips into what prediction needs at run time (SPEC §2): per foot, the ankle
//! and toe positions relative to the root as curves, and the foot phases (when each foot lifts
//! and lands), detected from the motion itself. The result is a [`predict_core::clip::Clip`],
//! written as versioned JSON.
//!
//! Input: BVH motion capture ([`import::bvh`]). Root motion is extracted as the root's velocity
//! (the hips projected to the ground, facing the way the hips face), not baked into the curves.
//!
//! ```no_run
//! use curve_bake::{BakeOptions, bake_bvh};
//!
//! let baked = bake_bvh("walk_normal_001.bvh".as_ref(), &BakeOptions::default())?;
//! for (foot, swings) in baked.report.swings.iter().enumerate() {
//!     println!("foot {foot}: {} steps", swings.len());
//! }
//! # Ok::<(), curve_bake::BakeError>(())
//! ```

pub mod bake;
pub mod bones;
pub mod import;
pub mod layout;
pub mod phase;

use std::path::PathBuf;

pub use bake::{
    BakeOptions, Baked, FileBake, LegMeasures, Limb, bake_bvh, bake_bvh_text, bake_file, bake_gltf,
    bake_gltf_slice, classify, read_clip, read_phases, write_clip,
};
pub use bones::{BoneMap, FootBones, MappingFile};
pub use phase::{ContactThresholds, PhaseReport};

/// `path:line`, or the path alone for line 0.
fn at(path: &std::path::Path, line: usize) -> String {
    if line == 0 {
        path.display().to_string()
    } else {
        format!("{}:{line}", path.display())
    }
}

/// Everything that can go wrong baking a clip; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum BakeError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid BVH, glTF or JSON.
    #[error("{}: {message}", at(path, *line))]
    Parse {
        /// The file.
        path: PathBuf,
        /// Line of the problem (0 where the format has no lines, as a GLB).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A joint the bake needs is not in the file.
    #[error("{path}: no joint for {role}; the file has: {joints}")]
    MissingJoint {
        /// The file.
        path: PathBuf,
        /// Which joint was looked for (`left ankle`, …).
        role: String,
        /// The joints the file has, comma-separated.
        joints: String,
    },
    /// The motion gives no usable phases (for instance a foot never lifts).
    #[error("{path}: {message}")]
    Phases {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The asset layout or a binding cannot be made.
    #[error("{path}: {message}")]
    Layout {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The output exists and `--force` was not given.
    #[error("{path}: already exists (use --force to overwrite)")]
    Exists {
        /// The file.
        path: PathBuf,
    },
}
