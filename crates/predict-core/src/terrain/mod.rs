//! Terrain queries: exact box sweeps, rays and batched vertical profiles over static triangles.
//!
//! [`TriangleTerrain`] holds indexed triangles and a flat BVH (built with `obvhs` when that
//! feature is on); its traversal is this crate's own `no_std` code, nearest-first with a shrinking
//! interval. (The `internals` feature adds `BruteForceTerrain`, which answers the same queries by
//! testing every triangle: the oracle the tests hold the BVH to.)
//!
//! Narrow phases are exact: a vertical sweep of a yaw-rotated box takes the highest point of each
//! triangle over the box's footprint; a flat box (no height: a tilted sole) moving straight down
//! does the same in a frame where it is level; any other sweep runs a separating-axis continuous
//! test (13 axes). The batched queries ([`Terrain::profile`], [`Terrain::profile_times`],
//! [`Terrain::cast_rays_down`]) answer several sweeps or rays in one traversal, each exactly as
//! its one-at-a-time form would. Where several triangles are met at exactly the same time (a
//! box over level ground, a ray down a shared vertex), every query reports the one of the
//! lowest index in the terrain's own order, whatever order its traversal meets them in: a
//! [`TriangleTerrain`] gives exactly what testing every triangle gives.
//!
//! A terrain of the game's own (a physics engine's scene queries) implements [`Terrain`]'s two
//! required queries, [`Terrain::sweep_box`] and [`Terrain::cast_ray`]; the batched ones have
//! defaults that ask those.
//!
//! ```
//! use predict_core::glam::Vec3;
//! use predict_core::terrain::{BoxSweep, ProfileQuery, Terrain, TriangleTerrain};
//!
//! // A 10 m square of flat ground at y = 0.
//! let vertices = vec![Vec3::new(-5.0, 0.0, -5.0), Vec3::new(-5.0, 0.0, 5.0), Vec3::new(5.0, 0.0, 5.0), Vec3::new(5.0, 0.0, -5.0)];
//! let terrain = TriangleTerrain::new(vertices, vec![[0, 1, 2], [0, 2, 3]])?;
//! // A foot box 0.12 × 0.1 × 0.26 m, yawed 30°, from 0.5 m up, 1 m down.
//! let sweep = BoxSweep::vertical(Vec3::new(1.0, 0.5, 2.0), Vec3::new(0.06, 0.05, 0.13), 0.52, 1.0);
//! let hit = terrain.sweep_box(&sweep)?.expect("the ground is under the box");
//! assert!((hit.time_of_impact - 0.45).abs() < 1e-5);
//! assert!(hit.status.is_clear());
//!
//! // Three rays straight down, 2 m long, in one traversal; the last starts past the ground's edge.
//! let origins = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(2.0, 0.5, -1.0), Vec3::new(6.0, 1.0, 0.0)];
//! let mut hits = [None; 3];
//! terrain.cast_rays_down(&origins, 2.0, &mut hits)?;
//! assert_eq!(hits.map(|h| h.map(|h| h.distance)), [Some(1.0), Some(0.5), None]);
//!
//! // Five foot boxes from (0, 0.3, 0) to (0, 0.3, 1), swept down together: times of impact only.
//! // Their reach falls from 1 m for the first to 0.2 m for the last (1, 0.8, 0.6, 0.4, 0.2 m),
//! // so the last stops 5 cm short of the ground.
//! let query = ProfileQuery {
//!     start: Vec3::new(0.0, 0.3, 0.0),
//!     end: Vec3::new(0.0, 0.3, 1.0),
//!     count: 5,
//!     half_extents: Vec3::new(0.06, 0.05, 0.13),
//!     yaw: 0.0,
//!     max_distance: 1.0,
//!     max_distance_last: 0.2,
//! };
//! let mut times = [None; 5];
//! terrain.profile_times(&query, &mut times)?;
//! assert!(times[..4].iter().all(|h| h.is_some_and(|h| (h.time_of_impact - 0.25).abs() < 1e-6)));
//! assert!(times[4].is_none());
//! # Ok::<(), predict_core::terrain::TerrainError>(())
//! ```

// The oracle, the patch and the walks are public with the `internals` feature only (for this
// workspace's tests and benchmarks); without it their `pub` items are the crate's own.
#[cfg(any(test, feature = "internals"))]
mod brute;
mod bvh;
#[cfg(feature = "gltf")]
mod gltf_load;
mod mesh;
mod narrow;
#[cfg_attr(not(feature = "internals"), allow(unreachable_pub))]
mod patch;
#[cfg_attr(not(feature = "internals"), allow(unreachable_pub))]
mod prefetch;
mod query;

use core::fmt;

use glam::Vec3;

#[cfg(feature = "internals")]
pub use brute::BruteForceTerrain;
#[cfg(all(test, not(feature = "internals")))]
pub(crate) use brute::BruteForceTerrain;
pub use bvh::TriangleTerrain;
#[cfg(feature = "gltf")]
#[doc(hidden)]
pub use gltf_load::parse_gltf;
#[cfg(feature = "gltf")]
pub use gltf_load::{
    GltfTerrainError, gltf_triangles, gltf_triangles_from_slice, load_gltf_terrain,
    load_gltf_terrain_from_slice,
};
#[cfg(not(feature = "internals"))]
pub(crate) use patch::TrianglePatch;
#[cfg(feature = "internals")]
pub use patch::{PATCH_TRIANGLES, TrianglePatch};
#[cfg(feature = "internals")]
pub use prefetch::{PREFETCH_FRONTIER, REGION_LEAVES, RegionPrefetch, Walked};
#[cfg(not(feature = "internals"))]
pub(crate) use prefetch::{PREFETCH_FRONTIER, REGION_LEAVES, RegionPrefetch, Walked};
pub use query::{
    BoxSweep, HitStatus, MAX_PROFILE_SAMPLES, MAX_RAY_BATCH, ProfileHit, ProfileQuery, Ray, RayHit,
    SweepHit,
};

/// Static triangle terrain that answers the predictor's queries.
pub trait Terrain {
    /// The first contact of a box moving along a direction, or `Ok(None)` if it touches nothing
    /// within the sweep's distance.
    ///
    /// # Errors
    /// [`TerrainError`] for a query with non-finite numbers, a negative size or a zero direction.
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError>;

    /// As [`sweep_box`](Self::sweep_box), with the hit's time of impact, status and triangle
    /// only: what a caller that needs how far the box moves asks (the predictor, dropping a
    /// tilted sole onto the ground). A terrain may answer it faster by not working out the
    /// contact point and normal; the default asks `sweep_box` and keeps those three.
    ///
    /// # Errors
    /// As [`sweep_box`](Self::sweep_box).
    fn sweep_box_time(&self, sweep: &BoxSweep) -> Result<Option<ProfileHit>, TerrainError> {
        Ok(self.sweep_box(sweep)?.map(|h| ProfileHit::from(&h)))
    }

    /// The first triangle a ray meets within its length (both faces count).
    ///
    /// # Errors
    /// [`TerrainError`] for a ray with non-finite numbers or a zero direction.
    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError>;

    /// The downward sweeps of `query.count` foot boxes spaced evenly from `query.start` to
    /// `query.end` (both included), each [`ProfileQuery::sweep`]; hit `i` goes to `out[i]`.
    /// The default sweeps them one by one; a terrain may answer them in one traversal.
    ///
    /// # Errors
    /// [`TerrainError`] for a bad query, or `out` shorter than `query.count`.
    fn profile(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<SweepHit>],
    ) -> Result<(), TerrainError> {
        query.validate(out.len())?;
        for (i, o) in out.iter_mut().enumerate().take(query.count) {
            *o = self.sweep_box(&query.sweep(i))?;
        }
        Ok(())
    }

    /// Rays straight down (−Y) from each of `origins`, `max_distance` long, in one traversal:
    /// what [`cast_ray`](Self::cast_ray) gives for each, into `out[i]`. The default casts them
    /// one by one.
    ///
    /// # Errors
    /// [`TerrainError`] for a non-finite origin or a bad distance, more than [`MAX_RAY_BATCH`]
    /// origins, or `out` shorter than `origins`.
    fn cast_rays_down(
        &self,
        origins: &[Vec3],
        max_distance: f32,
        out: &mut [Option<RayHit>],
    ) -> Result<(), TerrainError> {
        query::validate_ray_batch(origins, max_distance, out.len())?;
        for (o, &origin) in out.iter_mut().zip(origins) {
            *o = self.cast_ray(&Ray::new(origin, Vec3::NEG_Y, max_distance))?;
        }
        Ok(())
    }

    // The four methods below are the predictor's fast path through a `TriangleTerrain`'s tree
    // (their types are public only with the `internals` feature): hidden, and each with a
    // default that any other terrain keeps.

    /// Copies every triangle whose bounds meet the box `min..=max` (grown by a hair) into
    /// `patch`, which then answers the sweeps and downward rays that box covers exactly as this
    /// terrain would (`TrianglePatch`), for several queries at one spot from one walk of the
    /// tree. `false` (the patch left covering nothing) when more triangles meet the box than a
    /// patch holds, or when the terrain does not gather (the default): ask the terrain itself.
    #[doc(hidden)]
    fn gather(&self, min: Vec3, max: Vec3, patch: &mut TrianglePatch) -> bool {
        let _ = (min, max);
        patch.abandon();
        false
    }

    /// One step of loading `region` into cache (`RegionPrefetch`): `true` while steps are
    /// left. It must change no value and no query's answer; the default loads nothing and ends
    /// the walk.
    #[doc(hidden)]
    fn prefetch_step(&self, region: &mut RegionPrefetch) -> bool {
        region.finish();
        false
    }

    /// `gather`, where `region` is a walk of this terrain
    /// (`prefetch_step`) that may cover the box: a terrain that knows
    /// the leaves its walk met may read them instead of its tree. The same patch either way;
    /// the default ignores `region`.
    #[doc(hidden)]
    fn gather_in(
        &self,
        region: &RegionPrefetch,
        min: Vec3,
        max: Vec3,
        patch: &mut TrianglePatch,
    ) -> bool {
        let _ = region;
        self.gather(min, max, patch)
    }

    /// `profile_times`, where `region` is a walk of this terrain that may cover the query, as
    /// `gather_in`. The same hits either way; the default ignores `region`.
    ///
    /// # Errors
    /// As `profile`.
    #[doc(hidden)]
    fn profile_times_in(
        &self,
        region: &RegionPrefetch,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        let _ = region;
        self.profile_times(query, out)
    }

    /// As [`profile`](Self::profile), with each hit's time of impact, status and triangle only:
    /// what the predictor's transition points need. A terrain may answer it faster by not
    /// working out contact points and normals; the default asks `profile` and keeps those.
    ///
    /// # Errors
    /// As [`profile`](Self::profile).
    fn profile_times(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        query.validate(out.len())?;
        let mut full = [None; MAX_PROFILE_SAMPLES];
        self.profile(query, &mut full)?;
        for (o, h) in out.iter_mut().zip(&full).take(query.count) {
            *o = h.map(|h| ProfileHit::from(&h));
        }
        Ok(())
    }
}

/// Why a terrain or a query was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum TerrainError {
    /// Vertex `index` has a NaN or infinite coordinate.
    NonFiniteVertex {
        /// Index of the vertex.
        index: usize,
    },
    /// Triangle `triangle` refers to a vertex that does not exist.
    IndexOutOfRange {
        /// Index of the triangle.
        triangle: usize,
    },
    /// More triangles or vertices than a `u32` can index.
    TooLarge,
    /// A query field is NaN or infinite; the field is named.
    NonFiniteQuery(&'static str),
    /// A query size or distance is negative; the field is named.
    NegativeQuery(&'static str),
    /// A query direction is zero.
    ZeroDirection,
    /// A profile or a ray batch asks for more samples than it may ([`MAX_PROFILE_SAMPLES`],
    /// [`MAX_RAY_BATCH`]) or than `out` holds.
    TooManySamples {
        /// Samples asked for.
        count: usize,
        /// Samples that fit.
        capacity: usize,
    },
}

impl fmt::Display for TerrainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NonFiniteVertex { index } => write!(f, "terrain vertex {index} is not finite"),
            Self::IndexOutOfRange { triangle } => {
                write!(f, "terrain triangle {triangle} indexes a missing vertex")
            }
            Self::TooLarge => {
                f.write_str("terrain has more vertices or triangles than a u32 indexes")
            }
            Self::NonFiniteQuery(field) => write!(f, "query field `{field}` is not finite"),
            Self::NegativeQuery(field) => write!(f, "query field `{field}` is negative"),
            Self::ZeroDirection => f.write_str("query direction is zero"),
            Self::TooManySamples { count, capacity } => {
                write!(f, "query asks for {count} samples, {capacity} fit")
            }
        }
    }
}

impl core::error::Error for TerrainError {}
