//! [`TriangleTerrain`]: indexed triangles and a flat BVH, with nearest-first traversal.

use alloc::vec::Vec;

use glam::Vec3;

use super::mesh::{Mesh, PreparedRay, PreparedSweep};
use super::query::{BoxSweep, ProfileQuery, Ray, RayHit, SweepHit};
use super::{MAX_PROFILE_SAMPLES, Terrain, TerrainError};

/// One BVH node: 32 bytes. `count == 0`: inner node with children at `first` and `first + 1`;
/// otherwise a leaf holding triangles `first .. first + count`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(crate) struct Node {
    pub(crate) min: Vec3,
    pub(crate) first: u32,
    pub(crate) max: Vec3,
    pub(crate) count: u32,
}

/// Entries kept on the stack before the traversal spills to the heap. Trees deeper than this
/// (only degenerate ones) still traverse correctly; they allocate.
const INLINE_STACK: usize = 64;

/// A traversal stack: inline up to [`INLINE_STACK`] entries, then on the heap. Never overflows.
struct Stack<T: Copy + Default> {
    inline: [T; INLINE_STACK],
    len: usize,
    spill: Vec<T>,
}

impl<T: Copy + Default> Stack<T> {
    #[inline]
    fn new() -> Self {
        Self { inline: [T::default(); INLINE_STACK], len: 0, spill: Vec::new() }
    }
    #[inline]
    fn push(&mut self, v: T) {
        if self.len < INLINE_STACK {
            self.inline[self.len] = v;
        } else {
            self.spill.push(v);
        }
        self.len += 1;
    }
    #[inline]
    fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        if self.len < INLINE_STACK { Some(self.inline[self.len]) } else { self.spill.pop() }
    }
}

/// Static triangle terrain with a bounding volume hierarchy.
///
/// Triangles are stored in BVH order: the triangle indices that hits report refer to
/// [`triangles`](Self::triangles), not to the input order. Degenerate (zero-area) triangles are
/// dropped and counted ([`skipped_degenerate`](Self::skipped_degenerate)).
///
/// Memory: 32 bytes per BVH node, about one node per two triangles with leaves of up to 8.
#[derive(Clone, Debug)]
pub struct TriangleTerrain {
    mesh: Mesh,
    nodes: Vec<Node>,
    depth: usize,
    skipped: usize,
}

impl TriangleTerrain {
    /// Builds the terrain and its BVH (with `obvhs`) from vertices and triangles.
    ///
    /// # Errors
    /// [`TerrainError::NonFiniteVertex`] for a NaN or infinite vertex,
    /// [`TerrainError::IndexOutOfRange`] for an index past the vertices, [`TerrainError::TooLarge`]
    /// past `u32` counts.
    ///
    /// With the `obvhs` feature the BVH is built by `obvhs` (PLOC with reinsertion); without it
    /// (`no_std`), by a simple median split that gives a correct, somewhat slower tree.
    pub fn new(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<Self, TerrainError> {
        let (mesh, skipped) = Mesh::new(vertices, triangles)?;
        Ok(Self::build(mesh, skipped))
    }

    #[cfg(not(feature = "obvhs"))]
    fn build(mesh: Mesh, skipped: usize) -> Self {
        const LEAF: usize = 4;
        let n = mesh.triangles.len();
        if n == 0 {
            return Self { mesh, nodes: Vec::new(), depth: 0, skipped };
        }
        let centroid = |i: u32| mesh.triangle(i as usize).iter().copied().sum::<Vec3>() / 3.0;
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = alloc::vec![Node { min: Vec3::ZERO, first: 0, max: Vec3::ZERO, count: 0 }];
        let mut work = alloc::vec![(0usize, 0usize, n)];
        while let Some((ni, start, end)) = work.pop() {
            let (mut min, mut max) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            let (mut cmin, mut cmax) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            for &t in &order[start..end] {
                for v in mesh.triangle(t as usize) {
                    min = min.min(v);
                    max = max.max(v);
                }
                let c = centroid(t);
                cmin = cmin.min(c);
                cmax = cmax.max(c);
            }
            if end - start <= LEAF {
                nodes[ni] = Node { min, first: start as u32, max, count: (end - start) as u32 };
                continue;
            }
            let extent = cmax - cmin;
            let axis = if extent.x >= extent.y && extent.x >= extent.z { 0 } else if extent.y >= extent.z { 1 } else { 2 };
            let mid = (start + end) / 2;
            order[start..end].select_nth_unstable_by(mid - start, |&a, &b| centroid(a)[axis].total_cmp(&centroid(b)[axis]));
            let first = nodes.len();
            nodes[ni] = Node { min, first: first as u32, max, count: 0 };
            nodes.push(nodes[ni]);
            nodes.push(nodes[ni]);
            work.push((first, start, mid));
            work.push((first + 1, mid, end));
        }
        let triangles = order.iter().map(|&i| mesh.triangles[i as usize]).collect();
        let mesh = Mesh { vertices: mesh.vertices, triangles };
        let depth = tree_depth(&nodes);
        Self { mesh, nodes, depth, skipped }
    }

    #[cfg(feature = "obvhs")]
    fn build(mesh: Mesh, skipped: usize) -> Self {
        use obvhs::BvhBuildParams;
        use obvhs::triangle::Triangle;

        if mesh.triangles.is_empty() {
            return Self { mesh, nodes: Vec::new(), depth: 0, skipped };
        }
        let tris: Vec<Triangle> = (0..mesh.triangles.len())
            .map(|i| {
                let [a, b, c] = mesh.triangle(i);
                Triangle { v0: a.into(), v1: b.into(), v2: c.into() }
            })
            .collect();
        let mut params = BvhBuildParams::fast_build();
        params.max_prims_per_leaf = 8;
        let bvh = obvhs::bvh2::builder::build_bvh2_from_tris(&tris, params, &mut core::time::Duration::default());
        let mut nodes = Vec::with_capacity(bvh.nodes.len());
        let mut order = Vec::with_capacity(mesh.triangles.len());
        for n in &bvh.nodes {
            let (min, max) = (Vec3::from(n.aabb.min), Vec3::from(n.aabb.max));
            if n.prim_count == 0 {
                nodes.push(Node { min, first: n.first_index, max, count: 0 });
            } else {
                let first = order.len() as u32;
                let start = n.first_index as usize;
                order.extend_from_slice(&bvh.primitive_indices[start..start + n.prim_count as usize]);
                nodes.push(Node { min, first, max, count: n.prim_count });
            }
        }
        let triangles = order.iter().map(|&i| mesh.triangles[i as usize]).collect();
        let mesh = Mesh { vertices: mesh.vertices, triangles };
        let depth = tree_depth(&nodes);
        Self { mesh, nodes, depth, skipped }
    }

    /// The vertices, world space.
    #[must_use]
    pub fn vertices(&self) -> &[Vec3] {
        &self.mesh.vertices
    }

    /// The triangles (vertex indices, counter-clockwise front faces) in BVH order.
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.mesh.triangles
    }

    /// The corners of triangle `i`, world space.
    ///
    /// # Panics
    /// If `i` is out of range.
    #[must_use]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        self.mesh.triangle(i)
    }

    /// How many degenerate triangles the input had (dropped).
    #[must_use]
    pub fn skipped_degenerate(&self) -> usize {
        self.skipped
    }

    /// Depth of the BVH (1 for a single leaf, 0 when empty).
    #[must_use]
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Number of BVH nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes the BVH takes beyond the vertex and index data.
    #[must_use]
    pub fn bvh_bytes(&self) -> usize {
        self.nodes.len() * core::mem::size_of::<Node>()
    }

    /// The world-space bounds `(min, max)` of all triangles, or `None` when empty.
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        self.nodes.first().map(|n| (n.min, n.max))
    }

    /// The same triangles, in the same order, answered by brute force: the test oracle.
    #[must_use]
    pub fn to_brute_force(&self) -> super::BruteForceTerrain {
        super::BruteForceTerrain::from_mesh(self.mesh.clone())
    }

    fn leaf(&self, node: &Node) -> core::ops::Range<usize> {
        node.first as usize..(node.first + node.count) as usize
    }
}

fn tree_depth(nodes: &[Node]) -> usize {
    let mut max = 0;
    let mut stack = alloc::vec![(0usize, 1usize)];
    while let Some((i, d)) = stack.pop() {
        max = max.max(d);
        let n = nodes[i];
        if n.count == 0 {
            stack.push((n.first as usize, d + 1));
            stack.push((n.first as usize + 1, d + 1));
        }
    }
    max
}

impl Terrain for TriangleTerrain {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        let q = PreparedSweep::new(sweep)?;
        if self.nodes.is_empty() {
            return Ok(None);
        }
        let mut best: Option<(super::narrow::LocalHit, u32)> = None;
        let mut limit = q.max_distance;
        let mut stack: Stack<(u32, f32)> = Stack::new();
        if let Some(t) = q.enter(self.nodes[0].min, self.nodes[0].max, limit) {
            stack.push((0, t));
        }
        while let Some((i, t)) = stack.pop() {
            if t > limit {
                continue;
            }
            let node = &self.nodes[i as usize];
            if node.count > 0 {
                for tri in self.leaf(node) {
                    if let Some(h) = q.test(&self.mesh.triangle(tri), limit) {
                        if best.is_none_or(|(b, _)| h.toi < b.toi) {
                            limit = h.toi;
                            best = Some((h, tri as u32));
                        }
                    }
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            let ta = q.enter(self.nodes[a as usize].min, self.nodes[a as usize].max, limit);
            let tb = q.enter(self.nodes[b as usize].min, self.nodes[b as usize].max, limit);
            // Push the farther child first so the nearer one is visited first.
            match (ta, tb) {
                (Some(ta), Some(tb)) if ta <= tb => {
                    stack.push((b, tb));
                    stack.push((a, ta));
                }
                (Some(ta), Some(tb)) => {
                    stack.push((a, ta));
                    stack.push((b, tb));
                }
                (Some(ta), None) => stack.push((a, ta)),
                (None, Some(tb)) => stack.push((b, tb)),
                (None, None) => {}
            }
        }
        Ok(best.map(|(h, tri)| SweepHit::from_local(&h, q.origin, tri)))
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        let q = PreparedRay::new(ray)?;
        if self.nodes.is_empty() {
            return Ok(None);
        }
        let mut best: Option<(f32, bool, u32)> = None;
        let mut limit = q.max_distance;
        let mut stack: Stack<(u32, f32)> = Stack::new();
        if let Some(t) = q.enter(self.nodes[0].min, self.nodes[0].max, limit) {
            stack.push((0, t));
        }
        while let Some((i, t)) = stack.pop() {
            if t > limit {
                continue;
            }
            let node = &self.nodes[i as usize];
            if node.count > 0 {
                for tri in self.leaf(node) {
                    if let Some((d, back)) = q.test(&self.mesh.triangle(tri), limit) {
                        if best.is_none_or(|(bd, _, _)| d < bd) {
                            limit = d;
                            best = Some((d, back, tri as u32));
                        }
                    }
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            let ta = q.enter(self.nodes[a as usize].min, self.nodes[a as usize].max, limit);
            let tb = q.enter(self.nodes[b as usize].min, self.nodes[b as usize].max, limit);
            match (ta, tb) {
                (Some(ta), Some(tb)) if ta <= tb => {
                    stack.push((b, tb));
                    stack.push((a, ta));
                }
                (Some(ta), Some(tb)) => {
                    stack.push((a, ta));
                    stack.push((b, tb));
                }
                (Some(ta), None) => stack.push((a, ta)),
                (None, Some(tb)) => stack.push((b, tb)),
                (None, None) => {}
            }
        }
        Ok(best.map(|(d, back, tri)| q.hit(&self.mesh, d, back, tri)))
    }

    fn profile(&self, query: &ProfileQuery, out: &mut [Option<SweepHit>]) -> Result<(), TerrainError> {
        query.validate(out.len())?;
        let n = query.count;
        out[..n].fill(None);
        if self.nodes.is_empty() || n == 0 {
            return Ok(());
        }
        let mut sweeps = [None; MAX_PROFILE_SAMPLES];
        for (i, s) in sweeps.iter_mut().enumerate().take(n) {
            *s = Some(PreparedSweep::new(&query.sweep(i))?);
        }
        let mut best: [Option<(super::narrow::LocalHit, u32)>; MAX_PROFILE_SAMPLES] = [None; MAX_PROFILE_SAMPLES];
        let mut limits = [0.0f32; MAX_PROFILE_SAMPLES];
        for i in 0..n {
            limits[i] = query.max_distance;
        }
        // Which boxes still need a node: bit i set when box i may hit inside it before its best.
        let mask_of = |node: &Node, mask: u32, limits: &[f32; MAX_PROFILE_SAMPLES]| -> u32 {
            let mut out = 0;
            let mut m = mask;
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                if let Some(s) = &sweeps[i] {
                    if s.enter(node.min, node.max, limits[i]).is_some() {
                        out |= 1 << i;
                    }
                }
            }
            out
        };
        let all = if n == 32 { u32::MAX } else { (1u32 << n) - 1 };
        let mut stack: Stack<(u32, u32)> = Stack::new();
        let root_mask = mask_of(&self.nodes[0], all, &limits);
        if root_mask != 0 {
            stack.push((0, root_mask));
        }
        while let Some((i, mask)) = stack.pop() {
            let node = &self.nodes[i as usize];
            // Limits shrink while we traverse: re-check the boxes this node was pushed for.
            let mask = mask_of(node, mask, &limits);
            if mask == 0 {
                continue;
            }
            if node.count > 0 {
                for tri in self.leaf(node) {
                    let corners = self.mesh.triangle(tri);
                    let mut m = mask;
                    while m != 0 {
                        let b = m.trailing_zeros() as usize;
                        m &= m - 1;
                        let Some(s) = &sweeps[b] else { continue };
                        if let Some(h) = s.test(&corners, limits[b]) {
                            if best[b].is_none_or(|(old, _)| h.toi < old.toi) {
                                limits[b] = h.toi;
                                best[b] = Some((h, tri as u32));
                            }
                        }
                    }
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
            // Downward sweeps meet higher nodes first.
            if na.max.y >= nb.max.y {
                stack.push((b, mask));
                stack.push((a, mask));
            } else {
                stack.push((a, mask));
                stack.push((b, mask));
            }
        }
        for i in 0..n {
            if let (Some((h, tri)), Some(s)) = (best[i], &sweeps[i]) {
                out[i] = Some(SweepHit::from_local(&h, s.origin, tri));
            }
        }
        Ok(())
    }
}
