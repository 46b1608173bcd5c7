//! What foot IK hands to the leg solver each frame: the same type from the reactive baseline,
//! the predictor and their blend, so they compare on identical terms.

use glam::{Quat, Vec3};

use crate::phase::MAX_FEET;

/// The IK goal of one foot this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootTarget {
    /// Where the ankle should be, world space.
    pub ankle_world: Vec3,
    /// `ankle_world` minus the animated ankle, world space.
    pub offset_world: Vec3,
    /// Tilt that aligns the sole with the ground (apply as `tilt * animated_foot_rotation`).
    pub tilt: Quat,
}

impl Default for FootTarget {
    fn default() -> Self {
        Self {
            ankle_world: Vec3::ZERO,
            offset_world: Vec3::ZERO,
            tilt: Quat::IDENTITY,
        }
    }
}

/// Every foot's goal and the pelvis offset, fixed size (no allocation per frame).
// The pelvis and count come first, and the record starts a cache line: a biped's whole record
// is then the first 128 bytes, the two lines a crowd's frame writes (unaligned, three).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct IkTargets {
    /// Offset to add to the animated pelvis, world space (vertical in practice).
    pub pelvis_offset: Vec3,
    count: usize,
    feet: [FootTarget; MAX_FEET],
}

impl IkTargets {
    /// Targets for `count` feet (at most [`MAX_FEET`]), all at their defaults.
    #[inline]
    #[must_use]
    pub fn new(count: usize) -> Self {
        Self {
            feet: [FootTarget::default(); MAX_FEET],
            count: count.min(MAX_FEET),
            pelvis_offset: Vec3::ZERO,
        }
    }

    /// The feet's targets.
    #[inline]
    #[must_use]
    pub fn feet(&self) -> &[FootTarget] {
        &self.feet[..self.count]
    }

    /// The feet's targets, mutable.
    #[inline]
    pub fn feet_mut(&mut self) -> &mut [FootTarget] {
        &mut self.feet[..self.count]
    }

    /// Makes `self` equal to `other`, writing only the feet in use when the counts match: the
    /// entries past the count keep their defaults in both (nothing can change them).
    #[inline(always)]
    pub(crate) fn assign(&mut self, other: &Self) {
        let n = other.count;
        if self.count != n {
            *self = *other;
            return;
        }
        // A biped's two feet as one fixed-size copy (no call to `memcpy` for a count it must
        // look at).
        if n == 2 {
            (self.feet[0], self.feet[1]) = (other.feet[0], other.feet[1]);
        } else {
            self.feet[..n].copy_from_slice(&other.feet[..n]);
        }
        self.pelvis_offset = other.pelvis_offset;
    }
}

/// Frame-rate independent exponential approach: moves `current` toward `target` so that the
/// remaining gap shrinks by `exp(−speed·dt)`.
#[inline]
#[must_use]
pub fn approach(current: f32, target: f32, speed: f32, dt: f32) -> f32 {
    if current == target {
        return current; // settled: the usual case, and no `exp` to pay for
    }
    let k = 1.0 - crate::math::exp(-speed.max(0.0) * dt.max(0.0));
    current + (target - current) * k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_assigned_record_equals_its_source_for_any_foot_count() {
        for (from, to) in [(2, 2), (4, 4), (1, 1), (3, 3), (2, 4), (4, 2)] {
            let mut src = IkTargets::new(from);
            for (i, f) in src.feet_mut().iter_mut().enumerate() {
                f.ankle_world = Vec3::splat(i as f32 + 1.0);
                f.offset_world = Vec3::new(0.0, i as f32 * 0.1, 0.0);
                f.tilt = Quat::from_rotation_x(0.1 * i as f32);
            }
            src.pelvis_offset = Vec3::Y * -0.05;
            let mut dst = IkTargets::new(to);
            dst.assign(&src);
            assert_eq!(dst, src, "{from} feet over {to}");
            assert_eq!(dst.feet().len(), from);
        }
    }
}
