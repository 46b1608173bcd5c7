//! Bringing a box of terrain into cache ahead of the queries that will read it.

use glam::{Vec3, Vec3A};

/// Most tree nodes a [`RegionPrefetch`] holds at one level; a wider level loads its first this
/// many and leaves the rest to the queries.
pub const PREFETCH_FRONTIER: usize = 64;

/// A box of terrain to start loading into cache, a level of the terrain's tree at a time, some
/// while before the queries that will read it: a crowd's update knows a frame ahead which
/// characters will lift a foot and roughly where ([`FootIk::update_hinted`]), and a lift-off
/// whose terrain is still in memory waits on it node after node, level after level.
///
/// Each [`Terrain::prefetch_step`] reads the nodes whose loading the last step started (in cache
/// by then if enough other work came between), and starts loading, without waiting, their
/// children that meet the box (or a leaf's triangles, then their corners). It changes no value
/// and no query's answer. [`TriangleTerrain`] walks its tree; other terrains may do nothing.
///
/// [`FootIk::update_hinted`]: crate::predict::FootIk::update_hinted
/// [`Terrain::prefetch_step`]: super::Terrain::prefetch_step
/// [`TriangleTerrain`]: super::TriangleTerrain
///
/// ```
/// # use predict_core::glam::Vec3;
/// # use predict_core::terrain::{RegionPrefetch, Terrain, TriangleTerrain};
/// let terrain = TriangleTerrain::new(
///     vec![Vec3::ZERO, Vec3::X, Vec3::Z],
///     vec![[0, 1, 2]],
/// )?;
/// let mut region = RegionPrefetch::new(Vec3::splat(-1.0), Vec3::splat(1.0));
/// let mut steps = 0;
/// while terrain.prefetch_step(&mut region) {
///     steps += 1; // other work goes here, between the steps
/// }
/// assert!(region.is_done() && steps > 0);
/// # Ok::<(), predict_core::terrain::TerrainError>(())
/// ```
#[derive(Clone, Debug)]
pub struct RegionPrefetch {
    pub(crate) min: Vec3,
    pub(crate) max: Vec3,
    /// The nodes whose loading the last step started (a terrain's own indices; the top bit
    /// marks a leaf whose triangles, not yet their corners, were asked for).
    pub(crate) frontier: [u32; PREFETCH_FRONTIER],
    pub(crate) len: usize,
    pub(crate) started: bool,
}

impl RegionPrefetch {
    /// The box `min..=max`, world space, nothing loaded yet. A box with a NaN bound meets
    /// nothing.
    #[must_use]
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self {
            min,
            max,
            frontier: [0; PREFETCH_FRONTIER],
            len: 0,
            started: false,
        }
    }

    /// The box's lower corner.
    #[must_use]
    pub fn min(&self) -> Vec3 {
        self.min
    }

    /// The box's upper corner.
    #[must_use]
    pub fn max(&self) -> Vec3 {
        self.max
    }

    /// Whether no step is left: the walk reached every leaf it could, or the terrain does not
    /// prefetch.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.started && self.len == 0
    }

    /// Ends the walk (a terrain with nothing to load).
    pub(crate) fn finish(&mut self) {
        self.started = true;
        self.len = 0;
    }

    /// Whether bounds `lo..=hi` meet the box.
    #[inline]
    pub(crate) fn meets(&self, lo: Vec3, hi: Vec3) -> bool {
        // In SIMD lanes: two compares and one mask test, where three scalar pairs branch.
        (Vec3A::from(lo).cmple(Vec3A::from(self.max))
            & Vec3A::from(hi).cmpge(Vec3A::from(self.min)))
        .all()
    }
}
