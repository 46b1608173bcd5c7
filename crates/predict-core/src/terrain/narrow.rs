//! Exact narrow phases: one box or ray against one triangle.
//!
//! Every function works in coordinates relative to the query's origin (the box centre or ray
//! origin), so that terrain far from the world origin (1e5 m) keeps sub-millimetre precision;
//! the straight-down ray test ([`ray_down`]) takes world corners but only ever subtracts them
//! from one another and from the origin, to the same effect.
//! A single triangle kilometres across is another matter: the separating-axis test projects its
//! far corners, and single precision then costs it some of that; such ground is better split.

use glam::{BVec4A, Mat3, Vec3, Vec4};

use crate::math::{max, min};

/// Triangle vertices relative to the query origin.
pub(crate) type Tri = [Vec3; 3];

/// A narrow-phase hit before it is turned into a world-space [`SweepHit`](super::SweepHit).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LocalHit {
    pub(crate) toi: f32,
    /// Contact point relative to the query origin.
    pub(crate) point: Vec3,
    /// Unit normal pointing against the sweep direction.
    pub(crate) normal: Vec3,
    pub(crate) start_inside: bool,
    pub(crate) back_face: bool,
}

impl LocalHit {
    /// A vertical sweep's hit known by its time alone (its contact is worked out once it is the
    /// one kept): until then, touching under the centre of the footprint of a box `half` tall.
    #[inline]
    pub(crate) fn pending(toi: f32, start_inside: bool, half_height: f32) -> Self {
        Self {
            toi,
            point: Vec3::new(0.0, -half_height - toi, 0.0),
            normal: Vec3::Y,
            start_inside,
            back_face: false,
        }
    }
}

/// Most vertices a triangle clipped by six planes can have.
const MAX_POLY: usize = 9;

/// A small convex polygon on the stack.
#[derive(Clone, Copy)]
struct Poly {
    v: [Vec3; MAX_POLY],
    n: usize,
}

impl Poly {
    fn tri(t: &Tri) -> Self {
        let mut v = [Vec3::ZERO; MAX_POLY];
        v[..3].copy_from_slice(t);
        Self { v, n: 3 }
    }

    /// Keeps the part where `dot(p, axis) <= limit`.
    fn clip(&mut self, axis: Vec3, limit: f32) {
        self.clip_by(|p| p.dot(axis) - limit);
    }

    /// Keeps the part where `dist(p) <= 0` (Sutherland–Hodgman against one plane; `dist` is affine).
    #[inline(always)]
    fn clip_by(&mut self, dist: impl Fn(Vec3) -> f32) {
        let mut d = [0.0f32; MAX_POLY];
        let (mut inside, mut outside) = (0, 0);
        for (di, &v) in d.iter_mut().zip(&self.v[..self.n]) {
            *di = dist(v);
            if *di <= 0.0 {
                inside += 1;
            } else {
                outside += 1;
            }
        }
        if outside == 0 {
            return;
        }
        if inside == 0 {
            self.n = 0;
            return;
        }
        let mut out = [Vec3::ZERO; MAX_POLY];
        let mut m = 0;
        for i in 0..self.n {
            let j = if i + 1 == self.n { 0 } else { i + 1 };
            let a = self.v[i];
            let b = self.v[j];
            let (da, db) = (d[i], d[j]);
            if da <= 0.0 && m < MAX_POLY {
                out[m] = a;
                m += 1;
            }
            if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
                let s = da / (da - db);
                if m < MAX_POLY {
                    out[m] = a + (b - a) * s;
                    m += 1;
                }
            }
        }
        self.v = out;
        self.n = m;
    }
}

/// The unnormalised counter-clockwise face normal.
#[inline]
pub(crate) fn face_normal(t: &Tri) -> Vec3 {
    (t[1] - t[0]).cross(t[2] - t[0])
}

/// The triangle's bounds, or `None` when they miss the footprint (`|x| <= half.x`,
/// `|z| <= half.z`) or lie wholly below the sweep's reach.
#[inline]
fn footprint_bounds(t: &Tri, half: Vec3, max_distance: f32) -> Option<(Vec3, Vec3)> {
    let lo = t[0].min(t[1]).min(t[2]);
    let hi = t[0].max(t[1]).max(t[2]);
    // Every test worked out, then one branch: which pass is data no predictor has seen.
    let missed = (lo.x > half.x)
        | (hi.x < -half.x)
        | (lo.z > half.z)
        | (hi.z < -half.z)
        | (-half.y - hi.y > max_distance);
    (!missed).then_some((lo, hi))
}

/// Whether bounds `lo..hi` lie wholly over the footprint (one branch for the four tests).
#[inline]
fn over_footprint(lo: Vec3, hi: Vec3, half: Vec3) -> bool {
    (lo.x >= -half.x) & (hi.x <= half.x) & (lo.z >= -half.z) & (hi.z <= half.z)
}

/// Vertical sweep of a yaw-rotated box straight down (−Y), exact: the heights of the triangle
/// over the footprint ([`footprint_height_range`]), the contact by clipping.
///
/// `t` holds the triangle in the box's own frame: `x` and `z` along the box's horizontal axes,
/// `y` up, relative to the box centre. The box is a vertical prism over its footprint, so it
/// first touches the triangle where the part of the triangle over the footprint is highest.
/// The returned contact point is in the same frame.
#[inline]
pub(crate) fn sweep_down_local(t: &Tri, half: Vec3, max_distance: f32) -> Option<LocalHit> {
    let bottom = -half.y;
    let top = half.y;
    let (lo, hi) = footprint_bounds(t, half, max_distance)?;
    let (top_y, low_y, point) = if over_footprint(lo, hi, half) {
        // The whole triangle lies over the footprint: no clipping.
        let k = if t[0].y >= t[1].y && t[0].y >= t[2].y {
            0
        } else if t[1].y >= t[2].y {
            1
        } else {
            2
        };
        (hi.y, lo.y, t[k])
    } else {
        // The same heights as the search's test, so that both agree exactly.
        let h = footprint_top(t, half.x, half.z)?;
        let l = lowest_if_above(t, half, h);
        // Out of reach, or wholly above the box: no hit, and no contact to work out.
        if bottom - h > max_distance || l > top {
            return None;
        }
        // Contact: the mean of the clipped vertices at the highest height (a face, an edge or
        // a point), measured on the clipped polygon itself.
        let poly = clip_to_footprint(t, half, lo, hi);
        let ph = poly.v[..poly.n]
            .iter()
            .fold(f32::NEG_INFINITY, |m, p| m.max(p.y));
        let eps = 1e-6 * (1.0 + ph.abs());
        let (mut sum, mut count) = (Vec3::ZERO, 0.0);
        for p in &poly.v[..poly.n] {
            if p.y >= ph - eps {
                sum += *p;
                count += 1.0;
            }
        }
        let point = if count > 0.0 {
            sum / count
        } else {
            // Clipping lost a sliver the exact heights kept: the highest corner stands in.
            t[if t[0].y >= t[1].y && t[0].y >= t[2].y {
                0
            } else if t[1].y >= t[2].y {
                1
            } else {
                2
            }]
        };
        (h, l, point)
    };
    if low_y > top {
        return None; // wholly above the box: a downward sweep moves away from it
    }
    let n = face_normal(t);
    let back_face = n.y < 0.0;
    let normal = n.normalize_or(Vec3::Y);
    let normal = if back_face { -normal } else { normal };
    if top_y >= bottom {
        return Some(LocalHit {
            toi: 0.0,
            point,
            normal,
            start_inside: true,
            back_face,
        });
    }
    let toi = bottom - top_y;
    (toi <= max_distance).then_some(LocalHit {
        toi,
        point,
        normal,
        start_inside: false,
        back_face,
    })
}

/// The time of impact alone of [`sweep_down_local`], and whether the box starts touching: the
/// search's test (the contact of the one hit kept is worked out by [`sweep_down_local`] after).
/// The same bounds, heights and comparisons, so the same answer; a level triangle (a floor, a
/// tread) needs only an overlap test.
// Always inlined, with `footprint_top`: the profile's pair loop calls it for every pair that
// passes its bounds, and as a call it spilled the loop's live values around each one (5 % of
// the bench's lift-off).
#[inline(always)]
pub(crate) fn sweep_down_toi(t: &Tri, half: Vec3, max_distance: f32) -> Option<(f32, bool)> {
    let bottom = -half.y;
    let top = half.y;
    let (lo, hi) = footprint_bounds(t, half, max_distance)?;
    let (top_y, low_y) = if over_footprint(lo, hi, half) {
        (hi.y, lo.y)
    } else if lo.y == hi.y {
        // Level: over the footprint wherever it overlaps, at one height.
        if !footprint_overlaps(t, half.x, half.z) {
            return None;
        }
        (hi.y, lo.y)
    } else {
        let h = footprint_top(t, half.x, half.z)?;
        if bottom - h > max_distance {
            return None;
        }
        (h, lowest_if_above(t, half, h))
    };
    if low_y > top {
        return None;
    }
    if top_y >= bottom {
        return Some((0.0, true));
    }
    let toi = bottom - top_y;
    (toi <= max_distance).then_some((toi, false))
}

/// Whether the triangle's footprint (`x`, `z`) meets the rectangle `|x| <= hx`, `|z| <= hz`,
/// given that their bounds overlap: separating axes along the triangle's edge normals.
#[inline]
fn footprint_overlaps(t: &Tri, hx: f32, hz: f32) -> bool {
    for i in 0..3 {
        let a = t[i];
        let b = t[if i == 2 { 0 } else { i + 1 }];
        let c = t[if i == 0 { 2 } else { i - 1 }];
        // Normal of edge a→b in (x, z), pointing away from the third corner.
        let (mut nx, mut nz) = (b.z - a.z, a.x - b.x);
        if nx * (c.x - a.x) + nz * (c.z - a.z) > 0.0 {
            nx = -nx;
            nz = -nz;
        }
        let edge = nx * a.x + nz * a.z;
        let reach = hx * nx.abs() + hz * nz.abs();
        if -reach > edge {
            return false; // the whole rectangle lies beyond this edge
        }
    }
    true
}

/// The highest and lowest heights of the part of the triangle over the rectangle
/// `|x| <= hx`, `|z| <= hz`, or `None` when no part is: exact, without building the clipped
/// polygon. A plane's extremes over the convex overlap lie at its corners, which are the ends
/// of the triangle's edges clipped to the rectangle (its own corners inside, edge crossings)
/// and the rectangle's corners inside the triangle.
#[inline]
fn footprint_height_range(t: &Tri, hx: f32, hz: f32) -> Option<(f32, f32)> {
    let (mut h, mut l) = clipped_edge_heights(t, hx, hz);
    // The rectangle's corners inside the triangle's footprint, at the triangle's plane (none
    // for a vertical triangle, whose footprint is a segment its edges already cover).
    let n = face_normal(t);
    if n.y != 0.0 {
        let cx = Vec4::new(-hx, hx, hx, -hx);
        let cz = Vec4::new(-hz, -hz, hz, hz);
        let s = Vec4::splat(n.y.signum());
        let mut inside = BVec4A::splat(true);
        for i in 0..3 {
            let (a, b) = (t[i], t[if i == 2 { 0 } else { i + 1 }]);
            // (b − a) × (c − a), its y: the side of edge a→b that c lies on.
            let e = Vec4::splat(b.z - a.z) * (cx - Vec4::splat(a.x))
                - Vec4::splat(b.x - a.x) * (cz - Vec4::splat(a.z));
            inside &= (e * s).cmpge(Vec4::ZERO);
        }
        if inside.any() {
            let (ymin, ymax) = (
                min(min(t[0].y, t[1].y), t[2].y),
                max(max(t[0].y, t[1].y), t[2].y),
            );
            let y = Vec4::splat(t[0].y)
                - (Vec4::splat(n.x) * (cx - Vec4::splat(t[0].x))
                    + Vec4::splat(n.z) * (cz - Vec4::splat(t[0].z)))
                    / Vec4::splat(n.y);
            let y = y.max(Vec4::splat(ymin)).min(Vec4::splat(ymax));
            h = h.max(Vec4::select(inside, y, Vec4::NEG_INFINITY));
            l = l.min(Vec4::select(inside, y, Vec4::INFINITY));
        }
    }
    let (h, l) = (h.max_element(), l.min_element());
    (h >= l).then_some((h, l))
}

/// The lowest height of the part of the triangle over the footprint when its highest, `h`,
/// lies above the box (`half.y`): only then can the whole part lie above it, which a downward
/// sweep moves away from. Otherwise `h` stands in: no lower height changes that answer.
#[inline]
fn lowest_if_above(t: &Tri, half: Vec3, h: f32) -> f32 {
    if h > half.y {
        footprint_height_range(t, half.x, half.z).map_or(h, |(_, l)| l)
    } else {
        h
    }
}

/// The highest height of the part of the triangle over the rectangle `|x| <= hx`,
/// `|z| <= hz`, or `None` when no part is: [`footprint_height_range`]'s first half, with less
/// work. A plane rises fastest toward one corner of the rectangle (the uphill one), and only
/// that corner can be the highest point of the overlap: at any other corner inside the
/// triangle the plane still rises along a side of the rectangle. So when the uphill corner lies
/// in the triangle it is the answer, and otherwise the clipped edges' ends are. Ground too steep
/// to divide by, and the rare overlap that neither test sees, take the whole test.
#[inline(always)]
fn footprint_top(t: &Tri, hx: f32, hz: f32) -> Option<f32> {
    let n = face_normal(t);
    if n.y.abs() <= 1e-3 * (n.x.abs() + n.z.abs()) {
        return footprint_height_range(t, hx, hz).map(|(h, _)| h);
    }
    // Heights change by −n.x / n.y along x: uphill is +x when n.x and n.y differ in sign.
    let cx = if n.x * n.y < 0.0 { hx } else { -hx };
    let cz = if n.z * n.y < 0.0 { hz } else { -hz };
    let edges = Edges::new(t);
    if edges.encloses(cx, cz, n.y) {
        let (ymin, ymax) = (
            min(min(t[0].y, t[1].y), t[2].y),
            max(max(t[0].y, t[1].y), t[2].y),
        );
        let y = t[0].y - (n.x * (cx - t[0].x) + n.z * (cz - t[0].z)) / n.y;
        return Some(min(max(y, ymin), ymax));
    }
    let (h, _) = edges.clipped_heights(hx, hz);
    let h = h.max_element();
    if h > f32::NEG_INFINITY {
        Some(h)
    } else if edges.encloses(0.0, 0.0, n.y) {
        // No edge meets the rectangle, yet its centre lies in the triangle: the whole
        // rectangle does, and rounding put the uphill corner outside. The whole test decides.
        footprint_height_range(t, hx, hz).map(|(h, _)| h)
    } else {
        None
    }
}

/// A triangle's three edges, one a lane (edge `i` from corner `i` to the next; the fourth lane
/// zero): what the corner test and the clipping share.
struct Edges {
    ax: Vec4,
    ay: Vec4,
    az: Vec4,
    by: Vec4,
    dx: Vec4,
    dy: Vec4,
    dz: Vec4,
}

impl Edges {
    #[inline(always)]
    fn new(t: &Tri) -> Self {
        // Coordinate `c` of each edge's start (`next == false`) or end.
        let lanes = |c: usize, next: bool| {
            let k = if next { [1, 2, 0] } else { [0, 1, 2] };
            Vec4::new(t[k[0]][c], t[k[1]][c], t[k[2]][c], 0.0)
        };
        let (ax, ay, az) = (lanes(0, false), lanes(1, false), lanes(2, false));
        let (bx, by, bz) = (lanes(0, true), lanes(1, true), lanes(2, true));
        Self {
            ax,
            ay,
            az,
            by,
            dx: bx - ax,
            dy: by - ay,
            dz: bz - az,
        }
    }

    /// Whether the point (`cx`, `cz`) lies on the inner side of all three edges, for a triangle
    /// whose normal has height `ny` (the corner test of [`footprint_height_range`], the same
    /// numbers, three edges at once).
    #[inline(always)]
    fn encloses(&self, cx: f32, cz: f32, ny: f32) -> bool {
        let e = self.dz * (Vec4::splat(cx) - self.ax) - self.dx * (Vec4::splat(cz) - self.az);
        (e * Vec4::splat(ny.signum())).cmpge(Vec4::ZERO).bitmask() & 7 == 7
    }

    /// [`clipped_edge_heights`] of these edges.
    #[inline(always)]
    fn clipped_heights(&self, hx: f32, hz: f32) -> (Vec4, Vec4) {
        let (ax, ay, az) = (self.ax, self.ay, self.az);
        let (dx, dy, dz) = (self.dx, self.dy, self.dz);
        // The part `a + d·s`, `s0 <= s <= s1`, inside both slabs. An edge parallel to a slab
        // keeps all of itself or nothing.
        let slab = |p: Vec4, d: Vec4, e: f32| {
            let parallel = d.cmpeq(Vec4::ZERO);
            let inv = Vec4::ONE / d;
            let (u, v) = ((Vec4::splat(-e) - p) * inv, (Vec4::splat(e) - p) * inv);
            let outside = parallel & p.abs().cmpgt(Vec4::splat(e));
            (
                Vec4::select(parallel, Vec4::NEG_INFINITY, u.min(v)),
                Vec4::select(
                    parallel,
                    Vec4::select(outside, Vec4::NEG_ONE, Vec4::INFINITY),
                    u.max(v),
                ),
            )
        };
        let (x0, x1) = slab(ax, dx, hx);
        let (z0, z1) = slab(az, dz, hz);
        let s0 = x0.max(Vec4::ZERO).max(z0);
        let s1 = x1.min(Vec4::ONE).min(z1);
        let edge = s0.cmple(s1) & BVec4A::new(true, true, true, false);
        let y0 = Vec4::select(s0.cmpeq(Vec4::ZERO), ay, ay + dy * s0);
        let y1 = Vec4::select(s1.cmpeq(Vec4::ONE), self.by, ay + dy * s1);
        (
            Vec4::select(edge, y0.max(y1), Vec4::NEG_INFINITY),
            Vec4::select(edge, y0.min(y1), Vec4::INFINITY),
        )
    }
}

/// The triangle's three edges clipped to the rectangle `|x| <= hx`, `|z| <= hz` (Liang–Barsky,
/// one edge a lane, SSE2 where there is one): the highest and lowest heights of each clipped
/// edge's ends, −∞ and +∞ where an edge misses the rectangle (and in the fourth lane).
#[inline(always)]
fn clipped_edge_heights(t: &Tri, hx: f32, hz: f32) -> (Vec4, Vec4) {
    Edges::new(t).clipped_heights(hx, hz)
}

/// The triangle clipped to the footprint's four side planes (`lo`, `hi`: its bounds).
#[inline]
fn clip_to_footprint(t: &Tri, half: Vec3, lo: Vec3, hi: Vec3) -> Poly {
    let mut poly = Poly::tri(t);
    if hi.x > half.x {
        poly.clip_by(|p| p.x - half.x);
    }
    if lo.x < -half.x {
        poly.clip_by(|p| -half.x - p.x);
    }
    if hi.z > half.z {
        poly.clip_by(|p| p.z - half.z);
    }
    if lo.z < -half.z {
        poly.clip_by(|p| -half.z - p.z);
    }
    poly
}

/// A triangle in a yaw-rotated box's frame: `(p·axis_x, p.y, p·axis_z)` for each corner.
#[inline]
pub(crate) fn to_box_frame(t: &Tri, axis_x: Vec3, axis_z: Vec3) -> Tri {
    let f = |p: Vec3| Vec3::new(p.dot(axis_x), p.y, p.dot(axis_z));
    [f(t[0]), f(t[1]), f(t[2])]
}

/// Every corner of `t` minus `origin` (spelled out: `array::map` is not always inlined in the
/// hot loops).
#[inline]
pub(crate) fn offset(t: &Tri, origin: Vec3) -> Tri {
    [t[0] - origin, t[1] - origin, t[2] - origin]
}

/// Back from a yaw-rotated box's frame to world axes (the inverse of [`to_box_frame`]).
#[inline]
pub(crate) fn from_box_frame(p: Vec3, axis_x: Vec3, axis_z: Vec3) -> Vec3 {
    axis_x * p.x + Vec3::Y * p.y + axis_z * p.z
}

/// The frame of a flat box (a rectangle with no height: a tilted sole) moving straight down, in
/// which it is level: horizontal offsets are measured along the rectangle's own axes (`u` along
/// its x, `v` along its z, projected onto the ground plane) and heights from the rectangle's
/// plane. The map is affine and leaves vertical motion vertical, so the rectangle's first contact
/// with a triangle is the footprint narrow phase's ([`sweep_down_toi`], [`sweep_down_local`] with
/// no height) on the triangle in this frame: the highest point of the triangle over the
/// rectangle, by its height above the rectangle's plane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FlatFrame {
    axis_x: Vec3,
    axis_z: Vec3,
    /// The inverse of `(u, v) → u·axis_x + v·axis_z` on the ground plane, row by row.
    inv: [f32; 4],
}

impl FlatFrame {
    /// The frame of a rectangle with unit axes `axis_x`, `axis_z`, or `None` when it is tilted
    /// 60° or more (its footprint then too thin to divide by safely; the separating axes take
    /// it).
    #[inline]
    pub(crate) fn new(axis_x: Vec3, axis_z: Vec3) -> Option<Self> {
        // The footprint's area over the rectangle's: the y of its normal, `axis_z × axis_x`.
        let det = axis_x.x * axis_z.z - axis_z.x * axis_x.z;
        (det > 0.5).then(|| {
            let r = 1.0 / det;
            Self {
                axis_x,
                axis_z,
                inv: [axis_z.z * r, -axis_z.x * r, -axis_x.z * r, axis_x.x * r],
            }
        })
    }

    /// A point relative to the rectangle's centre, as `(u, height above the plane, v)`.
    #[inline]
    pub(crate) fn level(&self, p: Vec3) -> Vec3 {
        let u = self.inv[0] * p.x + self.inv[1] * p.z;
        let v = self.inv[2] * p.x + self.inv[3] * p.z;
        Vec3::new(u, p.y - (u * self.axis_x.y + v * self.axis_z.y), v)
    }

    /// Every corner of `t` (relative to the centre) in the frame.
    #[inline]
    pub(crate) fn tri(&self, t: &Tri) -> Tri {
        [self.level(t[0]), self.level(t[1]), self.level(t[2])]
    }

    /// Back to world axes, relative to the centre (the inverse of [`level`](Self::level)).
    #[inline]
    pub(crate) fn world(&self, q: Vec3) -> Vec3 {
        self.axis_x * q.x + self.axis_z * q.z + Vec3::Y * q.y
    }
}

/// General continuous box–triangle test by separating axes: box with rotation `rot` (columns are
/// its unit axes) and half extents `half`, centred at the origin, moving along unit `dir` for up to
/// `max_distance`. (The terrain queries use its two halves: [`sweep_box_tri_time`] in the search
/// and [`contact_point`] for the hit kept.)
#[cfg(test)]
pub(crate) fn sweep_box_tri(
    t: &Tri,
    rot: &Mat3,
    half: Vec3,
    dir: Vec3,
    max_distance: f32,
) -> Option<LocalHit> {
    let mut h = sweep_box_tri_time(t, rot, half, dir, max_distance)?;
    h.point = contact_point(t, rot, half, dir * h.toi);
    Some(h)
}

/// General continuous box–triangle test by separating axes (as `sweep_box_tri`, the tests'
/// whole form), without the contact point (left at the origin): the search's test; the contact
/// of the one hit kept is found after by [`contact_point`].
pub(crate) fn sweep_box_tri_time(
    t: &Tri,
    rot: &Mat3,
    half: Vec3,
    dir: Vec3,
    max_distance: f32,
) -> Option<LocalHit> {
    // In the box's own frame the box is axis-aligned: its axes are the unit axes, an axis's
    // half-width of the box is `half · |axis|`, and each box axis crossed with an edge is an
    // edge's components swapped (no products of rotations on every axis).
    let to_box = rot.transpose();
    let p = [to_box * t[0], to_box * t[1], to_box * t[2]];
    let d = to_box * dir;
    let edges = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
    let n = edges[0].cross(p[2] - p[0]);
    let scale = edges[0]
        .length_squared()
        .max(edges[1].length_squared())
        .max(half.length_squared());
    // The 13 axes, four at a time (three lanes of padding, never valid): the face normal, the
    // box's axes, then their crosses with the edges. Every axis is worked out (no early exit):
    // the divisions of four run at once instead of one after another.
    let mut axes = [[0.0f32; 16]; 3];
    let mut put = |k: usize, l: Vec3| (axes[0][k], axes[1][k], axes[2][k]) = (l.x, l.y, l.z);
    put(0, n);
    put(1, Vec3::X);
    put(2, Vec3::Y);
    put(3, Vec3::Z);
    for (j, e) in edges.iter().enumerate() {
        put(4 + j, Vec3::new(0.0, -e.z, e.y)); // x × e
        put(7 + j, Vec3::new(e.z, 0.0, -e.x)); // y × e
        put(10 + j, Vec3::new(-e.y, e.x, 0.0)); // z × e
    }
    let lane = |v: f32| Vec4::splat(v);
    let dot =
        |q: Vec3, (x, y, z): (Vec4, Vec4, Vec4)| lane(q.x) * x + lane(q.y) * y + lane(q.z) * z;
    let (mut enters, mut speeds) = ([f32::NEG_INFINITY; 16], [0.0f32; 16]);
    let (mut enter, mut exit) = (Vec4::NEG_INFINITY, Vec4::INFINITY);
    let mut separated = BVec4A::FALSE;
    for g in (0..16).step_by(4) {
        let l = (
            Vec4::from_slice(&axes[0][g..]),
            Vec4::from_slice(&axes[1][g..]),
            Vec4::from_slice(&axes[2][g..]),
        );
        // Parallel edge pairs give no axis; skip them.
        let valid = (l.0 * l.0 + l.1 * l.1 + l.2 * l.2).cmpgt(lane(1e-12 * scale * scale));
        let r = lane(half.x) * l.0.abs() + lane(half.y) * l.1.abs() + lane(half.z) * l.2.abs();
        let (p0, p1, p2) = (dot(p[0], l), dot(p[1], l), dot(p[2], l));
        let lo = p0.min(p1).min(p2) - r;
        let hi = p0.max(p1).max(p2) + r;
        let s = dot(d, l);
        // Not moving along the axis: overlapping throughout, or separated for good.
        let still = s.cmpeq(Vec4::ZERO);
        separated |= valid & still & (lo.cmpgt(Vec4::ZERO) | hi.cmplt(Vec4::ZERO));
        let forward = s.cmpgt(Vec4::ZERO);
        let (q0, q1) = (lo / s, hi / s);
        let moving = valid & !still;
        let a = Vec4::select(moving, Vec4::select(forward, q0, q1), Vec4::NEG_INFINITY);
        let b = Vec4::select(moving, Vec4::select(forward, q1, q0), Vec4::INFINITY);
        a.write_to_slice(&mut enters[g..]);
        s.write_to_slice(&mut speeds[g..]);
        enter = enter.max(a);
        exit = exit.min(b);
    }
    let (enter, exit) = (enter.max_element(), exit.min_element());
    // Separated on an axis for the whole sweep, or first touching beyond the reach.
    if separated.any() || exit < 0.0 || enter > max_distance || enter > exit {
        return None;
    }
    // The first axis that sets the entry, facing against the motion.
    let enter_axis = enters.iter().position(|&a| a == enter).map_or(n, |k| {
        let l = Vec3::new(axes[0][k], axes[1][k], axes[2][k]);
        if speeds[k] > 0.0 { -l } else { l }
    });
    let back_face = n.dot(d) > 0.0;
    let start_inside = enter <= 0.0;
    let toi = enter.max(0.0);
    let normal = if start_inside {
        let n = (*rot * n).normalize_or(-dir);
        if n.dot(dir) > 0.0 { -n } else { n }
    } else {
        (*rot * enter_axis).normalize_or(-dir)
    };
    Some(LocalHit {
        toi,
        point: Vec3::ZERO,
        normal,
        start_inside,
        back_face,
    })
}

/// Where a box touches a triangle: the mean of the triangle clipped to the box (slightly grown).
pub(crate) fn contact_point(t: &Tri, rot: &Mat3, half: Vec3, center: Vec3) -> Vec3 {
    let grow = 1e-4 + 1e-5 * half.max_element();
    let mut poly = Poly::tri(t);
    for (axis, h) in [
        (rot.x_axis, half.x),
        (rot.y_axis, half.y),
        (rot.z_axis, half.z),
    ] {
        let c = center.dot(axis);
        poly.clip(axis, c + h + grow);
        poly.clip(-axis, -(c - h - grow));
    }
    if poly.n == 0 {
        // Numerically lost contact: the triangle's closest vertex to the box centre.
        return *t
            .iter()
            .min_by(|a, b| {
                a.distance_squared(center)
                    .total_cmp(&b.distance_squared(center))
            })
            .unwrap_or(&t[0]);
    }
    poly.v[..poly.n].iter().copied().sum::<Vec3>() / poly.n as f32
}

/// What a straight-down ray test needs of a triangle, whatever the ray: a corner, the edges
/// from it and the reciprocal of the footprint's doubled signed area ([`ray_down`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DownTri {
    c0: Vec3,
    e1: Vec3,
    e2: Vec3,
    inv: f32,
}

/// The triangle's part of [`ray_down`], shared by every ray of a batch; `None` for a vertical
/// triangle (no footprint to hit).
#[inline]
pub(crate) fn down_tri(t: &Tri) -> Option<DownTri> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    // Möller–Trumbore's determinant for the direction −Y.
    let det = e1.z * e2.x - e1.x * e2.z;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    Some(DownTri {
        c0: t[0],
        e1,
        e2,
        inv: 1.0 / det,
    })
}

/// A ray straight down (−Y) from `origin` against a triangle, two-sided: Möller–Trumbore with
/// the direction's zeros dropped, its division made once per triangle. Returns
/// `(distance, back_face)`.
#[inline]
pub(crate) fn ray_down(t: &DownTri, origin: Vec3, max_distance: f32) -> Option<(f32, bool)> {
    let s = origin - t.c0;
    let u = (s.z * t.e2.x - s.x * t.e2.z) * t.inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let v = (s.x * t.e1.z - s.z * t.e1.x) * t.inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    // The hit is `c0 + u·e1 + v·e2`, straight below the origin.
    let d = s.y - (u * t.e1.y + v * t.e2.y);
    (d >= 0.0 && d <= max_distance).then_some((d, t.inv < 0.0))
}

impl DownTri {
    /// Whether a ray straight down meets the triangle's back face (its footprint is clockwise).
    #[inline]
    pub(crate) fn back_face(&self) -> bool {
        self.inv < 0.0
    }

    /// [`ray_down`] for four rays at once, one a lane (origins `x`, `y`, `z`, reaches
    /// `max_distance`): which hit, and their distances (meaningful where they hit). The same
    /// arithmetic, lane by lane, so each lane's answer is `ray_down`'s.
    #[inline]
    pub(crate) fn ray_down_lanes(
        &self,
        x: Vec4,
        y: Vec4,
        z: Vec4,
        max_distance: Vec4,
    ) -> (BVec4A, Vec4) {
        let splat = Vec4::splat;
        let (sx, sy, sz) = (
            x - splat(self.c0.x),
            y - splat(self.c0.y),
            z - splat(self.c0.z),
        );
        let u = (sz * splat(self.e2.x) - sx * splat(self.e2.z)) * splat(self.inv);
        let v = (sx * splat(self.e1.z) - sz * splat(self.e1.x)) * splat(self.inv);
        let d = sy - (u * splat(self.e1.y) + v * splat(self.e2.y));
        let beyond = v.cmplt(Vec4::ZERO) | (u + v).cmpgt(Vec4::ONE);
        let hit = u.cmpge(Vec4::ZERO)
            & u.cmple(Vec4::ONE)
            & !beyond
            & d.cmpge(Vec4::ZERO)
            & d.cmple(max_distance);
        (hit, d)
    }
}

/// Ray–triangle (Möller–Trumbore), two-sided. Returns `(distance, back_face)`.
pub(crate) fn ray_tri(t: &Tri, dir: Vec3, max_distance: f32) -> Option<(f32, bool)> {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = -t[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let d = e2.dot(q) * inv;
    (d >= 0.0 && d <= max_distance).then_some((d, det < 0.0))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn floor(y: f32) -> Tri {
        [
            Vec3::new(-5.0, y, -5.0),
            Vec3::new(-5.0, y, 5.0),
            Vec3::new(5.0, y, -5.0),
        ]
    }

    /// Reproducible numbers in `[-1, 1]` (xorshift32) from a non-zero seed.
    pub(crate) fn uniform(mut x: u32) -> impl FnMut() -> f32 {
        move || {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            (x as f32 / u32::MAX as f32) * 2.0 - 1.0
        }
    }

    #[test]
    fn the_search_test_agrees_with_the_full_narrow_phase() {
        // Random triangles near a foot box, a third of them level (floors, treads) and some
        // vertical (risers): the time-only test must give exactly the full test's answer.
        let mut next = uniform(0x9e37_79b9);
        let half = Vec3::new(0.06, 0.05, 0.13);
        let (mut hits, mut level_hits) = (0, 0);
        for k in 0..20_000 {
            let mut t: Tri = [0; 3].map(|_| Vec3::new(next() * 0.4, next() * 0.3, next() * 0.5));
            match k % 3 {
                0 => {
                    let y = t[0].y.min(0.2) - 0.1;
                    t.iter_mut().for_each(|p| p.y = y);
                }
                1 if k % 6 == 1 => {
                    // Vertical: all three corners on one plane x = c.
                    let c = next() * 0.1;
                    t.iter_mut().for_each(|p| p.x = c);
                }
                _ => {}
            }
            let reach = 0.3 + next().abs();
            let fast = sweep_down_toi(&t, half, reach);
            let full = sweep_down_local(&t, half, reach);
            assert_eq!(
                fast,
                full.map(|h| (h.toi, h.start_inside)),
                "triangle {t:?}"
            );
            if fast.is_some() {
                hits += 1;
                if k % 3 == 0 {
                    level_hits += 1;
                }
            }
        }
        assert!(
            hits > 2000 && level_hits > 500,
            "{hits} hits, {level_hits} level"
        );
    }

    /// A random triangle around a foot's footprint: within a few decimetres of its centre, or
    /// (`wide`) up to 2 m out, often covering it whole; `vertical` puts all three corners on one
    /// plane `x = c`.
    fn around_footprint(next: &mut impl FnMut() -> f32, wide: bool, vertical: bool) -> Tri {
        let scale = if wide { 2.0 } else { 0.3 };
        let mut t: Tri =
            [0; 3].map(|_| Vec3::new(next() * scale, next() * 0.3, next() * scale * 1.5));
        if vertical {
            let c = next() * 0.1;
            t.iter_mut().for_each(|p| p.x = c);
        }
        t
    }

    #[test]
    fn footprint_heights_match_the_clipped_polygon() {
        // The exact heights without a polygon against Sutherland–Hodgman clipping, on random
        // triangles around the footprint (some vertical, some covering it whole).
        let mut next = uniform(0x2545_f491);
        let half = Vec3::new(0.06, 0.05, 0.13);
        let (mut both, mut covering) = (0, 0);
        for k in 0..50_000 {
            let t = around_footprint(&mut next, k % 10 == 0, k % 7 == 0);
            let lo = t[0].min(t[1]).min(t[2]);
            let hi = t[0].max(t[1]).max(t[2]);
            let poly = clip_to_footprint(&t, half, lo, hi);
            let clipped = (poly.n > 0).then(|| {
                poly.v[..poly.n]
                    .iter()
                    .fold((f32::NEG_INFINITY, f32::INFINITY), |(h, l), p| {
                        (h.max(p.y), l.min(p.y))
                    })
            });
            let exact = footprint_height_range(&t, half.x, half.z);
            match (clipped, exact) {
                (Some(c), Some(e)) => {
                    assert!(
                        (c.0 - e.0).abs() < 1e-5 && (c.1 - e.1).abs() < 1e-5,
                        "triangle {t:?}: clipped {c:?}, exact {e:?}"
                    );
                    both += 1;
                    // A corner of the footprint inside the triangle (found by the corner test).
                    if poly.v[..poly.n]
                        .iter()
                        .any(|p| p.x.abs() == half.x && p.z.abs() == half.z)
                    {
                        covering += 1;
                    }
                }
                (None, None) => {}
                // Only a sliver of zero area may be seen by one and not the other.
                (c, e) => {
                    let (h, l) = c.or(e).unwrap();
                    assert!(
                        (h - l).abs() < 1e-4,
                        "triangle {t:?}: clipped {c:?}, exact {e:?}"
                    );
                }
            }
        }
        assert!(
            both > 10_000 && covering > 50,
            "{both} overlapping, {covering} with a footprint corner inside"
        );
    }

    #[test]
    fn the_top_alone_matches_the_whole_height_range() {
        // The uphill-corner shortcut and the edges-only path against the whole test (edges and
        // all four corners) on random triangles around the footprint: some covering it whole,
        // some steep or vertical (the whole test's path), some reaching only a corner.
        let mut next = uniform(0x6c07_8965);
        let half = Vec3::new(0.06, 0.05, 0.13);
        let (mut corner, mut edges, mut both) = (0, 0, 0);
        for k in 0..60_000 {
            let t = around_footprint(&mut next, k % 8 == 0, k % 11 == 0);
            let whole = footprint_height_range(&t, half.x, half.z);
            let top = footprint_top(&t, half.x, half.z);
            match (whole, top) {
                (Some((h, _)), Some(top)) => {
                    assert!(
                        (h - top).abs() <= 1e-6 * (1.0 + h.abs()),
                        "{t:?}: {h} vs {top}"
                    );
                    both += 1;
                    let n = face_normal(&t);
                    let cx = if n.x * n.y < 0.0 { half.x } else { -half.x };
                    let cz = if n.z * n.y < 0.0 { half.z } else { -half.z };
                    let inside = (0..3).all(|i| {
                        let (a, b) = (t[i], t[(i + 1) % 3]);
                        ((b.z - a.z) * (cx - a.x) - (b.x - a.x) * (cz - a.z)) * n.y.signum() >= 0.0
                    });
                    if inside { corner += 1 } else { edges += 1 }
                }
                (None, None) => {}
                // Only a sliver of zero area may be seen by one and not the other.
                (Some((h, l)), None) => assert!(h - l < 1e-4, "{t:?}: only the whole test"),
                (None, Some(_)) => panic!("{t:?}: only the top"),
            }
        }
        assert!(
            both > 10_000 && corner > 1_000 && edges > 1_000,
            "{both}: {corner} by the corner, {edges} by the edges"
        );
    }

    fn sweep_down_tri(t: &Tri, ax: Vec3, az: Vec3, half: Vec3, d: f32) -> Option<LocalHit> {
        sweep_down_local(&to_box_frame(t, ax, az), half, d)
    }

    #[test]
    fn sweep_down_lands_on_flat_floor() {
        let h = sweep_down_tri(
            &floor(-1.0),
            Vec3::X,
            Vec3::Z,
            Vec3::new(0.1, 0.05, 0.2),
            2.0,
        )
        .unwrap();
        assert!((h.toi - 0.95).abs() < 1e-6);
        assert!(!h.start_inside && !h.back_face);
        assert!((h.normal - Vec3::Y).length() < 1e-6);
        let sat = sweep_box_tri(
            &floor(-1.0),
            &Mat3::IDENTITY,
            Vec3::new(0.1, 0.05, 0.2),
            Vec3::NEG_Y,
            2.0,
        )
        .unwrap();
        assert!((sat.toi - 0.95).abs() < 1e-6);
        assert!((sat.point.y + 1.0).abs() < 1e-3);
    }

    #[test]
    fn sweep_down_start_inside_and_above() {
        let h = sweep_down_tri(&floor(0.0), Vec3::X, Vec3::Z, Vec3::splat(0.1), 2.0).unwrap();
        assert!(h.start_inside && h.toi == 0.0);
        assert!(sweep_down_tri(&floor(0.5), Vec3::X, Vec3::Z, Vec3::splat(0.1), 2.0).is_none());
        let sat = sweep_box_tri(
            &floor(0.0),
            &Mat3::IDENTITY,
            Vec3::splat(0.1),
            Vec3::NEG_Y,
            2.0,
        )
        .unwrap();
        assert!(sat.start_inside);
    }

    #[test]
    fn ray_hits_front_and_back() {
        let (d, back) = ray_tri(&floor(-2.0), Vec3::NEG_Y, 5.0).unwrap();
        assert!((d - 2.0).abs() < 1e-6 && !back);
        let (_, back) = ray_tri(&floor(2.0), Vec3::Y, 5.0).unwrap();
        assert!(back);
        assert!(ray_tri(&floor(-2.0), Vec3::NEG_Y, 1.0).is_none());
    }

    #[test]
    fn straight_down_rays_in_lanes_are_each_the_single_ray_test() {
        let mut r = uniform(0x51ed_270b);
        let mut hits = 0;
        for _ in 0..20_000 {
            let t: Tri = [0, 1, 2].map(|_| Vec3::new(r(), r() * 0.5, r()));
            let Some(down) = down_tri(&t) else { continue };
            let o: [Vec3; 4] = core::array::from_fn(|_| Vec3::new(r(), 0.2 + r() * 0.5, r()));
            let reach: [f32; 4] = core::array::from_fn(|_| r() * 0.8);
            let lane = |f: fn(&Vec3) -> f32| Vec4::new(f(&o[0]), f(&o[1]), f(&o[2]), f(&o[3]));
            let (hit, d) = down.ray_down_lanes(
                lane(|o| o.x),
                lane(|o| o.y),
                lane(|o| o.z),
                Vec4::from_array(reach),
            );
            for k in 0..4 {
                let one = ray_down(&down, o[k], reach[k]);
                assert_eq!(hit.test(k), one.is_some(), "{t:?} from {}", o[k]);
                if let Some((dist, back)) = one {
                    assert_eq!(d[k].to_bits(), dist.to_bits());
                    assert_eq!(back, down.back_face());
                    hits += 1;
                }
            }
        }
        assert!(hits > 1000, "{hits} hits: the test must see many");
    }

    #[test]
    fn straight_down_rays_match_the_general_test() {
        let mut r = uniform(0x9e37_79b9);
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..50_000 {
            let t: Tri = [0, 1, 2].map(|_| Vec3::new(r(), r() * 0.5, r()));
            let origin = Vec3::new(r(), 1.0 + r() * 0.5, r());
            let reach = 1.0 + r() * 0.6;
            let general = ray_tri(&offset(&t, origin), Vec3::NEG_Y, reach);
            let down = down_tri(&t).and_then(|d| ray_down(&d, origin, reach));
            match (general, down) {
                (Some((a, back_a)), Some((b, back_b))) => {
                    assert!((a - b).abs() < 1e-5, "{a} vs {b} for {t:?} from {origin}");
                    assert_eq!(back_a, back_b);
                    hits += 1;
                }
                (None, None) => misses += 1,
                (a, b) => {
                    // Only on an edge or at the reach, where rounding decides.
                    let d = a.or(b).unwrap().0;
                    let near_reach = (d - reach).abs() < 1e-5 || d.abs() < 1e-5;
                    let (lo, hi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
                    let on_edge = (0..3).any(|i| {
                        let (p, q) = (t[i], t[(i + 1) % 3]);
                        let e = (q.x - p.x, q.z - p.z);
                        let w = (origin.x - p.x, origin.z - p.z);
                        let len = (e.0 * e.0 + e.1 * e.1).sqrt();
                        (e.0 * w.1 - e.1 * w.0).abs() < 1e-5 * len.max(1e-6)
                    });
                    assert!(
                        near_reach || on_edge || lo.x == hi.x || lo.z == hi.z,
                        "{a:?} vs {b:?} for {t:?} from {origin}"
                    );
                }
            }
        }
        assert!(
            hits > 1_000 && misses > 1_000,
            "{hits} hits, {misses} misses"
        );
    }
}
