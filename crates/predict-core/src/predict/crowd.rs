//! Updating many characters in one loop, with their state and their lift-offs' terrain loaded
//! ahead of them.

use alloc::vec::Vec;
use core::fmt;

use glam::Vec3;

use super::solver::LiftHint;
use super::{FootIk, FrameInput, SolveError};
use crate::config::PredictConfig;
use crate::terrain::{RegionPrefetch, Terrain};

/// How many solvers ahead of the one updated [`CrowdUpdate`] hints the next one's state into
/// cache ([`FootIk::prefetch`]).
pub const STATE_AHEAD: usize = 3;

/// How many solvers ahead of the one updated [`CrowdUpdate`] starts loading the terrain of a
/// lift-off hinted the frame before: a level of the terrain's tree a solver, so the deepest
/// levels arrive by the lift-off.
pub const TERRAIN_AHEAD: usize = 16;

/// Most terrain regions loading at once; a hint past them is dropped.
const IN_FLIGHT: usize = 8;

/// A frame of every solver of a crowd, in one loop that loads ahead what the updates will read:
/// each solver's state [`STATE_AHEAD`] solvers before it, and for each lift-off the frame before
/// hinted ([`FootIk::update_hinted`]) its debug record and its terrain from [`TERRAIN_AHEAD`]
/// solvers before it, the terrain a level of its tree a solver ([`Terrain::prefetch_step`]).
/// The updates are exactly [`FootIk::update`]'s (the same outputs, bit for bit); only their
/// memory arrives sooner. Keep the solvers in the same order from frame to frame: the hints are
/// by position.
///
/// It keeps one hint per solver; after the first frame (or a change in the crowd's size) a
/// frame allocates nothing.
///
/// ```
/// # use predict_core::config::PredictConfig;
/// # use predict_core::predict::{CrowdUpdate, FootIk, FrameInput};
/// # use predict_core::terrain::TriangleTerrain;
/// # fn run(
/// #     terrain: &TriangleTerrain,
/// #     inputs: &[FrameInput<'_>],
/// # ) -> Result<(), predict_core::predict::CrowdError> {
/// let config = PredictConfig::default();
/// let mut crowd: Vec<FootIk> = (0..inputs.len()).map(|_| FootIk::new(2)).collect();
/// let mut frame = CrowdUpdate::new();
/// // Every frame, with that frame's inputs:
/// frame.update(&mut crowd, |i| inputs[i], terrain, &config)?;
/// let first = crowd[0].output(); // each character's targets
/// # let _ = first;
/// # Ok(())
/// # }
/// ```
#[derive(Clone, Debug)]
pub struct CrowdUpdate {
    /// Each solver's hint from its last update: where its next lift-off reads the terrain.
    hints: Vec<Option<LiftHint>>,
    /// The regions loading, the first `loading_len` of them.
    loading: [RegionPrefetch; IN_FLIGHT],
    loading_len: usize,
}

impl Default for CrowdUpdate {
    fn default() -> Self {
        Self::new()
    }
}

impl CrowdUpdate {
    /// No hints yet: the first frame loads no terrain ahead.
    #[must_use]
    pub fn new() -> Self {
        Self {
            hints: Vec::new(),
            loading: core::array::from_fn(|_| RegionPrefetch::new(Vec3::ZERO, Vec3::ZERO)),
            loading_len: 0,
        }
    }

    /// Updates `solvers[i]` with `input(i)`, in order, for every `i`. A solver whose update
    /// fails keeps its state (as [`FootIk::update`]'s does) and the others are still updated;
    /// the first failure is returned. The configuration is checked once: an invalid one fails
    /// every update (none runs).
    ///
    /// # Errors
    /// [`CrowdError`]: the first solver whose update failed, its error, and how many failed.
    pub fn update<'a, T: Terrain + ?Sized>(
        &mut self,
        solvers: &mut [FootIk],
        mut input: impl FnMut(usize) -> FrameInput<'a>,
        terrain: &T,
        config: &PredictConfig,
    ) -> Result<(), CrowdError> {
        // One configuration for all, checked once: each update would refuse a bad one alike.
        if !solvers.is_empty()
            && let Err(e) = config.validate()
        {
            return Err(CrowdError {
                index: 0,
                error: e.into(),
                failed: solvers.len(),
            });
        }
        if self.hints.len() != solvers.len() {
            self.hints.clear();
            self.hints.resize(solvers.len(), None);
        }
        let mut first: Option<(usize, SolveError)> = None;
        let mut failed = 0;
        for i in 0..solvers.len() {
            if let Some(ahead) = solvers.get(i + STATE_AHEAD) {
                ahead.prefetch();
            }
            let mut k = 0;
            while k < self.loading_len {
                if terrain.prefetch_step(&mut self.loading[k]) {
                    k += 1;
                } else {
                    self.loading_len -= 1;
                    self.loading.swap(k, self.loading_len);
                }
            }
            if let Some(&Some(LiftHint {
                region: (min, max),
                feet,
            })) = self.hints.get(i + TERRAIN_AHEAD)
                && self.loading_len < IN_FLIGHT
            {
                solvers[i + TERRAIN_AHEAD].prefetch_debug(feet);
                let region = &mut self.loading[self.loading_len];
                *region = RegionPrefetch::new(min, max);
                if terrain.prefetch_step(region) {
                    self.loading_len += 1;
                }
            }
            match solvers[i].update_hinted_checked(&input(i), terrain, config) {
                Ok(hint) => self.hints[i] = hint,
                Err(e) => {
                    self.hints[i] = None;
                    failed += 1;
                    first.get_or_insert((i, e));
                }
            }
        }
        match first {
            None => Ok(()),
            Some((index, error)) => Err(CrowdError {
                index,
                error,
                failed,
            }),
        }
    }
}

/// A crowd frame in which some updates failed ([`CrowdUpdate::update`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrowdError {
    /// The first solver whose update failed.
    pub index: usize,
    /// Its error.
    pub error: SolveError,
    /// How many updates failed in all.
    pub failed: usize,
}

impl fmt::Display for CrowdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "crowd member {}: {} ({} of the frame's updates failed)",
            self.index, self.error, self.failed
        )
    }
}

impl core::error::Error for CrowdError {}
