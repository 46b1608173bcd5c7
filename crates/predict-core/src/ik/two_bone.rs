//! The analytic two-bone (hip–knee–ankle) solver.

use glam::Vec3;

use crate::math::sqrt;

/// A leg's three joints, world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBone {
    /// Hip (upper leg root).
    pub hip: Vec3,
    /// Knee.
    pub knee: Vec3,
    /// Ankle (the end effector).
    pub ankle: Vec3,
}

/// The solved leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBoneSolution {
    /// New knee position, world space.
    pub knee: Vec3,
    /// New ankle position, world space: the target, unless it was out of reach.
    pub ankle: Vec3,
    /// Whether the target was farther from the hip than the whole leg (thigh + shin).
    pub over_reach: bool,
    /// Whether the reach clamp moved the ankle off the target.
    pub clamped: bool,
}

/// Places the ankle on `target` keeping both bone lengths, with the knee bending toward `pole`
/// (a world direction, usually the animated knee's forward). The hip–target distance is clamped
/// to `max_reach_fraction` (e.g. 0.999) of the leg's length, so the leg never straightens fully
/// (a straight leg pops), and to at least the bones' length difference.
///
/// For valid results the leg's bones must have non-zero length and all inputs be finite.
#[must_use]
pub fn solve_two_bone(
    leg: &TwoBone,
    target: Vec3,
    pole: Vec3,
    max_reach_fraction: f32,
) -> TwoBoneSolution {
    let l1 = leg.hip.distance(leg.knee);
    let l2 = leg.knee.distance(leg.ankle);
    let to = target - leg.hip;
    let dist = to.length();
    let full = l1 + l2;
    let over_reach = dist > full;
    let max = full * max_reach_fraction.clamp(0.0, 1.0);
    let min = (l1 - l2).abs() + 1e-5;
    let d = dist.clamp(min, max.max(min));
    let dir = to
        .try_normalize()
        .or_else(|| (leg.ankle - leg.hip).try_normalize())
        .unwrap_or(Vec3::NEG_Y);
    // Law of cosines at the hip.
    let cos_a = ((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d)).clamp(-1.0, 1.0);
    let sin_a = sqrt((1.0 - cos_a * cos_a).max(0.0));
    // Bend direction: the pole, made perpendicular to the hip–target line.
    let bend = (pole - dir * pole.dot(dir))
        .try_normalize()
        .or_else(|| {
            let k = leg.knee - leg.hip;
            (k - dir * k.dot(dir)).try_normalize()
        })
        .unwrap_or_else(|| dir.any_orthonormal_vector());
    let knee = leg.hip + dir * (l1 * cos_a) + bend * (l1 * sin_a);
    let ankle = leg.hip + dir * d;
    TwoBoneSolution {
        knee,
        ankle,
        over_reach,
        clamped: (d - dist).abs() > 1e-6,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leg() -> TwoBone {
        TwoBone {
            hip: Vec3::new(0.0, 1.0, 0.0),
            knee: Vec3::new(0.0, 0.55, 0.05),
            ankle: Vec3::new(0.0, 0.1, 0.0),
        }
    }

    #[test]
    fn two_bone_keeps_lengths_and_bends_to_pole() {
        let l = leg();
        let s = solve_two_bone(&l, Vec3::new(0.1, 0.3, 0.2), Vec3::Z, 0.999);
        assert!((s.ankle - Vec3::new(0.1, 0.3, 0.2)).length() < 1e-5);
        assert!((s.knee.distance(l.hip) - l.hip.distance(l.knee)).abs() < 1e-5);
        assert!((s.knee.distance(s.ankle) - l.knee.distance(l.ankle)).abs() < 1e-5);
        assert!(s.knee.z > 0.1, "knee bends forward: {}", s.knee);
    }

    #[test]
    fn two_bone_clamps_unreachable() {
        let l = leg();
        let full = l.hip.distance(l.knee) + l.knee.distance(l.ankle);
        let s = solve_two_bone(&l, Vec3::new(0.0, -2.0, 0.0), Vec3::Z, 0.99);
        assert!(s.over_reach && s.clamped);
        assert!((s.ankle.distance(l.hip) - full * 0.99).abs() < 1e-5);
    }
}
