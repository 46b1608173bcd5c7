//! Bringing a box of terrain into cache ahead of the queries that will read it.

use glam::{Vec3, Vec3A};

use super::{
    BoxSweep, ProfileHit, ProfileQuery, Ray, RayHit, SweepHit, Terrain, TerrainError, TrianglePatch,
};

/// Most tree nodes a [`RegionPrefetch`] holds at one level; a wider level loads its first this
/// many and leaves the rest to the queries.
pub const PREFETCH_FRONTIER: usize = 128;

/// Most leaves a [`RegionPrefetch`] keeps the names of; a walk that meets more is not
/// [complete](RegionPrefetch::covers).
pub const REGION_LEAVES: usize = 128;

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
/// A walk that ends having met at most [`REGION_LEAVES`] leaves, none dropped, also knows them
/// all: then a query within the box (a lift-off's landing and transition points, through
/// [`Walked`]) reads them from that list instead of walking the tree again, for the very same
/// answer ([`covers`](Self::covers)).
///
/// [`FootIk::update_hinted`]: crate::predict::FootIk::update_hinted
/// [`Terrain::prefetch_step`]: super::Terrain::prefetch_step
/// [`TriangleTerrain`]: super::TriangleTerrain
/// [`Walked`]: super::Walked
#[derive(Clone, Debug)]
pub struct RegionPrefetch {
    pub(crate) min: Vec3,
    pub(crate) max: Vec3,
    /// The nodes whose loading the last step started (a terrain's own indices; the top bit
    /// marks a leaf whose triangles, not yet their corners, were asked for).
    /// Two levels' worth: the one the last step asked for (`frontier[level & 1]`), and the
    /// one the next step fills.
    pub(crate) frontier: [[u32; PREFETCH_FRONTIER]; 2],
    pub(crate) level: usize,
    pub(crate) len: usize,
    pub(crate) started: bool,
    /// The leaves met so far (a terrain's own indices), level by level.
    pub(crate) leaves: [u32; REGION_LEAVES],
    pub(crate) leaf_len: usize,
    /// Whether no node meeting the box was dropped (a frontier or the leaf list full).
    pub(crate) complete: bool,
}

impl RegionPrefetch {
    /// The box `min..=max`, world space, nothing loaded yet. A box with a NaN bound meets
    /// nothing.
    #[must_use]
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self {
            min,
            max,
            frontier: [[0; PREFETCH_FRONTIER]; 2],
            level: 0,
            len: 0,
            started: false,
            leaves: [0; REGION_LEAVES],
            leaf_len: 0,
            complete: false,
        }
    }

    /// Makes this [`new(min, max)`](Self::new) again, without clearing its arrays (nothing
    /// reads past their counts).
    pub(crate) fn restart(&mut self, min: Vec3, max: Vec3) {
        (self.min, self.max) = (min, max);
        (self.len, self.level, self.leaf_len) = (0, 0, 0);
        (self.started, self.complete) = (false, false);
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

    /// Whether the walk has ended knowing every leaf that meets the box, and the box holds
    /// `lo..=hi`: a query within `lo..=hi` may then read the walk's leaves instead of the tree.
    /// `false` for a walk not ended, one that dropped a node, a terrain that does not walk, or a
    /// box with a NaN bound.
    #[must_use]
    pub fn covers(&self, lo: Vec3, hi: Vec3) -> bool {
        self.is_done()
            && self.complete
            && (Vec3A::from(lo).cmpge(Vec3A::from(self.min))
                & Vec3A::from(hi).cmple(Vec3A::from(self.max)))
            .all()
    }

    /// The leaves the walk met ([`covers`](Self::covers) says whether that is all of them).
    pub(crate) fn leaves(&self) -> &[u32] {
        &self.leaves[..self.leaf_len]
    }

    /// Ends the walk (a terrain with nothing to load): it knows no leaves.
    pub(crate) fn finish(&mut self) {
        self.started = true;
        self.len = 0;
        self.complete = false;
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

/// A terrain with a walk of it ([`RegionPrefetch`], walked with
/// [`Terrain::prefetch_step`]): its gathers and transition profiles are asked through
/// [`Terrain::gather_in`] and [`Terrain::profile_times_in`], so that those within the walk's
/// box read the leaves the walk met instead of the tree; every other query, and every query
/// without a region, goes to the terrain as it is. Every answer is the terrain's own.
///
/// A crowd's loop hands each character's update the walk of its lift-off's region
/// ([`CrowdUpdate`](crate::predict::CrowdUpdate) does).
#[derive(Clone, Copy, Debug)]
pub struct Walked<'a, T: ?Sized> {
    /// The terrain.
    pub terrain: &'a T,
    /// The walk, if any.
    pub region: Option<&'a RegionPrefetch>,
}

impl<T: Terrain + ?Sized> Terrain for Walked<'_, T> {
    #[inline]
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        self.terrain.sweep_box(sweep)
    }

    #[inline]
    fn sweep_box_time(&self, sweep: &BoxSweep) -> Result<Option<ProfileHit>, TerrainError> {
        self.terrain.sweep_box_time(sweep)
    }

    #[inline]
    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        self.terrain.cast_ray(ray)
    }

    #[inline]
    fn profile(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<SweepHit>],
    ) -> Result<(), TerrainError> {
        self.terrain.profile(query, out)
    }

    #[inline]
    fn cast_rays_down(
        &self,
        origins: &[Vec3],
        max_distance: f32,
        out: &mut [Option<RayHit>],
    ) -> Result<(), TerrainError> {
        self.terrain.cast_rays_down(origins, max_distance, out)
    }

    #[inline]
    fn gather(&self, min: Vec3, max: Vec3, patch: &mut TrianglePatch) -> bool {
        match self.region {
            Some(region) => self.terrain.gather_in(region, min, max, patch),
            None => self.terrain.gather(min, max, patch),
        }
    }

    #[inline]
    fn prefetch_step(&self, region: &mut RegionPrefetch) -> bool {
        self.terrain.prefetch_step(region)
    }

    #[inline]
    fn profile_times(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        match self.region {
            Some(region) => self.terrain.profile_times_in(region, query, out),
            None => self.terrain.profile_times(query, out),
        }
    }
}

#[cfg(test)]
mod tests {
    use alloc::vec;

    use super::*;
    use crate::terrain::TriangleTerrain;

    #[test]
    fn a_walk_steps_to_its_end() {
        let terrain =
            TriangleTerrain::new(vec![Vec3::ZERO, Vec3::X, Vec3::Z], vec![[0, 1, 2]]).unwrap();
        let mut region = RegionPrefetch::new(Vec3::splat(-1.0), Vec3::splat(1.0));
        let mut steps = 0;
        while terrain.prefetch_step(&mut region) {
            steps += 1; // other work goes here, between the steps
        }
        assert!(region.is_done() && steps > 0);
    }

    #[test]
    fn a_walked_gather_is_the_terrains() {
        let terrain = TriangleTerrain::new(
            vec![
                Vec3::new(-1.0, 0.0, -1.0),
                Vec3::new(1.0, 0.0, -1.0),
                Vec3::new(0.0, 0.0, 1.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let mut region = RegionPrefetch::new(Vec3::splat(-2.0), Vec3::splat(2.0));
        while terrain.prefetch_step(&mut region) {}
        let walked = Walked {
            terrain: &terrain,
            region: Some(&region),
        };
        let (mut a, mut b) = (TrianglePatch::new(), TrianglePatch::new());
        assert!(walked.gather(Vec3::splat(-0.5), Vec3::splat(0.5), &mut a));
        assert!(terrain.gather(Vec3::splat(-0.5), Vec3::splat(0.5), &mut b));
        assert_eq!(a.len(), b.len());
    }
}
