//! The root's own motion over a clip: where the root is at each clip time, relative to where it
//! was at the clip's start.

use glam::{Quat, Vec3};

use crate::curve::{FloatCurve, Key, Vec3Curve};
use crate::math::{cos, sin};

/// Most loop cycles [`RootMotion::between`] follows; a longer span is cut there.
pub const MAX_ROOT_MOTION_CYCLES: usize = 1024;

/// A clip's root trajectory: ground-plane translation and yaw relative to the root at the clip's
/// start, and the root joint's height above its ground, each a curve over clip time.
///
/// For a motion-capture take the root is the hips projected onto the floor, heading the way the
/// hips face (smoothed over a stride, so the sway of a step is not a turn); for an in-place game
/// loop it is a constant motion at the speed its stance feet slide back
/// ([`constant`](Self::constant)). The clip's foot curves are relative to this root at each time,
/// so a root played by this motion puts the feet where the animation has them.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RootMotion {
    /// Where the root is, in the root space of the clip's start (+Z forward, +X left), metres:
    /// along the ground, so `y` is 0.
    pub translation: Vec3Curve,
    /// The root's yaw about +Y from its heading at the clip's start, radians, unwrapped (a take
    /// that turns round twice ends at 4π).
    pub yaw: FloatCurve,
    /// The root joint's height above its ground (the hips' for a take), metres.
    pub height: FloatCurve,
}

/// The root's motion between two clip times: its translation and turn, in the root space it had
/// at the first.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RootDelta {
    /// Ground-plane translation, root space at the first time (+Z forward, +X left), metres.
    pub translation: Vec3,
    /// Turn about +Y, radians (positive: towards +X, the character's left).
    pub turn: f32,
}

impl RootDelta {
    /// The rotation of [`turn`](Self::turn).
    #[must_use]
    pub fn rotation(&self) -> Quat {
        Quat::from_rotation_y(self.turn)
    }

    /// This motion followed by `next` (given in the root space this one ends in).
    #[must_use]
    pub fn then(&self, next: &Self) -> Self {
        Self {
            translation: self.translation + rotate_y(next.translation, self.turn),
            turn: self.turn + next.turn,
        }
    }
}

/// `v` turned by `yaw` about +Y.
#[inline]
fn rotate_y(v: Vec3, yaw: f32) -> Vec3 {
    let (s, c) = (sin(yaw), cos(yaw));
    Vec3::new(c * v.x + s * v.z, v.y, c * v.z - s * v.x)
}

impl RootMotion {
    /// A root moving at `velocity` (root space, metres per second; its `y` ignored) without
    /// turning, over a clip `length` seconds long, at `height` above its ground: an in-place
    /// loop's motion.
    #[must_use]
    pub fn constant(velocity: Vec3, length: f32, height: f32) -> Self {
        let flat = Vec3::new(velocity.x, 0.0, velocity.z);
        let length = if length > 0.0 { length } else { 1.0 };
        Self {
            translation: Vec3Curve::new(alloc::vec![
                Key::linear(0.0, Vec3::ZERO),
                Key::linear(length, flat * length),
            ])
            .unwrap_or_else(|_| Vec3Curve::constant(Vec3::ZERO)),
            yaw: FloatCurve::constant(0.0),
            height: FloatCurve::constant(height),
        }
    }

    /// The root's translation and yaw at clip time `t` (the curves clamp outside their keys).
    #[must_use]
    pub fn at(&self, t: f32) -> (Vec3, f32) {
        (
            self.translation.sample_clamped(t),
            self.yaw.sample_clamped(t),
        )
    }

    /// The motion from clip time `a` to `b`, both within one pass of the curves (clamped).
    #[must_use]
    pub fn span(&self, a: f32, b: f32) -> RootDelta {
        let (p0, y0) = self.at(a);
        let (p1, y1) = self.at(b);
        RootDelta {
            translation: rotate_y(p1 - p0, -y0),
            turn: y1 - y0,
        }
    }

    /// The motion from clip time `t0` to `t1` in a clip `length` seconds long: for a looping
    /// clip forward from `t0` through the loop's seam as often as it takes to reach `t1` (a `t1`
    /// before `t0` is in the next cycle; at most [`MAX_ROOT_MOTION_CYCLES`] cycles are
    /// followed), each cycle adding the whole loop's motion; otherwise between the two times
    /// clamped to the clip (`t1` before `t0` gives the motion backwards). Allocation-free.
    #[must_use]
    pub fn between(&self, t0: f32, t1: f32, length: f32, looping: bool) -> RootDelta {
        if !looping || !(length > 0.0) || !t0.is_finite() || !t1.is_finite() {
            let clamp = |t: f32| {
                if length > 0.0 {
                    t.clamp(0.0, length)
                } else {
                    0.0
                }
            };
            return self.span(clamp(t0), clamp(t1));
        }
        let a = crate::math::wrap(t0, length);
        let mut left = t1 - t0;
        if left < 0.0 {
            left = crate::math::wrap(left, length);
        }
        // The rest of this cycle, whole cycles, then the start of the last.
        let first = left.min(length - a);
        let mut delta = self.span(a, a + first);
        left -= first;
        if left > 0.0 {
            let cycle = self.span(0.0, length);
            let mut cycles = 0;
            while left >= length && cycles < MAX_ROOT_MOTION_CYCLES {
                delta = delta.then(&cycle);
                left -= length;
                cycles += 1;
            }
            if cycles < MAX_ROOT_MOTION_CYCLES && left > 0.0 {
                delta = delta.then(&self.span(0.0, left));
            }
        }
        delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn turning() -> RootMotion {
        // Forward 1 m/s while turning 90° over a 2 s loop, hips 0.9 m up.
        let keys = (0..=20)
            .map(|i| {
                let t = i as f32 * 0.1;
                let yaw = core::f32::consts::FRAC_PI_4 * t;
                // The integral of the heading (sin, cos) at 1 m/s.
                let r = 1.0 / core::f32::consts::FRAC_PI_4;
                (t, Vec3::new(r * (1.0 - cos(yaw)), 0.0, r * sin(yaw)), yaw)
            })
            .collect::<alloc::vec::Vec<_>>();
        RootMotion {
            translation: Vec3Curve::new(keys.iter().map(|&(t, p, _)| Key::linear(t, p)).collect())
                .unwrap(),
            yaw: FloatCurve::new(keys.iter().map(|&(t, _, y)| Key::linear(t, y)).collect())
                .unwrap(),
            height: FloatCurve::constant(0.9),
        }
    }

    #[test]
    fn a_constant_motion_moves_at_its_velocity_and_loops() {
        let m = RootMotion::constant(Vec3::new(0.0, 5.0, 1.5), 1.2, 0.9);
        let d = m.between(0.2, 0.7, 1.2, true);
        assert!((d.translation - Vec3::new(0.0, 0.0, 0.75)).length() < 1e-6);
        // Across the seam, and over whole cycles: 1.5 m/s for the elapsed time.
        let d = m.between(1.0, 0.1, 1.2, true);
        assert!((d.translation.z - 1.5 * 0.3).abs() < 1e-5, "{d:?}");
        let d = m.between(0.3, 5.1, 1.2, true);
        assert!((d.translation.z - 1.5 * 4.8).abs() < 1e-4, "{d:?}");
        assert_eq!(d.turn, 0.0);
        // Not looping: clamped to the clip.
        let d = m.between(0.3, 5.1, 1.2, false);
        assert!((d.translation.z - 1.5 * 0.9).abs() < 1e-5, "{d:?}");
    }

    #[test]
    fn a_turning_motion_is_given_in_the_root_space_of_its_start() {
        let m = turning();
        // From t = 1 s (yaw 45°) a quarter of the way round the same circle: in the root's own
        // frame then, the chord ahead and bending to its left, whatever the start's heading.
        let a = m.between(0.0, 0.5, 2.0, false);
        let b = m.between(1.0, 1.5, 2.0, false);
        assert!(
            (a.translation - b.translation).length() < 1e-2,
            "{a:?} {b:?}"
        );
        assert!((a.turn - b.turn).abs() < 1e-5);
        // Two cycles of a looping turn add up to 180°, and end where composing them says.
        let two = m.between(0.0, 4.0, 2.0, true);
        assert!((two.turn - core::f32::consts::PI).abs() < 1e-4);
        let one = m.span(0.0, 2.0);
        let composed = one.then(&one);
        assert!((two.translation - composed.translation).length() < 1e-5);
    }
}
