//! Transition filtering: the upper convex hull of the swing's ground profile (SPEC §4 step 4).
//!
//! The raw swing path is an upward-convex arc, while the line through every transition point hugs
//! the terrain. Keeping only the points on the upper convex hull of start, transition points and
//! end gives a path that never dips into a gap and clears every bump between them.

use glam::Vec2;

/// Most points a hull holds: the start, up to 32 transition points, and the end.
pub const MAX_HULL_POINTS: usize = 34;

/// An upper-convex polyline over progress along the swing: `x` is horizontal distance from the
/// swing start (metres), `y` the ground (sole) height in world space (metres).
// The length and the highest point's index first: a short hull is read in the cache lines its
// points start in. Only the first `len` points mean anything: a hull rebuilt in place writes no
// more than it keeps, and equality compares those alone.
#[derive(Clone, Copy)]
#[repr(C)]
pub struct UpperHull {
    len: u32,
    /// Index of the highest point (the first of equals); 0 when empty.
    peak: u32,
    points: [Vec2; MAX_HULL_POINTS],
}

impl Default for UpperHull {
    fn default() -> Self {
        Self {
            points: [Vec2::ZERO; MAX_HULL_POINTS],
            len: 0,
            peak: 0,
        }
    }
}

impl PartialEq for UpperHull {
    fn eq(&self, other: &Self) -> bool {
        self.points() == other.points()
    }
}

impl core::fmt::Debug for UpperHull {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("UpperHull")
            .field("points", &self.points())
            .finish()
    }
}

/// Twice the signed area of the triangle `o, a, b`: positive when `b` is left of `o → a`.
#[inline]
fn cross(o: Vec2, a: Vec2, b: Vec2) -> f32 {
    (a - o).perp_dot(b - o)
}

impl UpperHull {
    /// The upper hull of `points`, which must be sorted by `x` (ties allowed). Andrew's monotone
    /// chain, upper half only: O(n), no allocation. At most [`MAX_HULL_POINTS`] points are read.
    #[must_use]
    pub fn from_sorted(points: &[Vec2]) -> Self {
        let mut hull = Self::default();
        hull.set_from_sorted(points);
        hull
    }

    /// Makes this the upper hull of `points` (sorted by `x`), as [`from_sorted`](Self::from_sorted)
    /// does, in place: only the kept points are written (a hull in memory that is not in cache
    /// costs a write per line).
    ///
    /// ```
    /// # use predict_core::glam::Vec2;
    /// # use predict_core::predict::hull::UpperHull;
    /// let mut hull = UpperHull::from_sorted(&[Vec2::ZERO, Vec2::new(0.5, 0.3), Vec2::X]);
    /// // Reused for the next swing: a dip is dropped, nothing of the last hull is left.
    /// hull.set_from_sorted(&[Vec2::ZERO, Vec2::new(0.5, -0.2), Vec2::X]);
    /// assert_eq!(hull.points(), &[Vec2::ZERO, Vec2::X]);
    /// assert_eq!(hull.height_at(0.5), Some(0.0));
    /// ```
    pub fn set_from_sorted(&mut self, points: &[Vec2]) {
        let mut len = 0;
        for &p in points.iter().take(MAX_HULL_POINTS) {
            // Equal x: keep the higher point only.
            if len > 0 && self.points[len - 1].x == p.x {
                if self.points[len - 1].y >= p.y {
                    continue;
                }
                len -= 1;
            }
            // Drop points that would make a concave (upward-dipping) turn.
            while len >= 2 && cross(self.points[len - 2], self.points[len - 1], p) >= 0.0 {
                len -= 1;
            }
            self.points[len] = p;
            len += 1;
        }
        let mut peak = 0;
        for (i, p) in self.points[..len].iter().enumerate() {
            if p.y > self.points[peak].y {
                peak = i;
            }
        }
        // At most MAX_HULL_POINTS, which a u32 holds.
        (self.len, self.peak) = (len as u32, peak as u32);
    }

    /// Empties the hull.
    pub fn clear(&mut self) {
        (self.len, self.peak) = (0, 0);
    }

    /// Makes this a copy of `other`, writing only its points (not the whole array, as `=` does).
    pub fn assign(&mut self, other: &Self) {
        let p = other.points();
        self.points[..p.len()].copy_from_slice(p);
        (self.len, self.peak) = (other.len, other.peak);
    }

    /// The hull's vertices, sorted by `x`.
    #[inline]
    #[must_use]
    pub fn points(&self) -> &[Vec2] {
        &self.points[..self.len as usize]
    }

    /// The hull's height at progress `x`, clamped to its ends; `None` for an empty hull.
    #[inline]
    #[must_use]
    pub fn height_at(&self, x: f32) -> Option<f32> {
        let p = self.points();
        let (first, last) = (p.first()?, p.last()?);
        if x <= first.x {
            return Some(first.y);
        }
        if x >= last.x {
            return Some(last.y);
        }
        let i = p.partition_point(|q| q.x <= x);
        let (a, b) = (p[i - 1], p[i]);
        Some(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x))
    }

    /// The highest the hull gets over `[a, b]` (clamped to its ends); `None` for an empty hull.
    ///
    /// The hull rises to its highest point and falls after it, so that point is the answer when
    /// it lies in the span, and otherwise the span's end nearer to it: one lookup at most, and
    /// no pass over the points (a swinging foot asks every frame).
    #[inline]
    #[must_use]
    pub fn max_over(&self, a: f32, b: f32) -> Option<f32> {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        let top = *self.points().get(self.peak as usize)?;
        if top.x < a {
            self.height_at(a)
        } else if top.x > b {
            self.height_at(b)
        } else {
            Some(top.y)
        }
    }

    /// Reads one point of every cache line the points take (to bring them in early); the
    /// value means nothing.
    #[inline]
    pub(crate) fn warm(&self) -> f32 {
        self.points().iter().step_by(8).map(|p| p.y).sum()
    }

    /// The highest point of the hull.
    #[must_use]
    pub fn max_height(&self) -> Option<f32> {
        self.points().get(self.peak as usize).map(|p| p.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_drops_dips_and_keeps_bumps() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.2, -0.3),
            Vec2::new(0.4, 0.2),
            Vec2::new(0.6, 0.1),
            Vec2::new(1.0, 0.0),
        ];
        let h = UpperHull::from_sorted(&pts);
        assert_eq!(
            h.points(),
            &[
                Vec2::new(0.0, 0.0),
                Vec2::new(0.4, 0.2),
                Vec2::new(1.0, 0.0)
            ]
        );
        assert!((h.height_at(0.2).unwrap() - 0.1).abs() < 1e-6);
        assert_eq!(h.height_at(-1.0), Some(0.0));
        assert_eq!(h.max_height(), Some(0.2));
        assert_eq!(h.max_over(0.1, 0.5), Some(0.2));
        assert!((h.max_over(0.6, 0.8).unwrap() - h.height_at(0.6).unwrap()).abs() < 1e-6);
    }

    #[test]
    fn max_over_is_the_highest_of_the_span_on_random_hulls() {
        // A small LCG: deterministic, no dependency.
        let mut seed = 0x2545_f491_u32;
        let mut next = move || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        for _ in 0..200 {
            let n = 2 + (next() * 30.0) as usize;
            let mut x = 0.0;
            let pts: alloc::vec::Vec<Vec2> = (0..n)
                .map(|_| {
                    x += 0.01 + next() * 0.1;
                    Vec2::new(x, next() * 0.4 - 0.2)
                })
                .collect();
            let h = UpperHull::from_sorted(&pts);
            let hp = h.points();
            let brute_top = hp.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(h.max_height(), Some(brute_top));
            for _ in 0..20 {
                let (a, b) = (next() * (x + 0.4) - 0.2, next() * (x + 0.4) - 0.2);
                let (lo, hi) = (a.min(b), a.max(b));
                // The ends and every point between them.
                let brute = hp
                    .iter()
                    .filter(|p| p.x > lo && p.x < hi)
                    .map(|p| p.y)
                    .fold(
                        h.height_at(lo).unwrap().max(h.height_at(hi).unwrap()),
                        f32::max,
                    );
                let got = h.max_over(a, b).unwrap();
                assert!(
                    (got - brute).abs() < 1e-6,
                    "{got} against {brute} over [{lo}, {hi}]"
                );
            }
        }
        assert_eq!(UpperHull::default().max_over(0.0, 1.0), None);
    }

    #[test]
    fn hull_equal_x_keeps_highest() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.5, 0.1),
            Vec2::new(0.5, 0.3),
            Vec2::new(1.0, 0.0),
        ];
        let h = UpperHull::from_sorted(&pts);
        assert_eq!(
            h.points(),
            &[
                Vec2::new(0.0, 0.0),
                Vec2::new(0.5, 0.3),
                Vec2::new(1.0, 0.0)
            ]
        );
        assert_eq!(UpperHull::from_sorted(&[]).height_at(0.0), None);
    }

    #[test]
    fn hull_rebuilt_or_assigned_in_place_equals_a_fresh_one() {
        let long: alloc::vec::Vec<Vec2> = (0..20)
            .map(|i| {
                let x = i as f32 * 0.1;
                Vec2::new(x, -(x - 1.0) * (x - 1.0))
            })
            .collect();
        let short = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.5, 0.2),
            Vec2::new(1.0, 0.0),
        ];
        let fresh = UpperHull::from_sorted(&short);
        let mut h = UpperHull::from_sorted(&long);
        assert_eq!(h.points().len(), 20);
        h.set_from_sorted(&short);
        assert_eq!(h.points(), fresh.points());
        assert_eq!(h, fresh);
        let mut a = UpperHull::from_sorted(&long);
        a.assign(&fresh);
        assert_eq!(a.points(), fresh.points());
        assert_eq!(alloc::format!("{a:?}"), alloc::format!("{fresh:?}"));
        a.clear();
        assert_eq!(a, UpperHull::default());
        assert_eq!(a.height_at(0.3), None);
    }
}
