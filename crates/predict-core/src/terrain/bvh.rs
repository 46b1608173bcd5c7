//! [`TriangleTerrain`]: indexed triangles and a flat BVH, with nearest-first traversal.

use alloc::vec::Vec;

use glam::{Vec3, Vec3A, Vec4};

use super::mesh::{Mesh, PreparedRay, PreparedSweep};
use super::query::{BoxSweep, HitStatus, ProfileHit, ProfileQuery, Ray, RayHit, SweepHit};
use super::{MAX_PROFILE_SAMPLES, MAX_RAY_BATCH, Terrain, TerrainError};
use crate::math::{max, min};

/// One BVH node: 32 bytes. `count == 0`: inner node whose children (two to four) fill quad
/// `first` from its first slot; [`EMPTY`]: an unused slot; otherwise a leaf holding triangles
/// `first .. first + count`. (A build first makes a binary tree of these, children at `first`
/// and `first + 1`, which [`widen`] then collapses into quads.)
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(crate) struct Node {
    pub(crate) min: Vec3,
    pub(crate) first: u32,
    pub(crate) max: Vec3,
    pub(crate) count: u32,
}

/// The children of one inner node of the 4-wide tree, side by side: 128 bytes, two cache
/// lines. A traversal reads all of a node's children's bounds together and waits on half as many
/// dependent node reads as in a binary tree. The root sits alone in the first quad.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Quad([Node; 4]);

/// Slots of a profile's per-box arrays: its boxes, and room for the last block of four lanes
/// to read past them.
const LANES: usize = MAX_PROFILE_SAMPLES + 3;

/// `count` of a quad's unused slot.
const EMPTY: u32 = u32::MAX;

/// An unused slot: empty bounds (no overlap test meets them) and [`EMPTY`].
const EMPTY_NODE: Node = Node {
    min: Vec3::INFINITY,
    first: 0,
    max: Vec3::NEG_INFINITY,
    count: EMPTY,
};

/// Sorts a handful of `(node, key)` entries by key, ascending, keeping equal keys in order.
#[inline]
fn sort_by_key(v: &mut [(u32, f32)]) {
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && v[j - 1].1 > v[j].1 {
            v.swap(j - 1, j);
            j -= 1;
        }
    }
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
        Self {
            inline: [T::default(); INLINE_STACK],
            len: 0,
            spill: Vec::new(),
        }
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
        if self.len < INLINE_STACK {
            Some(self.inline[self.len])
        } else {
            self.spill.pop()
        }
    }
}

/// Static triangle terrain with a bounding volume hierarchy.
///
/// Triangles are stored in BVH order: the triangle indices that hits report refer to
/// [`triangles`](Self::triangles), not to the input order. Degenerate triangles (zero area, or an
/// area past `f32`'s range) and triangles with a corner past [`MAX_COORDINATE`](crate::MAX_COORDINATE)
/// are dropped and counted ([`skipped_degenerate`](Self::skipped_degenerate)).
///
/// Memory: a 4-wide BVH, 128 bytes per inner node (its children), leaves of up to 8 triangles.
#[derive(Clone, Debug)]
pub struct TriangleTerrain {
    mesh: Mesh,
    /// Node `i` is `nodes[i / 4].0[i % 4]`; node 0 is the root (the rest of the first quad is
    /// unused), and an inner node's children share one quad.
    nodes: Vec<Quad>,
    node_count: usize,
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
            return Self {
                mesh,
                nodes: Vec::new(),
                node_count: 0,
                depth: 0,
                skipped,
            };
        }
        let centroid = |i: u32| mesh.triangle(i as usize).iter().copied().sum::<Vec3>() / 3.0;
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = alloc::vec![Node {
            min: Vec3::ZERO,
            first: 0,
            max: Vec3::ZERO,
            count: 0
        }];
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
                nodes[ni] = Node {
                    min,
                    first: start as u32,
                    max,
                    count: (end - start) as u32,
                };
                continue;
            }
            let extent = cmax - cmin;
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let mid = (start + end) / 2;
            order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
                centroid(a)[axis].total_cmp(&centroid(b)[axis])
            });
            let first = nodes.len();
            nodes[ni] = Node {
                min,
                first: first as u32,
                max,
                count: 0,
            };
            nodes.push(nodes[ni]);
            nodes.push(nodes[ni]);
            work.push((first, start, mid));
            work.push((first + 1, mid, end));
        }
        let (nodes, mesh) = relayout(&nodes, &order, mesh);
        Self::from_nodes(nodes, mesh, skipped)
    }

    /// Builds with `obvhs` (PLOC, reinsertion, leaf collapse: its `fast_build` steps).
    ///
    /// Values cross into `obvhs` as plain arrays: it accepts glam `>=0.33, <0.35`, and a fresh
    /// resolution may give it another glam than this crate's, so no glam type of ours is handed
    /// to it or taken from it. Its steps are called here rather than through its
    /// `build_bvh2_from_tris` helper, which in debug builds validates the tree recursively and
    /// overflows the stack on the deep trees of degenerate input (thousands of coincident
    /// triangles); the tree is the same.
    #[cfg(feature = "obvhs")]
    fn build(mesh: Mesh, skipped: usize) -> Self {
        use obvhs::BvhBuildParams;
        use obvhs::bvh2::leaf_collapser::collapse;
        use obvhs::bvh2::reinsertion::ReinsertionOptimizer;
        use obvhs::ploc::PlocBuilder;
        use obvhs::triangle::Triangle;

        if mesh.triangles.is_empty() {
            return Self {
                mesh,
                nodes: Vec::new(),
                node_count: 0,
                depth: 0,
                skipped,
            };
        }
        let tris: Vec<Triangle> = (0..mesh.triangles.len())
            .map(|i| {
                let [a, b, c] = mesh.triangle(i);
                Triangle {
                    v0: a.to_array().into(),
                    v1: b.to_array().into(),
                    v2: c.to_array().into(),
                }
            })
            .collect();
        let mut params = BvhBuildParams::fast_build();
        params.max_prims_per_leaf = 8;
        let mut bvh = PlocBuilder::with_capacity(tris.len()).build(
            params.ploc_search_distance,
            &tris,
            (0..tris.len() as u32).collect(),
            params.sort_precision,
            params.search_depth_threshold,
        );
        let mut reinsertion = ReinsertionOptimizer::default();
        reinsertion.run(&mut bvh, params.reinsertion_batch_ratio, None);
        collapse(
            &mut bvh,
            params.max_prims_per_leaf.clamp(1, 255),
            params.collapse_traversal_cost,
        );
        reinsertion.run(
            &mut bvh,
            params.reinsertion_batch_ratio
                * params.post_collapse_reinsertion_batch_ratio_multiplier,
            None,
        );
        let nodes: Vec<Node> = bvh
            .nodes
            .iter()
            .map(|n| Node {
                min: Vec3::from_array(n.aabb.min.to_array()),
                first: n.first_index,
                max: Vec3::from_array(n.aabb.max.to_array()),
                count: n.prim_count,
            })
            .collect();
        let (nodes, mesh) = relayout(&nodes, &bvh.primitive_indices, mesh);
        Self::from_nodes(nodes, mesh, skipped)
    }

    fn from_nodes(nodes: Vec<Node>, mesh: Mesh, skipped: usize) -> Self {
        let (quads, node_count, depth) = widen(&nodes);
        Self {
            mesh,
            nodes: quads,
            node_count,
            depth,
            skipped,
        }
    }

    #[inline]
    fn node(&self, i: u32) -> &Node {
        &self.nodes[(i >> 2) as usize].0[(i & 3) as usize]
    }

    /// Pushes the children of inner node `node` that `visit` keeps, the lowest first, so that
    /// the highest (what a downward query meets first) is popped first; of equal heights, the
    /// first in slot order.
    #[inline]
    fn push_highest_last(
        &self,
        node: &Node,
        visit: impl Fn(&Node) -> bool,
        stack: &mut Stack<u32>,
    ) {
        let mut kids = [(0u32, 0.0f32); 4];
        let mut h = 0;
        for (c, child) in self.children(node).rev() {
            if visit(child) {
                kids[h] = (c, child.max.y);
                h += 1;
            }
        }
        sort_by_key(&mut kids[..h]);
        for &(c, _) in &kids[..h] {
            stack.push(c);
            self.touch(c);
        }
    }

    /// Starts loading what visiting node `i` will read (both lines of its children's quad, or
    /// its leaf's triangles and their corners, through the first and last triangle), so that
    /// the misses of the nodes pushed together overlap instead of each waiting until its node
    /// is popped. Plain loads: the values are thrown away.
    #[inline(always)]
    fn touch(&self, i: u32) {
        let node = self.node(i);
        let v = if node.count > 0 {
            // The first and last triangles: their indices span the leaf's (a line or two), and
            // their corners, in first-use order, the lines most of its vertices sit in.
            let v = &self.mesh.vertices;
            let t = &self.mesh.triangles[self.leaf(node)];
            let corners = |[a, b, c]: [u32; 3]| v[a as usize].y + v[b as usize].y + v[c as usize].y;
            corners(t[0]) + corners(t[t.len() - 1])
        } else {
            let quad = &self.nodes[node.first as usize].0;
            quad[0].min.x + quad[2].min.x
        };
        core::hint::black_box(v);
    }

    /// The children of inner node `node`, with their node indices, in slot order.
    #[inline]
    fn children(&self, node: &Node) -> impl DoubleEndedIterator<Item = (u32, &Node)> {
        let base = node.first << 2;
        let quad = &self.nodes[node.first as usize].0;
        let n = quad.iter().take_while(|c| c.count != EMPTY).count();
        quad[..n]
            .iter()
            .enumerate()
            .map(move |(k, c)| (base + k as u32, c))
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

    /// How many degenerate or out-of-range triangles the input had (dropped).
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
        self.node_count
    }

    /// Bytes the BVH takes beyond the vertex and index data.
    #[must_use]
    pub fn bvh_bytes(&self) -> usize {
        self.nodes.len() * core::mem::size_of::<Quad>()
    }

    /// The world-space bounds `(min, max)` of all triangles, or `None` when empty.
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        self.nodes.first().map(|p| (p.0[0].min, p.0[0].max))
    }

    /// The same triangles, in the same order, answered by brute force: the test oracle.
    #[cfg(any(test, feature = "internals"))]
    #[must_use]
    pub fn to_brute_force(&self) -> super::BruteForceTerrain {
        super::BruteForceTerrain::from_mesh(self.mesh.clone())
    }

    /// Nearest-first traversal with a shrinking interval: `enter` gives a node's entry distance
    /// within the current limit (or `None` to skip it), `leaf` tests a leaf's triangles and
    /// lowers the limit when it finds something nearer.
    #[inline]
    fn nearest_first<const TOUCH: bool>(
        &self,
        mut limit: f32,
        enter: impl Fn(&Node, f32) -> Option<f32>,
        mut leaf: impl FnMut(core::ops::Range<usize>, &mut f32),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack: Stack<(u32, f32)> = Stack::new();
        if let Some(t) = enter(self.node(0), limit) {
            stack.push((0, t));
        }
        while let Some((i, t)) = stack.pop() {
            if t > limit {
                continue;
            }
            let node = self.node(i);
            if node.count > 0 {
                leaf(self.leaf(node), &mut limit);
                continue;
            }
            // Push the farther children first so the nearest is visited first (of equal
            // entries, the first in slot order).
            let mut hits = [(0u32, 0.0f32); 4];
            let mut h = 0;
            for (c, child) in self.children(node).rev() {
                if let Some(t) = enter(child, limit) {
                    hits[h] = (c, -t);
                    h += 1;
                }
            }
            sort_by_key(&mut hits[..h]);
            for &(c, t) in &hits[..h] {
                stack.push((c, -t));
                if TOUCH {
                    self.touch(c);
                }
            }
        }
    }

    fn leaf(&self, node: &Node) -> core::ops::Range<usize> {
        node.first as usize..(node.first + node.count) as usize
    }
}

/// Lays a tree out for cache locality: nodes in depth-first order (siblings stay adjacent),
/// triangles in leaf order, and vertices in order of first use by those triangles.
///
/// `prims` maps a leaf's `first .. first + count` range to input triangle indices.
fn relayout(old: &[Node], prims: &[u32], mesh: Mesh) -> (Vec<Node>, Mesh) {
    let mut nodes = Vec::with_capacity(old.len() + 1);
    let mut triangles = Vec::with_capacity(mesh.triangles.len());
    nodes.push(old[0]);
    // (old index, new index), left child popped first.
    let mut stack = alloc::vec![(0usize, 0usize)];
    while let Some((o, k)) = stack.pop() {
        let n = old[o];
        if n.count > 0 {
            let first = triangles.len() as u32;
            let range = n.first as usize..(n.first + n.count) as usize;
            triangles.extend(prims[range].iter().map(|&t| mesh.triangles[t as usize]));
            nodes[k] = Node { first, ..n };
        } else {
            let pair = nodes.len();
            nodes.push(old[n.first as usize]);
            nodes.push(old[n.first as usize + 1]);
            nodes[k] = Node {
                first: pair as u32,
                ..n
            };
            stack.push((n.first as usize + 1, pair + 1));
            stack.push((n.first as usize, pair));
        }
    }
    // Vertices in first-use order; unused vertices are dropped.
    let mut remap = alloc::vec![u32::MAX; mesh.vertices.len()];
    let mut vertices = Vec::with_capacity(mesh.vertices.len());
    for t in &mut triangles {
        for v in t.iter_mut() {
            let r = &mut remap[*v as usize];
            if *r == u32::MAX {
                *r = vertices.len() as u32;
                vertices.push(mesh.vertices[*v as usize]);
            }
            *v = *r;
        }
    }
    (
        nodes,
        Mesh {
            vertices,
            triangles,
        },
    )
}

/// Collapses a binary tree (node 0 the root, an inner node's children at `first` and
/// `first + 1`, as [`relayout`] leaves it) into quads: each inner node takes up to four of its
/// descendants as children, opening its largest inner child (by surface area) until it has four
/// or only leaves. Returns the quads (in depth-first order), the number of nodes and the depth.
fn widen(bin: &[Node]) -> (Vec<Quad>, usize, usize) {
    let area = |n: &Node| {
        let d = n.max - n.min;
        d.x * d.y + d.y * d.z + d.z * d.x
    };
    let mut quads = alloc::vec![Quad([EMPTY_NODE; 4])];
    let (mut count, mut depth) = (0, 0);
    // (binary node, where it goes as quad · 4 + slot, its depth)
    let mut stack = alloc::vec![(0usize, 0usize, 1usize)];
    while let Some((b, at, d)) = stack.pop() {
        count += 1;
        depth = depth.max(d);
        let n = bin[b];
        if n.count > 0 {
            quads[at / 4].0[at % 4] = n;
            continue;
        }
        let mut kids = [n.first as usize, n.first as usize + 1, 0, 0];
        let mut k = 2;
        while k < 4 {
            let open = (0..k)
                .filter(|&i| bin[kids[i]].count == 0)
                .max_by(|&i, &j| area(&bin[kids[i]]).total_cmp(&area(&bin[kids[j]])));
            let Some(i) = open else { break };
            // Its two children take its place, in order: the slots keep the binary tree's
            // depth-first order, so a traversal in slot order meets the leaves' triangles in
            // ascending index (a gather's patch comes out sorted).
            let c = bin[kids[i]];
            kids.copy_within(i + 1..k, i + 2);
            kids[i] = c.first as usize;
            kids[i + 1] = c.first as usize + 1;
            k += 1;
        }
        let q = quads.len();
        quads.push(Quad([EMPTY_NODE; 4]));
        quads[at / 4].0[at % 4] = Node {
            first: q as u32,
            ..n
        };
        // The first child's subtree is laid out first.
        for (slot, &c) in kids[..k].iter().enumerate().rev() {
            stack.push((c, q * 4 + slot, d + 1));
        }
    }
    (quads, count, depth)
}

impl Terrain for TriangleTerrain {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        self.sweep_search(sweep, |q, best| {
            let best = q.complete(&self.mesh, best);
            best.map(|(h, tri)| SweepHit::from_local(&h, q.origin, tri))
        })
    }

    fn sweep_box_time(&self, sweep: &BoxSweep) -> Result<Option<ProfileHit>, TerrainError> {
        self.sweep_search(sweep, |q, best| q.complete_time(&self.mesh, best))
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        let q = PreparedRay::new(ray)?;
        let mut best: Option<(f32, bool, u32)> = None;
        // A single ray's path is narrow: the siblings it pushes are mostly left unvisited, and
        // touching them costs the reactive baseline's two traces a frame more than it saves.
        self.nearest_first::<false>(
            q.max_distance,
            |n, limit| q.enter(n.min, n.max, limit),
            |tris, limit| q.nearest_in(&self.mesh, tris, limit, &mut best),
        );
        Ok(best.map(|(d, back, tri)| q.hit(&self.mesh, d, back, tri)))
    }

    fn gather(&self, min: Vec3, max: Vec3, patch: &mut super::TrianglePatch) -> bool {
        self.gather_from(None, min, max, patch)
    }

    fn gather_in(
        &self,
        region: &super::RegionPrefetch,
        min: Vec3,
        max: Vec3,
        patch: &mut super::TrianglePatch,
    ) -> bool {
        self.gather_from(Some(region), min, max, patch)
    }

    fn cast_rays_down(
        &self,
        origins: &[Vec3],
        max_distance: f32,
        out: &mut [Option<RayHit>],
    ) -> Result<(), TerrainError> {
        super::query::validate_ray_batch(origins, max_distance, out.len())?;
        let k = origins.len();
        out[..k].fill(None);
        if self.nodes.is_empty() || k == 0 {
            return Ok(());
        }
        // Each ray's own test (so each hit is the one `cast_ray` finds), one traversal for all:
        // nodes over none of the rays, or below every ray's reach, are skipped.
        let prepared = PreparedRay::new(&Ray::new(origins[0], Vec3::NEG_Y, max_distance))?;
        let mut rays = [prepared; MAX_RAY_BATCH];
        let (mut lo, mut hi) = (origins[0], origins[0]);
        for (r, &o) in rays.iter_mut().zip(origins) {
            *r = PreparedRay::new(&Ray::new(o, Vec3::NEG_Y, max_distance))?;
            lo = lo.min(o);
            hi = hi.max(o);
        }
        let grow = 1e-4;
        let mut limits = [max_distance; MAX_RAY_BATCH];
        let mut best: [Option<(f32, bool, u32)>; MAX_RAY_BATCH] = [None; MAX_RAY_BATCH];
        let floor_of = |limits: &[f32; MAX_RAY_BATCH]| {
            (0..k)
                .map(|i| origins[i].y - limits[i])
                .fold(f32::INFINITY, f32::min)
        };
        let mut floor = floor_of(&limits);
        // The rays four to a lane group (the lanes past `k` are NaN and meet nothing): each
        // one's x, z, start height and lowest reach, for the triangle bounds test below.
        let groups = k.div_ceil(4);
        let mut lanes = [[[f32::NAN; 4]; MAX_RAY_BATCH / 4]; 4];
        for (r, o) in origins.iter().enumerate() {
            let (g, l) = (r / 4, r % 4);
            lanes[0][g][l] = o.x;
            lanes[1][g][l] = o.z;
            lanes[2][g][l] = o.y + grow;
            lanes[3][g][l] = o.y - limits[r] - grow;
        }
        let [ox, oz, tops, reach] = lanes.map(|v| v.map(Vec4::from_array));
        let mut reach = reach;
        // Tests without branches of their own (as in the triangle loop below): which nodes and
        // triangles a query meets follows no pattern a branch predictor learns.
        let visit = |node: &Node, floor: f32| {
            (node.min.x <= hi.x + grow)
                & (node.max.x >= lo.x - grow)
                & (node.min.z <= hi.z + grow)
                & (node.max.z >= lo.z - grow)
                & (node.max.y >= floor - grow)
                & (node.min.y <= hi.y + grow)
        };
        let mut stack: Stack<u32> = Stack::new();
        if visit(self.node(0), floor) {
            stack.push(0);
        }
        while let Some(i) = stack.pop() {
            let node = self.node(i);
            if node.max.y < floor - grow {
                continue; // the floor rose since this node was pushed
            }
            if node.count > 0 {
                for tri in self.leaf(node) {
                    let c = self.mesh.triangle(tri);
                    let (tlo, thi) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
                    if thi.y < floor - grow {
                        continue;
                    }
                    // A ray meets the triangle only over its bounds, between its start and its
                    // reach (a hair of slack: the exact test decides): one bit per ray.
                    let mut over = 0u32;
                    let (x0, x1) = (Vec4::splat(tlo.x - grow), Vec4::splat(thi.x + grow));
                    let (z0, z1) = (Vec4::splat(tlo.z - grow), Vec4::splat(thi.z + grow));
                    let (y0, y1) = (Vec4::splat(tlo.y), Vec4::splat(thi.y));
                    for g in 0..groups {
                        let on = ox[g].cmpge(x0)
                            & ox[g].cmple(x1)
                            & oz[g].cmpge(z0)
                            & oz[g].cmple(z1)
                            & tops[g].cmpge(y0)
                            & reach[g].cmple(y1);
                        over |= on.bitmask() << (4 * g);
                    }
                    if over == 0 {
                        continue;
                    }
                    // The triangle's part of the test, shared by its rays (the same numbers as
                    // one ray at a time); none for a vertical triangle.
                    let Some(tri_down) = super::narrow::down_tri(&c) else {
                        continue;
                    };
                    let mut refloor = false;
                    while over != 0 {
                        let r = over.trailing_zeros() as usize;
                        over &= over - 1;
                        let o = origins[r];
                        if let Some((d, back)) = super::narrow::ray_down(&tri_down, o, limits[r])
                            && best[r].is_none_or(|(bd, _, bt)| {
                                super::mesh::first((d, tri as u32), (bd, bt))
                            })
                        {
                            refloor |= o.y - limits[r] <= floor;
                            limits[r] = d;
                            best[r] = Some((d, back, tri as u32));
                            let mut v = reach[r / 4].to_array();
                            v[r % 4] = o.y - d - grow;
                            reach[r / 4] = Vec4::from_array(v);
                        }
                    }
                    if refloor {
                        floor = floor_of(&limits);
                    }
                }
                continue;
            }
            // Rays going down meet higher nodes first.
            self.push_highest_last(node, |child| visit(child, floor), &mut stack);
        }
        for r in 0..k {
            out[r] = best[r].map(|(d, back, tri)| rays[r].hit(&self.mesh, d, back, tri));
        }
        Ok(())
    }

    fn profile(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<SweepHit>],
    ) -> Result<(), TerrainError> {
        query.validate(out.len())?;
        out[..query.count].fill(None);
        let Some(search) = self.profile_search::<false>(query, None)? else {
            return Ok(());
        };
        let ProfileSearch {
            best,
            offsets,
            ax,
            az,
            half,
        } = search;
        let origin = query.start;
        for i in 0..query.count {
            if let Some(Pending { toi, inside, tri }) = best[i] {
                let pending = super::narrow::LocalHit::pending(toi, inside, half.y);
                // The contact of the hit kept: the full narrow phase, bounded by its time.
                let local = super::narrow::to_box_frame(
                    &super::narrow::offset(&self.mesh.triangle(tri as usize), origin),
                    ax,
                    az,
                );
                let t = super::narrow::offset(&local, offsets[i]);
                let mut h =
                    super::narrow::sweep_down_local(&t, half, pending.toi).map_or(pending, |f| {
                        super::narrow::LocalHit {
                            toi: pending.toi,
                            start_inside: pending.start_inside,
                            ..f
                        }
                    });
                let c = query.sweep(i).center;
                h.point = super::narrow::from_box_frame(h.point, ax, az);
                out[i] = Some(SweepHit::from_local(&h, c, tri));
            }
        }
        Ok(())
    }

    /// A level of the tree a step: the nodes the last step asked for are read (their children
    /// quads, or a leaf's triangle indices), and what of them meets the box is asked for in turn
    /// (the children's quads, a leaf's indices, then its corners through its first and last
    /// triangles, as the queries' own touches do), with prefetch instructions that do not wait.
    fn prefetch_step(&self, region: &mut super::RegionPrefetch) -> bool {
        const LEAF: u32 = 1 << 31;
        // Hints by address: an index past the end would only hint a line no one reads (the
        // tree's indices are in range), and a bounds check on each costs more than the hint.
        let (vertices, triangles, quads) = (
            self.mesh.vertices.as_ptr(),
            self.mesh.triangles.as_ptr(),
            self.nodes.as_ptr(),
        );
        let corners = |t: [u32; 3]| {
            for i in t {
                crate::cache::prefetch_ptr(vertices.wrapping_add(i as usize));
            }
        };
        // Asks for what visiting node `c` (`node`) reads; its frontier entry.
        // Without a branch on which (leaf or not is data no predictor has seen): four hints,
        // a leaf's first and last index triples (each from its first byte to its last) or a
        // quad's 128 bytes (its first byte, and three more that reach every line it spans).
        let ask = |c: u32, node: &Node| {
            let leaf = node.count > 0;
            let first = node.first as usize;
            let tri = triangles.wrapping_add(first).cast::<u8>();
            let last = triangles
                .wrapping_add(first.wrapping_add(node.count as usize).wrapping_sub(1))
                .cast::<u8>();
            let quad = quads.wrapping_add(first).cast::<u8>();
            let (a, da, b) = if leaf {
                (tri, 11, last)
            } else {
                (quad, 63, quad.wrapping_add(116))
            };
            for p in [a, a.wrapping_add(da), b, b.wrapping_add(11)] {
                crate::cache::prefetch_line(p);
            }
            c | (u32::from(leaf) * LEAF)
        };
        if !region.started {
            region.started = true;
            region.len = 0;
            region.leaf_len = 0;
            region.complete = true;
            if let Some(root) = self.nodes.first().map(|q| &q.0[0])
                && region.meets(root.min, root.max)
            {
                region.level = 0;
                region.frontier[0][0] = ask(0, root);
                region.len = 1;
            }
            return region.len > 0;
        }
        // The box and counts in registers: the frontier's stores could otherwise be any of them.
        let (lo, hi) = (Vec3A::from(region.min), Vec3A::from(region.max));
        let meets = |a: Vec3, b: Vec3| (Vec3A::from(a).cmple(hi) & Vec3A::from(b).cmpge(lo)).all();
        let (mut leaf_len, mut complete) = (region.leaf_len, region.complete);
        // The level the last step asked for, and the one this step fills.
        let [frontier, next] = match region.level & 1 {
            0 => {
                let [a, b] = &mut region.frontier;
                [a, b]
            }
            _ => {
                let [a, b] = &mut region.frontier;
                [b, a]
            }
        };
        let mut len = 0;
        for &e in &frontier[..region.len] {
            let node = self.node(e & !LEAF);
            if e & LEAF != 0 {
                let t = &self.mesh.triangles[self.leaf(node)];
                corners(t[0]);
                corners(t[t.len() - 1]);
                // Named for the queries that the finished walk covers.
                if leaf_len < super::REGION_LEAVES {
                    region.leaves[leaf_len] = e & !LEAF;
                    leaf_len += 1;
                } else {
                    complete = false;
                }
                continue;
            }
            // All four slots: an unused one has empty bounds, which meet no box.
            let base = node.first << 2;
            for (k, child) in self.nodes[node.first as usize].0.iter().enumerate() {
                if meets(child.min, child.max) {
                    if len < super::PREFETCH_FRONTIER {
                        next[len] = ask(base + k as u32, child);
                        len += 1;
                    } else {
                        complete = false;
                    }
                }
            }
        }
        (region.leaf_len, region.complete) = (leaf_len, complete);
        region.level += 1;
        region.len = len;
        len > 0
    }

    fn profile_times(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        self.profile_times_from::<false>(None, query, out)
    }

    fn profile_times_in(
        &self,
        region: &super::RegionPrefetch,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        self.profile_times_from::<true>(Some(region), query, out)
    }
}

impl TriangleTerrain {
    /// [`Terrain::gather`], from `region`'s leaves when its walk covers the box (the same
    /// triangles the tree gives: a leaf meets the box just when all its ancestors and it do).
    fn gather_from(
        &self,
        region: Option<&super::RegionPrefetch>,
        min: Vec3,
        max: Vec3,
        patch: &mut super::TrianglePatch,
    ) -> bool {
        patch.start(min, max);
        if self.nodes.is_empty() {
            patch.finish();
            return true;
        }
        let grow = Vec3::splat(1e-4);
        let (lo, hi) = (min - grow, max + grow);
        let leaves = region.filter(|r| r.covers(lo, hi)).map(|r| r.leaves());
        // In SIMD lanes: one mask test, where three pairs of compares would each branch.
        let (lo, hi) = (Vec3A::from(lo), Vec3A::from(hi));
        let meets = |a: Vec3, b: Vec3| (Vec3A::from(a).cmple(hi) & Vec3A::from(b).cmpge(lo)).all();
        // A leaf's triangles that meet the box, into the patch: `false` when it is full.
        // (Kept by a count, not a branch: which triangles meet is data no predictor has seen.)
        let mut take = |node: &Node| {
            for tri in self.leaf(node) {
                let c = self.mesh.triangle(tri);
                let keep = meets(c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
                if !patch.push_if(keep, c, tri as u32) {
                    return false;
                }
            }
            true
        };
        // The walk met its leaves level by level: those that meet the box, put in the
        // triangles' order, so that the patch is filled in its own (more than it holds
        // triangles go to the tree).
        let mut met = [(0u32, 0u32); super::patch::PATCH_TRIANGLES];
        let mut n = 0;
        let leaves = leaves.filter(|leaves| {
            for &i in *leaves {
                let node = self.node(i);
                let keep = meets(node.min, node.max);
                if n == met.len() {
                    if keep {
                        return false;
                    }
                    continue;
                }
                met[n] = (node.first, i);
                n += usize::from(keep);
            }
            true
        });
        if leaves.is_some() {
            let met = &mut met[..n];
            for k in 1..met.len() {
                let mut j = k;
                while j > 0 && met[j - 1].0 > met[j].0 {
                    met.swap(j - 1, j);
                    j -= 1;
                }
            }
            for &(_, i) in &*met {
                if !take(self.node(i)) {
                    patch.abandon();
                    return false;
                }
            }
            patch.finish();
            return true;
        }
        let mut stack: Stack<u32> = Stack::new();
        if meets(self.node(0).min, self.node(0).max) {
            stack.push(0);
        }
        while let Some(i) = stack.pop() {
            let node = self.node(i);
            if node.count > 0 {
                if !take(node) {
                    patch.abandon();
                    return false;
                }
                continue;
            }
            for (c, child) in self.children(node).rev() {
                if meets(child.min, child.max) {
                    stack.push(c);
                    self.touch(c);
                }
            }
        }
        patch.finish();
        true
    }

    /// [`Terrain::profile_times`]; with `MAY_LIST`, from `region`'s leaves when its walk covers
    /// the query.
    fn profile_times_from<const MAY_LIST: bool>(
        &self,
        region: Option<&super::RegionPrefetch>,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        query.validate(out.len())?;
        out[..query.count].fill(None);
        let Some(search) = self.profile_search::<MAY_LIST>(query, region)? else {
            return Ok(());
        };
        for (o, b) in out.iter_mut().zip(&search.best).take(query.count) {
            *o = b.map(|Pending { toi, inside, tri }| {
                // Only the face's side is left to find: a box moving down meets a back face
                // where the triangle faces down.
                let down = super::narrow::face_normal(&self.mesh.triangle(tri as usize)).y < 0.0;
                ProfileHit {
                    time_of_impact: toi,
                    status: if inside {
                        HitStatus::StartInside
                    } else if down {
                        HitStatus::BackFace
                    } else {
                        HitStatus::Clear
                    },
                    triangle: tri,
                }
            });
        }
        Ok(())
    }
}

impl TriangleTerrain {
    /// A sweep's first hit by its time, handed to `finish` (which completes it with `complete`
    /// or `complete_time`).
    #[inline]
    fn sweep_search<R>(
        &self,
        sweep: &BoxSweep,
        finish: impl FnOnce(&PreparedSweep, Option<(super::narrow::LocalHit, u32)>) -> R,
    ) -> Result<R, TerrainError> {
        let q = PreparedSweep::new(sweep)?;
        let mut best = None;
        // A box's sweep descends through several children at once: touched as pushed.
        self.nearest_first::<true>(
            q.max_distance,
            |n, limit| q.enter(n.min, n.max, limit),
            |tris, limit| q.nearest_in(&self.mesh, tris, limit, &mut best),
        );
        Ok(finish(&q, best))
    }
}

/// A box's first contact by its time alone: whether the box started inside, and the triangle.
#[derive(Clone, Copy, Debug)]
struct Pending {
    toi: f32,
    inside: bool,
    tri: u32,
}

/// What the profile's search leaves: each box's hit by its time alone, and the boxes' shared
/// frame (yaw axes, half extents) with each box's offset in it from the query's start.
struct ProfileSearch {
    best: [Option<Pending>; MAX_PROFILE_SAMPLES],
    offsets: [Vec3; MAX_PROFILE_SAMPLES],
    ax: Vec3,
    az: Vec3,
    half: Vec3,
}

impl TriangleTerrain {
    /// The profile's search for every box's first contact, by time of impact alone (`None` for
    /// an empty terrain or no boxes). `query` is validated already.
    #[inline]
    fn profile_search<const MAY_LIST: bool>(
        &self,
        query: &ProfileQuery,
        region: Option<&super::RegionPrefetch>,
    ) -> Result<Option<ProfileSearch>, TerrainError> {
        let n = query.count;
        if self.nodes.is_empty() || n == 0 {
            return Ok(None);
        }
        let first = PreparedSweep::new(&query.sweep(0))?;
        let (ax, az, half) = first.frame();
        let origin = query.start;
        // Every box shares the yaw and size: one frame for all, boxes differ by an offset in it.
        let mut offsets = [Vec3::ZERO; MAX_PROFILE_SAMPLES];
        // World height of each box's bottom; +∞ past the last box, which then never holds the
        // floor below.
        let mut bottoms = [f32::INFINITY; MAX_PROFILE_SAMPLES];
        // How far each box may still fall: its reach, then its best hit's time.
        let mut limits = [0.0; LANES];
        // The offsets by axis, and whether each box holds a hit (1) or not (0), for the pair
        // tests' lanes; past the last box, padding the lanes read and mask off.
        let (mut off_x, mut off_y, mut off_z) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut held = [0.0f32; LANES];
        let (mut lmin, mut lmax) = (Vec3::INFINITY, Vec3::NEG_INFINITY); // union in the box frame
        let (mut wmin, mut wmax) = (Vec3::INFINITY, Vec3::NEG_INFINITY); // union centres, world
        for i in 0..n {
            let sweep = query.sweep(i);
            let c = sweep.center;
            limits[i] = sweep.max_distance;
            let d = c - origin;
            offsets[i] = Vec3::new(d.dot(ax), d.y, d.dot(az));
            (off_x[i], off_y[i], off_z[i]) = (offsets[i].x, offsets[i].y, offsets[i].z);
            bottoms[i] = c.y - half.y;
            lmin = lmin.min(offsets[i]);
            lmax = lmax.max(offsets[i]);
            wmin = wmin.min(c);
            wmax = wmax.max(c);
        }
        let step = if n > 1 {
            (offsets[n - 1] - offsets[0]) / (n - 1) as f32
        } else {
            Vec3::ZERO
        };
        // Per axis of the box frame: the boxes' first offset, step, its reciprocal (when the
        // boxes advance along it) and the footprint's half extent.
        let axes = [
            (offsets[0].x, step.x, 1.0 / step.x, half.x),
            (offsets[0].z, step.z, 1.0 / step.z, half.z),
        ];
        // The boxes advance mostly along one of the two: its bounds pick the boxes over a
        // triangle; along the other, the triangle only has to meet the boxes' union (each box
        // then tests its own footprint).
        let along_x = step.x.abs() > step.z.abs();
        let aabb_half = Vec3::new(
            half.x * ax.x.abs() + half.z * az.x.abs(),
            half.y,
            half.x * ax.z.abs() + half.z * az.z.abs(),
        );
        let grow = Vec3::splat(1e-4);
        let (umin, umax) = (wmin - aabb_half - grow, wmax + aabb_half + grow);
        let top = wmax.y + half.y;
        let (lx, lz) = (
            (lmin.x - half.x - 1e-4, lmax.x + half.x + 1e-4),
            (lmin.z - half.z - 1e-4, lmax.z + half.z + 1e-4),
        );
        let mut best: [Option<Pending>; MAX_PROFILE_SAMPLES] = [None; MAX_PROFILE_SAMPLES];
        // Lowest height any box can still improve on; nodes wholly below it are skipped.
        // (All the slots four at a time: cheaper than a loop over the boxes, and it runs
        // whenever a box that held the floor rises.)
        let floor_of = |limits: &[f32; LANES]| {
            let mut m = Vec4::INFINITY;
            for k in (0..MAX_PROFILE_SAMPLES).step_by(4) {
                m = m.min(Vec4::from_slice(&bottoms[k..]) - Vec4::from_slice(&limits[k..]));
            }
            m.min_element()
        };
        let mut floor = floor_of(&limits);
        let visit = |node: &Node, floor: f32| -> bool {
            if node.min.x > umax.x
                || node.max.x < umin.x
                || node.min.z > umax.z
                || node.max.z < umin.z
            {
                return false;
            }
            if node.max.y < floor - 1e-4 || node.min.y > top + 1e-4 {
                return false;
            }
            // The node's AABB against the boxes' union on the box frame's own axes.
            let c = (node.min + node.max) * 0.5 - origin;
            let e = (node.max - node.min) * 0.5;
            let (cu, eu) = (c.x * ax.x + c.z * ax.z, e.x * ax.x.abs() + e.z * ax.z.abs());
            let (cw, ew) = (c.x * az.x + c.z * az.z, e.x * az.x.abs() + e.z * az.z.abs());
            cu - eu <= lx.1 && cu + eu >= lx.0 && cw - ew <= lz.1 && cw + ew >= lz.0
        };
        // A walk that covers every node `visit` can pass (the boxes' union, from the first
        // floor to their top) met every leaf the traversal would reach: those leaves, each
        // visited as the traversal would have it when popped, instead of the tree.
        let leaves = if MAY_LIST {
            let (lo, hi) = (
                Vec3::new(umin.x, floor - 1e-4, umin.z),
                Vec3::new(umax.x, top + 1e-4, umax.z),
            );
            region.filter(|r| r.covers(lo, hi)).map(|r| r.leaves())
        } else {
            None
        };
        let mut listed = 0;
        let mut stack: Stack<u32> = Stack::new();
        if leaves.is_none() && visit(self.node(0), floor) {
            stack.push(0);
        }
        loop {
            let node = if let Some(leaves) = leaves {
                let Some(&i) = leaves.get(listed) else {
                    break;
                };
                listed += 1;
                let node = self.node(i);
                if !visit(node, floor) {
                    continue;
                }
                node
            } else {
                let Some(i) = stack.pop() else {
                    break;
                };
                self.node(i)
            };
            if node.max.y < floor - 1e-4 {
                continue; // the floor rose since this node was pushed
            }
            if node.count > 0 {
                for tri in self.leaf(node) {
                    let corners = self.mesh.triangle(tri);
                    if max(max(corners[0].y, corners[1].y), corners[2].y) < floor {
                        continue;
                    }
                    let local = super::narrow::to_box_frame(
                        &super::narrow::offset(&corners, origin),
                        ax,
                        az,
                    );
                    // Boxes sit at `offsets[0] + i·step`: only those whose footprint can overlap
                    // the triangle's footprint bounds need the narrow phase.
                    let (lo, hi) = (
                        local[0].min(local[1]).min(local[2]),
                        local[0].max(local[1]).max(local[2]),
                    );
                    let (mut i0, mut i1) = (0.0f32, (n - 1) as f32);
                    let ((o, st, inv, e), (l, h), (ml, mh), (ul, uh)) = if along_x {
                        (axes[0], (lo.x, hi.x), (lo.z, hi.z), lz)
                    } else {
                        (axes[1], (lo.z, hi.z), (lo.x, hi.x), lx)
                    };
                    if mh < ul || ml > uh {
                        continue;
                    }
                    if st.abs() > 1e-6 {
                        let (a, b) = ((l - e - o) * inv, (h + e - o) * inv);
                        i0 = max(i0, min(a, b) - 1e-3);
                        i1 = min(i1, max(a, b) + 1e-3);
                    } else if l - e > o + 1e-4 || h + e < o - 1e-4 {
                        continue;
                    }
                    if i0 > i1 {
                        continue;
                    }
                    // The triangle's plane as heights over the footprint (none when vertical):
                    // its highest point over the part of a box's footprint within the
                    // triangle's bounds caps what the triangle can reach under that box.
                    let nrm = super::narrow::face_normal(&local);
                    let slope = (nrm.y.abs() > 1e-3 * (nrm.x.abs() + nrm.z.abs()))
                        .then(|| (-nrm.x / nrm.y, -nrm.z / nrm.y));
                    // The boxes from ceil(i0) to floor(i1), both non-negative here (no libm
                    // call for either).
                    let first = i0 as i32;
                    let first = (first + i32::from((first as f32) < i0)) as usize;
                    // At most the last box, and within the arrays (`n` ≤ their length).
                    let end = (min(i1, (n - 1) as f32) as i32 + 1) as usize;
                    let end = end.min(MAX_PROFILE_SAMPLES);
                    // Whether a box that held the floor rose above it.
                    let mut refloor = false;
                    // The pairs four boxes at a time: each box's first rejects (conservative:
                    // the narrow phase tests the same bounds exactly) worked out in SIMD
                    // lanes, then the narrow phase for the boxes left, in order. Which
                    // pairs pass is data no branch predictor learns (a crowd's lift-off has no
                    // history of it), so the tests set bits rather than each taking a branch.
                    // Each lane is its own box, tested against its own best so far: the same
                    // tests, in the same arithmetic, as one box at a time.
                    let mut b0 = first;
                    while b0 < end {
                        let lane = |a: &[f32; LANES]| Vec4::from_slice(&a[b0..]);
                        let (ox, oy, oz) = (lane(&off_x), lane(&off_y), lane(&off_z));
                        let lim = lane(&limits);
                        let bhi_y = Vec4::splat(hi.y) - oy;
                        let (blo_x, bhi_x) = (Vec4::splat(lo.x) - ox, Vec4::splat(hi.x) - ox);
                        let (blo_z, bhi_z) = (Vec4::splat(lo.z) - oz, Vec4::splat(hi.z) - oz);
                        // With a hit kept, only a higher contact (or an equal one of a lower
                        // index) replaces it: a later triangle reaching no higher (a riser
                        // under its tread) cannot. Compared as the narrow phase's time
                        // (bottom − top), rounded as it rounds, so a tie is never taken for
                        // lower. (A tie, rare, is settled by index lane by lane below.)
                        let soonest = Vec4::splat(-half.y) - bhi_y;
                        let kept = lane(&held).cmpgt(Vec4::ZERO);
                        let mut reject = (kept & soonest.cmpgt(lim)).bitmask()
                            | (bhi_y.cmplt(Vec4::splat(-half.y) - lim - Vec4::splat(1e-4))
                                | blo_x.cmpgt(Vec4::splat(half.x + 1e-4))
                                | bhi_x.cmplt(Vec4::splat(-half.x - 1e-4))
                                | blo_z.cmpgt(Vec4::splat(half.z + 1e-4))
                                | bhi_z.cmplt(Vec4::splat(-half.z - 1e-4)))
                            .bitmask();
                        let tie = (kept & soonest.cmpeq(lim)).bitmask() & !reject;
                        if tie != 0 {
                            for k in 0..4 {
                                if tie & (1 << k) != 0
                                    && best[b0 + k].is_some_and(|o| tri as u32 > o.tri)
                                {
                                    reject |= 1 << k;
                                }
                            }
                        }
                        // The plane at the footprint's uphill corner, within the triangle's
                        // bounds: as high as the triangle can reach under this box. Below the
                        // box's reach (its best hit's, or the line the boxes stop at) it
                        // cannot raise the box. The uphill side of each axis is picked in
                        // lanes (their min and max pick as `min` and `max` do, ties and all).
                        if let Some((gx, gz)) = slope {
                            let (t0x, t0y, t0z) = (
                                Vec4::splat(local[0].x) - ox,
                                Vec4::splat(local[0].y) - oy,
                                Vec4::splat(local[0].z) - oz,
                            );
                            let x = Vec4::select(
                                Vec4::splat(gx).cmpgt(Vec4::ZERO),
                                bhi_x.min(Vec4::splat(half.x)),
                                blo_x.max(Vec4::splat(-half.x)),
                            );
                            let z = Vec4::select(
                                Vec4::splat(gz).cmpgt(Vec4::ZERO),
                                bhi_z.min(Vec4::splat(half.z)),
                                blo_z.max(Vec4::splat(-half.z)),
                            );
                            let cap =
                                t0y + Vec4::splat(gx) * (x - t0x) + Vec4::splat(gz) * (z - t0z);
                            let slack = 1e-5 * (1.0 + gx.abs() + gz.abs());
                            reject |= (cap + Vec4::splat(slack))
                                .cmple(Vec4::splat(-half.y) - lim)
                                .bitmask();
                        }
                        // The boxes in range (`end` may fall inside this block).
                        let mut pass = ((1u32 << (end - b0).min(4)) - 1) & !reject;
                        while pass != 0 {
                            let b = b0 + pass.trailing_zeros() as usize;
                            pass &= pass - 1;
                            let t = super::narrow::offset(&local, offsets[b]);
                            if let Some((toi, inside)) =
                                super::narrow::sweep_down_toi(&t, half, limits[b])
                                && best[b].is_none_or(|old| {
                                    super::mesh::first((toi, tri as u32), (old.toi, old.tri))
                                })
                            {
                                refloor |= bottoms[b] - limits[b] <= floor;
                                limits[b] = toi;
                                held[b] = 1.0;
                                best[b] = Some(Pending {
                                    toi,
                                    inside,
                                    tri: tri as u32,
                                });
                            }
                        }
                        b0 += 4;
                    }
                    if refloor {
                        floor = floor_of(&limits);
                    }
                }
                continue;
            }
            // Downward sweeps meet higher nodes first.
            self.push_highest_last(node, |child| visit(child, floor), &mut stack);
        }
        Ok(Some(ProfileSearch {
            best,
            offsets,
            ax,
            az,
            half,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bumpy `n` × `n` grid of quads, two triangles each.
    fn grid(n: usize) -> TriangleTerrain {
        let h = |i: usize, j: usize| ((i * 7 + j * 3) % 5) as f32 * 0.1;
        let mut v = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                v.push(Vec3::new(i as f32 * 0.5, h(i, j), j as f32 * 0.5));
            }
        }
        let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
        let mut t = Vec::new();
        for i in 0..n {
            for j in 0..n {
                t.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
                t.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
            }
        }
        TriangleTerrain::new(v, t).unwrap()
    }

    /// Every triangle hangs under exactly one leaf; every node's bounds hold what is under it;
    /// children fill a quad from its first slot; the node count and depth are the tree's.
    #[test]
    fn the_wide_tree_covers_every_triangle_once_within_its_bounds() {
        for n in [1, 2, 3, 9, 40] {
            let terrain = grid(n);
            let tris = terrain.triangles().len();
            let mut seen = alloc::vec![0u32; tris];
            let (mut nodes, mut depth) = (0, 0);
            // (node, its depth): bounds of what is under it must lie within the node's.
            let mut stack = alloc::vec![(*terrain.node(0), 1usize)];
            while let Some((node, d)) = stack.pop() {
                nodes += 1;
                depth = depth.max(d);
                assert_ne!(node.count, EMPTY);
                let inside = |p: Vec3| p.cmpge(node.min).all() && p.cmple(node.max).all();
                if node.count > 0 {
                    assert!(node.count <= 8, "leaf of {}", node.count);
                    for tri in node.first..node.first + node.count {
                        seen[tri as usize] += 1;
                        assert!(terrain.triangle(tri as usize).into_iter().all(inside));
                    }
                    continue;
                }
                let quad = &terrain.nodes[node.first as usize].0;
                let used = quad.iter().take_while(|c| c.count != EMPTY).count();
                assert!(used >= 2, "an inner node with {used} children");
                assert!(quad[used..].iter().all(|c| c.count == EMPTY));
                for c in &quad[..used] {
                    assert!(inside(c.min) && inside(c.max));
                    stack.push((*c, d + 1));
                }
            }
            assert!(
                seen.iter().all(|&s| s == 1),
                "grid {n}: a triangle twice or never"
            );
            assert_eq!((nodes, depth), (terrain.node_count(), terrain.depth()));
            // Depth first in slot order, the leaves' triangles run 0, 1, 2, … (a gather comes
            // out sorted).
            let (mut next, mut order) = (0u32, alloc::vec![*terrain.node(0)]);
            while let Some(node) = order.pop() {
                if node.count > 0 {
                    assert_eq!(node.first, next, "grid {n}: a leaf out of slot order");
                    next += node.count;
                    continue;
                }
                let quad = &terrain.nodes[node.first as usize].0;
                order.extend(quad.iter().rev().filter(|c| c.count != EMPTY));
            }
            assert_eq!(next as usize, tris);
            // The root's quad holds it alone.
            assert!(terrain.nodes[0].0[1..].iter().all(|c| c.count == EMPTY));
        }
    }
}
