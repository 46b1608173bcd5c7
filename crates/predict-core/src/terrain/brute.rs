//! The brute-force oracle: every query tests every triangle.

use alloc::vec::Vec;

use glam::Vec3;

use super::mesh::{Mesh, PreparedRay, PreparedSweep};
use super::narrow::LocalHit;
use super::query::{BoxSweep, ProfileHit, Ray, RayHit, SweepHit};
use super::{Terrain, TerrainError};

/// Triangles without any acceleration structure. Slow, simple and exact: the oracle that the
/// BVH terrain is tested against. Hits report triangle indices in input order (degenerate
/// triangles dropped).
#[derive(Clone, Debug)]
pub struct BruteForceTerrain {
    mesh: Mesh,
}

impl BruteForceTerrain {
    /// Validates the input as [`TriangleTerrain::new`](super::TriangleTerrain::new) does.
    ///
    /// # Errors
    /// As [`TriangleTerrain::new`](super::TriangleTerrain::new).
    pub fn new(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<Self, TerrainError> {
        Ok(Self {
            mesh: Mesh::new(vertices, triangles)?.0,
        })
    }

    pub(crate) fn from_mesh(mesh: Mesh) -> Self {
        Self { mesh }
    }
}

impl BruteForceTerrain {
    /// A sweep's first hit by its time, over every triangle, handed to `finish` (which completes
    /// it with `complete` or `complete_time`).
    #[inline]
    fn search<R>(
        &self,
        sweep: &BoxSweep,
        finish: impl FnOnce(&PreparedSweep, Option<(LocalHit, u32)>) -> R,
    ) -> Result<R, TerrainError> {
        let q = PreparedSweep::new(sweep)?;
        let (mut best, mut limit) = (None, q.max_distance);
        q.nearest_in(
            &self.mesh,
            0..self.mesh.triangles.len(),
            &mut limit,
            &mut best,
        );
        Ok(finish(&q, best))
    }
}

impl Terrain for BruteForceTerrain {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        self.search(sweep, |q, best| {
            let best = q.complete(&self.mesh, best);
            best.map(|(h, tri)| SweepHit::from_local(&h, q.origin, tri))
        })
    }

    fn sweep_box_time(&self, sweep: &BoxSweep) -> Result<Option<ProfileHit>, TerrainError> {
        self.search(sweep, |q, best| q.complete_time(&self.mesh, best))
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        let q = PreparedRay::new(ray)?;
        let (mut best, mut limit) = (None, q.max_distance);
        q.nearest_in(
            &self.mesh,
            0..self.mesh.triangles.len(),
            &mut limit,
            &mut best,
        );
        Ok(best.map(|(d, back, tri)| q.hit(&self.mesh, d, back, tri)))
    }
}
