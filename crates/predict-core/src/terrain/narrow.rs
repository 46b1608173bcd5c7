//! Exact narrow phases: one box or ray against one triangle.
//!
//! Every function works in coordinates relative to the query's origin (the box centre or ray
//! origin), so that terrain far from the world origin (1e5 m) keeps sub-millimetre precision.

use glam::{Mat3, Vec3};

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

/// Vertical sweep of a yaw-rotated box straight down (−Y), exact by clipping.
///
/// `t` holds the triangle in the box's own frame: `x` and `z` along the box's horizontal axes,
/// `y` up, relative to the box centre. The box is a vertical prism over its footprint, so it
/// first touches the triangle where the part of the triangle over the footprint is highest.
/// The returned contact point is in the same frame.
#[inline]
pub(crate) fn sweep_down_local(t: &Tri, half: Vec3, max_distance: f32) -> Option<LocalHit> {
    let bottom = -half.y;
    let top = half.y;
    let lo = t[0].min(t[1]).min(t[2]);
    let hi = t[0].max(t[1]).max(t[2]);
    // Rejects on the footprint's own axes, and on height against the sweep's reach.
    if lo.x > half.x
        || hi.x < -half.x
        || lo.z > half.z
        || hi.z < -half.z
        || hi.y < bottom - max_distance
    {
        return None;
    }
    let (top_y, low_y, point) =
        if lo.x >= -half.x && hi.x <= half.x && lo.z >= -half.z && hi.z <= half.z {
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
            if poly.n == 0 {
                return None;
            }
            let (mut h, mut l) = (f32::NEG_INFINITY, f32::INFINITY);
            for p in &poly.v[..poly.n] {
                h = h.max(p.y);
                l = l.min(p.y);
            }
            // Out of reach, or wholly above the box: no hit, and no contact to work out.
            if h < bottom - max_distance || l > top {
                return None;
            }
            // Contact: the mean of the clipped vertices at the highest height (a face, an edge or a point).
            let eps = 1e-6 * (1.0 + h.abs());
            let (mut sum, mut count) = (Vec3::ZERO, 0.0);
            for p in &poly.v[..poly.n] {
                if p.y >= h - eps {
                    sum += *p;
                    count += 1.0;
                }
            }
            (h, l, sum / count)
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

/// General continuous box–triangle test by separating axes: box with rotation `rot` (columns are
/// its unit axes) and half extents `half`, centred at the origin, moving along unit `dir` for up to
/// `max_distance`.
pub(crate) fn sweep_box_tri(
    t: &Tri,
    rot: &Mat3,
    half: Vec3,
    dir: Vec3,
    max_distance: f32,
) -> Option<LocalHit> {
    let axes = [rot.x_axis, rot.y_axis, rot.z_axis];
    let edges = [t[1] - t[0], t[2] - t[1], t[0] - t[2]];
    let n = edges[0].cross(t[2] - t[0]);
    let scale = edges[0]
        .length_squared()
        .max(edges[1].length_squared())
        .max(half.length_squared());
    let mut enter = f32::NEG_INFINITY;
    let mut exit = f32::INFINITY;
    let mut enter_axis = n;

    let mut test = |l: Vec3| -> bool {
        let ll = l.length_squared();
        // Parallel edge pairs give no axis; skip them.
        if !(ll > 1e-12 * scale * scale) {
            return true;
        }
        let r = half.x * axes[0].dot(l).abs()
            + half.y * axes[1].dot(l).abs()
            + half.z * axes[2].dot(l).abs();
        let p0 = t[0].dot(l);
        let p1 = t[1].dot(l);
        let p2 = t[2].dot(l);
        let lo = p0.min(p1).min(p2) - r;
        let hi = p0.max(p1).max(p2) + r;
        let s = dir.dot(l);
        if s == 0.0 {
            return lo <= 0.0 && hi >= 0.0;
        }
        let (a, b) = if s > 0.0 {
            (lo / s, hi / s)
        } else {
            (hi / s, lo / s)
        };
        if a > enter {
            enter = a;
            enter_axis = if s > 0.0 { -l } else { l };
        }
        exit = exit.min(b);
        // Separated on this axis for the whole sweep, or first touching beyond the reach.
        enter <= exit && enter <= max_distance && exit >= 0.0
    };

    if !test(n) {
        return None;
    }
    for a in axes {
        if !test(a) {
            return None;
        }
    }
    for a in axes {
        for e in edges {
            if !test(a.cross(e)) {
                return None;
            }
        }
    }
    if exit < 0.0 || enter > max_distance || enter > exit {
        return None;
    }
    let back_face = n.dot(dir) > 0.0;
    let start_inside = enter <= 0.0;
    let toi = enter.max(0.0);
    let normal = if start_inside {
        let n = n.normalize_or(-dir);
        if n.dot(dir) > 0.0 { -n } else { n }
    } else {
        enter_axis.normalize_or(-dir)
    };
    let point = contact_point(t, rot, half, dir * toi);
    Some(LocalHit {
        toi,
        point,
        normal,
        start_inside,
        back_face,
    })
}

/// Where a box touches a triangle: the mean of the triangle clipped to the box (slightly grown).
fn contact_point(t: &Tri, rot: &Mat3, half: Vec3, center: Vec3) -> Vec3 {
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
mod tests {
    use super::*;

    fn floor(y: f32) -> Tri {
        [
            Vec3::new(-5.0, y, -5.0),
            Vec3::new(-5.0, y, 5.0),
            Vec3::new(5.0, y, -5.0),
        ]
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
}
