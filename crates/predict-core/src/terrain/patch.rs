//! A terrain's triangles around one spot, gathered once for several queries there.

use glam::{Vec3, Vec4};

use super::TerrainError;
use super::mesh::{PreparedSweep, Triangles, ray_hit};
use super::narrow;
use super::query::{BoxSweep, MAX_RAY_BATCH, ProfileHit, RayHit, SweepHit, validate_ray_batch};

/// Most triangles a [`TrianglePatch`] holds.
pub const PATCH_TRIANGLES: usize = 64;

/// Every triangle of a terrain whose bounds meet a box, copied out of it by
/// [`Terrain::gather`](super::Terrain::gather), so that several queries within that box (a
/// landing's sweep and the rays that rest the sole) are answered without walking the terrain's
/// tree again. A query the box covers gets exactly the terrain's answer (the same hit of equal
/// times too: the lowest triangle index); one it does not cover gets `None`, for the caller to
/// ask the terrain. Fixed size, no allocation.
#[derive(Clone, Debug)]
pub struct TrianglePatch {
    corners: [[Vec3; 3]; PATCH_TRIANGLES],
    /// Each triangle's index in the terrain, ascending.
    index: [u32; PATCH_TRIANGLES],
    len: usize,
    min: Vec3,
    max: Vec3,
}

impl Default for TrianglePatch {
    fn default() -> Self {
        Self::new()
    }
}

impl Triangles for TrianglePatch {
    #[inline]
    fn corners(&self, i: usize) -> [Vec3; 3] {
        self.corners[i]
    }
}

impl TrianglePatch {
    /// An empty patch that covers nothing.
    #[must_use]
    pub fn new() -> Self {
        Self {
            corners: [[Vec3::ZERO; 3]; PATCH_TRIANGLES],
            index: [0; PATCH_TRIANGLES],
            len: 0,
            min: Vec3::INFINITY,
            max: Vec3::NEG_INFINITY,
        }
    }

    /// How many triangles it holds.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds no triangle.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Empties the patch for the box `min..=max` (a terrain's `gather` then pushes into it).
    pub(crate) fn start(&mut self, min: Vec3, max: Vec3) {
        (self.len, self.min, self.max) = (0, min, max);
    }

    /// Empties the patch and makes it cover nothing (a gather that could not finish).
    pub(crate) fn abandon(&mut self) {
        self.start(Vec3::INFINITY, Vec3::NEG_INFINITY);
    }

    /// Adds triangle `index` of the terrain when `keep`, without a branch on it (the slot past
    /// the last is written either way); `false` only when `keep` and the patch is full.
    #[inline]
    pub(crate) fn push_if(&mut self, keep: bool, corners: [Vec3; 3], index: u32) -> bool {
        if self.len == PATCH_TRIANGLES {
            return !keep;
        }
        self.corners[self.len] = corners;
        self.index[self.len] = index;
        self.len += usize::from(keep);
        true
    }

    /// Puts the triangles in the terrain's order (queries keep the lowest index of equal hits,
    /// and work in the patch's own order).
    pub(crate) fn finish(&mut self) {
        for i in 1..self.len {
            let mut j = i;
            while j > 0 && self.index[j - 1] > self.index[j] {
                self.index.swap(j - 1, j);
                self.corners.swap(j - 1, j);
                j -= 1;
            }
        }
    }

    /// Whether the box `lo..=hi` lies within the patch's.
    fn covers(&self, lo: Vec3, hi: Vec3) -> bool {
        lo.cmpge(self.min).all() && hi.cmple(self.max).all()
    }

    /// [`Terrain::sweep_box`](super::Terrain::sweep_box) from the patch, or `None` when the
    /// sweep reaches past the patch's box.
    ///
    /// # Errors
    /// As the terrain's (inside the `Some`).
    pub fn sweep_box(&self, sweep: &BoxSweep) -> Option<Result<Option<SweepHit>, TerrainError>> {
        self.search(sweep, |q, best| {
            q.complete(self, best)
                .map(|(h, slot)| SweepHit::from_local(&h, q.origin, self.index[slot as usize]))
        })
    }

    /// [`Terrain::sweep_box_time`](super::Terrain::sweep_box_time) from the patch, or `None`
    /// when the sweep reaches past the patch's box.
    ///
    /// # Errors
    /// As the terrain's (inside the `Some`).
    pub fn sweep_box_time(
        &self,
        sweep: &BoxSweep,
    ) -> Option<Result<Option<ProfileHit>, TerrainError>> {
        self.search(sweep, |q, best| {
            q.complete_time(self, best).map(|h| ProfileHit {
                triangle: self.index[h.triangle as usize],
                ..h
            })
        })
    }

    /// A sweep's first hit by its time over the patch's triangles (numbered by slot, not by the
    /// terrain's index), handed to `finish`; `None` when the sweep reaches past the patch's box.
    #[inline]
    fn search<R>(
        &self,
        sweep: &BoxSweep,
        finish: impl FnOnce(&PreparedSweep, Option<(narrow::LocalHit, u32)>) -> R,
    ) -> Option<Result<R, TerrainError>> {
        let q = match PreparedSweep::new(sweep) {
            Ok(q) => q,
            Err(e) => return Some(Err(e)),
        };
        let (lo, hi) = q.swept_bounds();
        if !self.covers(lo, hi) {
            return None;
        }
        let (mut best, mut limit) = (None, q.max_distance);
        q.nearest_in(self, 0..self.len, &mut limit, &mut best);
        Some(Ok(finish(&q, best)))
    }

    /// [`Terrain::cast_rays_down`](super::Terrain::cast_rays_down) from the patch, or `None`
    /// when a ray reaches past the patch's box.
    ///
    /// # Errors
    /// As the terrain's (inside the `Some`).
    pub fn cast_rays_down(
        &self,
        origins: &[Vec3],
        max_distance: f32,
        out: &mut [Option<RayHit>],
    ) -> Option<Result<(), TerrainError>> {
        if let Err(e) = validate_ray_batch(origins, max_distance, out.len()) {
            return Some(Err(e));
        }
        let down = Vec3::Y * max_distance;
        if !origins.iter().all(|&o| self.covers(o - down, o)) {
            return None;
        }
        // The rays four to a group of lanes, each lane its own ray with its own reach (its best
        // hit's distance once it has one): the same tests in the same arithmetic as one ray at
        // a time, but a triangle's pairs pass or fail as bits, not as branches each (which of
        // them pass is data no predictor learns: a crowd's lift-off has no history of it).
        let k = origins.len();
        const GROUPS: usize = MAX_RAY_BATCH / 4;
        let groups = k.div_ceil(4);
        let lanes = |f: &dyn Fn(&Vec3) -> f32| {
            let mut out = [Vec4::ZERO; GROUPS];
            for (r, o) in origins.iter().enumerate() {
                out[r / 4][r % 4] = f(o);
            }
            out
        };
        let (ox, oy, oz) = (lanes(&|o| o.x), lanes(&|o| o.y), lanes(&|o| o.z));
        // Lanes past the last ray: a reach below zero, which no distance meets.
        let mut limits = [Vec4::splat(-1.0); GROUPS];
        for r in 0..k {
            limits[r / 4][r % 4] = max_distance;
        }
        // Each ray's best: its slot (as a float: slots are small) and whether it is a back face.
        let mut slots = [Vec4::splat(-1.0); GROUPS];
        let mut backs = [Vec4::ZERO; GROUPS];
        let grow = 1e-4;
        for slot in 0..self.len {
            let c = self.corners[slot];
            let Some(tri) = narrow::down_tri(&c) else {
                continue; // vertical: no ray straight down meets it (as `cast_ray` finds)
            };
            let (lo, hi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
            let splat = Vec4::splat;
            let back = splat(if tri.back_face() { 1.0 } else { 0.0 });
            for g in 0..groups {
                let (x, y, z, limit) = (ox[g], oy[g], oz[g], limits[g]);
                // Off the triangle's bounds (a hair of slack: the exact test decides).
                let off = x.cmplt(splat(lo.x - grow))
                    | x.cmpgt(splat(hi.x + grow))
                    | z.cmplt(splat(lo.z - grow))
                    | z.cmpgt(splat(hi.z + grow))
                    | (y + splat(grow)).cmplt(splat(lo.y))
                    | (y - limit - splat(grow)).cmpgt(splat(hi.y));
                let (hit, d) = tri.ray_down_lanes(x, y, z, limit);
                // A hit no farther than the reach is nearer than the best (equal only to a
                // lower slot's, which keeps it): `first` of (distance, slot).
                let take = hit & !off & (d.cmplt(limit) | slots[g].cmplt(Vec4::ZERO));
                limits[g] = Vec4::select(take, d, limit);
                slots[g] = Vec4::select(take, splat(slot as f32), slots[g]);
                backs[g] = Vec4::select(take, back, backs[g]);
            }
        }
        // The batch is validated: each hit straight from its ray's origin (`NEG_Y` is a unit
        // direction already, as the ray's validation would leave it).
        for r in 0..k {
            let (g, l) = (r / 4, r % 4);
            out[r] = (slots[g][l] >= 0.0).then(|| {
                let (d, back, slot) = (limits[g][l], backs[g][l] > 0.0, slots[g][l] as u32);
                RayHit {
                    triangle: self.index[slot as usize],
                    ..ray_hit(self, origins[r], Vec3::NEG_Y, d, back, slot)
                }
            });
        }
        Some(Ok(()))
    }
}
