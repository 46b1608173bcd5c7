//! Updating many characters in one loop, with their state and their lift-offs' terrain loaded
//! ahead of them.

use alloc::vec::Vec;
use core::fmt;

use glam::Vec3;

use super::solver::LiftHint;
use super::{FootIk, FrameInput, SolveError};
use crate::config::PredictConfig;
use crate::terrain::{RegionPrefetch, Terrain, Walked};

/// How many solvers ahead of the one updated [`CrowdUpdate`] hints the next one's state into
/// cache.
pub(crate) const STATE_AHEAD: usize = 3;

/// How many solvers ahead of the one updated [`CrowdUpdate`] starts loading the terrain of a
/// lift-off hinted the frame before: a level of the terrain's tree a solver, so the deepest
/// levels arrive by the lift-off.
pub(crate) const TERRAIN_AHEAD: usize = 16;

/// Most terrain regions loading, or loaded and waiting for their update, at once; a hint past
/// them is dropped.
const IN_FLIGHT: usize = 8;

/// A frame of every solver of a crowd, in one loop that loads ahead what the updates will read:
/// each solver's state three solvers before it, and for each lift-off that the frame before
/// saw coming its debug record and its terrain sixteen solvers before it, the terrain a level
/// of its tree a solver. A walk of that terrain that has ended by its solver's update is handed
/// to it: the lift-off's landing and transition points read the leaves the walk met instead of
/// the tree. The updates
/// are exactly [`FootIk::update`]'s (the same outputs, bit for bit); only their memory arrives
/// sooner and their terrain is searched less. Keep the solvers in the same order from frame to
/// frame: the hints are by position.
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
/// let mut crowd: Vec<FootIk> = (0..inputs.len()).map(|_| FootIk::new(2).unwrap()).collect();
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
    /// The regions loading or loaded, the first `loading_len` of them, and the solver each is
    /// for (each kept until that solver's update).
    loading: [RegionPrefetch; IN_FLIGHT],
    owners: [usize; IN_FLIGHT],
    loading_len: usize,
    /// Updates handed a walk that ended knowing every leaf it met, and all updates handed one
    /// (`walks`, with the `internals` feature).
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    walks_used: u64,
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    walks_handed: u64,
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
            owners: [0; IN_FLIGHT],
            loading_len: 0,
            walks_used: 0,
            walks_handed: 0,
        }
    }

    /// Updates so far that were handed their lift-off's walked region: `(handed, walked to its
    /// end and complete)`. The second is how many lift-offs could read the walk's leaves; the
    /// rest searched the tree (a walk not ended by its solver's turn, or one that met too many
    /// nodes).
    #[cfg(feature = "internals")]
    #[must_use]
    pub fn walks(&self) -> (u64, u64) {
        (self.walks_handed, self.walks_used)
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
        // Every region of the last frame went to its update.
        self.loading_len = 0;
        for i in 0..solvers.len() {
            if let Some(ahead) = solvers.get(i + STATE_AHEAD) {
                ahead.prefetch_state();
            }
            for region in &mut self.loading[..self.loading_len] {
                if !region.is_done() {
                    terrain.prefetch_step(region);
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
                region.restart(min, max);
                terrain.prefetch_step(region);
                self.owners[self.loading_len] = i + TERRAIN_AHEAD;
                self.loading_len += 1;
            }
            // This solver's region, if it has one: handed to its update, then let go.
            let mine = self.owners[..self.loading_len].iter().position(|&o| o == i);
            let walked = Walked {
                terrain,
                region: mine.map(|k| &self.loading[k]),
            };
            let result = solvers[i].update_hinted_checked(&input(i), &walked, config);
            if let Some(k) = mine {
                self.walks_handed += 1;
                let r = &self.loading[k];
                self.walks_used += u64::from(r.covers(r.min(), r.max()));
                self.loading_len -= 1;
                self.loading.swap(k, self.loading_len);
                self.owners.swap(k, self.loading_len);
            }
            match result {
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
