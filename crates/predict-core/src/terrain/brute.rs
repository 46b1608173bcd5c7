//! The brute-force oracle: every query tests every triangle.

use alloc::vec::Vec;

use glam::Vec3;

use super::mesh::{Mesh, PreparedRay, PreparedSweep};
use super::query::{BoxSweep, ProfileQuery, Ray, RayHit, SweepHit};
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

impl Terrain for BruteForceTerrain {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        let q = PreparedSweep::new(sweep)?;
        let mut best: Option<SweepHit> = None;
        let mut limit = q.max_distance;
        for i in 0..self.mesh.triangles.len() {
            if let Some(h) = q.test(&self.mesh.triangle(i), limit)
                && best.is_none_or(|b| h.toi < b.time_of_impact)
            {
                limit = h.toi;
                best = Some(SweepHit::from_local(&h, q.origin, i as u32));
            }
        }
        Ok(best)
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        let q = PreparedRay::new(ray)?;
        let mut best: Option<(f32, bool, u32)> = None;
        let mut limit = q.max_distance;
        for i in 0..self.mesh.triangles.len() {
            if let Some((d, back)) = q.test(&self.mesh.triangle(i), limit)
                && best.is_none_or(|(bd, _, _)| d < bd)
            {
                limit = d;
                best = Some((d, back, i as u32));
            }
        }
        Ok(best.map(|(d, back, tri)| q.hit(&self.mesh, d, back, tri)))
    }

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
}
