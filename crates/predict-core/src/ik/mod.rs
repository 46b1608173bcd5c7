//! Leg IK: an analytic two-bone solver and ground alignment of the foot.
//!
//! ```
//! use predict_core::glam::Vec3;
//! use predict_core::ik::{solve_two_bone, TwoBone};
//!
//! let leg = TwoBone { hip: Vec3::new(0.0, 1.0, 0.0), knee: Vec3::new(0.0, 0.55, 0.05), ankle: Vec3::new(0.0, 0.1, 0.0) };
//! let target = Vec3::new(0.0, 0.2, 0.1);
//! let solved = solve_two_bone(&leg, target, Vec3::Z, 0.999);
//! assert!((solved.ankle - target).length() < 1e-4);
//! assert!(!solved.over_reach);
//! ```

mod two_bone;

pub use two_bone::{TwoBone, TwoBoneSolution, solve_two_bone};

use glam::{Quat, Vec3};

use crate::math::acos_clamped;

/// The rotation that tilts +Y onto the ground `normal`, limited to `max_tilt` radians.
/// Apply it on the left of the foot's animated world rotation (`tilt * foot`) so the sole
/// follows the ground. A zero or non-finite normal gives no tilt.
#[must_use]
pub fn ground_tilt(normal: Vec3, max_tilt: f32) -> Quat {
    let Some(n) = normal.try_normalize() else {
        return Quat::IDENTITY;
    };
    let angle = acos_clamped(n.y);
    if angle < 1e-6 {
        return Quat::IDENTITY;
    }
    let axis = Vec3::Y.cross(n);
    let Some(axis) = axis.try_normalize() else {
        // Upside-down normal: no meaningful tilt for a foot.
        return Quat::IDENTITY;
    };
    Quat::from_axis_angle(axis, angle.min(max_tilt.max(0.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_tilt_aligns_and_limits() {
        let n = Vec3::new(0.0, 1.0, 1.0).normalize();
        let q = ground_tilt(n, 1.0);
        assert!((q * Vec3::Y - n).length() < 1e-5);
        let limited = ground_tilt(n, 0.2);
        assert!((limited.angle_between(Quat::IDENTITY) - 0.2).abs() < 1e-4);
        assert_eq!(ground_tilt(Vec3::ZERO, 1.0), Quat::IDENTITY);
        assert_eq!(ground_tilt(Vec3::Y, 1.0), Quat::IDENTITY);
    }
}
