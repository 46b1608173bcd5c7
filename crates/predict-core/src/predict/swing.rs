//! The planned swing: the animated foot kept on or above the filtered path (SPEC §4 step 5).

use glam::{Quat, Vec2, Vec3};

use super::hull::UpperHull;
use super::smootherstep;

/// A swing planned at lift-off.
#[derive(Clone, Copy, Debug, PartialEq)]
// Laid out for `pose_at`, read every frame of a swing from memory that is not in cache: the
// fields it reads first, then the hull, whose first points it usually reads with them.
#[repr(C)]
pub struct SwingPlan {
    /// Ground tilt at lift-off.
    pub start_tilt: Quat,
    /// Ground tilt at landing.
    pub end_tilt: Quat,
    /// Foot-box centre (midway from ankle to toe) at lift-off, world space: the path's origin.
    pub start: Vec3,
    /// Horizontal unit direction from start to the foot-box centre at landing.
    pub direction: Vec2,
    /// Horizontal length of the path, metres.
    pub distance: f32,
    /// Ground (sole) height under the foot at lift-off, world space.
    pub start_sole: f32,
    /// Ground (sole) height at the landing, world space.
    pub end_sole: f32,
    /// Clearance kept above the hull, metres.
    pub clearance: f32,
    /// Whether the swing starts in the air (planned again mid-swing, when the blend changed):
    /// then the clearance is kept from its start instead of fading in from the ground.
    pub starts_in_air: bool,
    /// Half extents of the foot box (x width, y height, z length), metres.
    pub foot_half: Vec3,
    /// Distance between transition samples, metres: between two samples the foot box can cover
    /// ground either saw, so the hull is read as its highest over this distance either side.
    pub spacing: f32,
    /// Where the plan puts the ankle at touchdown, world space: the raw landing ankle on the
    /// landing's ground (as the stance will hold it).
    pub landing: Vec3,
    /// Swing duration, seconds of real time.
    pub duration: f32,
    /// The filtered ground profile.
    pub hull: UpperHull,
}

impl SwingPlan {
    /// Stores `plan` in `slot`, in place when it holds a plan already: only the hull's points
    /// are copied, not its whole array (the debug record a lift-off writes its plan to is
    /// seldom in cache, and each line written there is a miss).
    pub(crate) fn store(slot: &mut Option<Self>, plan: &Self) {
        let Some(d) = slot else {
            *slot = Some(*plan);
            return;
        };
        let Self {
            start_tilt,
            end_tilt,
            start,
            direction,
            distance,
            start_sole,
            end_sole,
            clearance,
            starts_in_air,
            foot_half,
            spacing,
            landing,
            duration,
            ref hull,
        } = *plan;
        (d.start_tilt, d.end_tilt, d.start, d.direction, d.distance) =
            (start_tilt, end_tilt, start, direction, distance);
        (d.start_sole, d.end_sole, d.clearance, d.foot_half) =
            (start_sole, end_sole, clearance, foot_half);
        (d.spacing, d.landing, d.duration, d.starts_in_air) =
            (spacing, landing, duration, starts_in_air);
        d.hull.assign(hull);
    }

    /// The ankle target and the foot's ground tilt at swing progress `u ∈ [0, 1]`, for the
    /// animated ankle and toe (`raw_ankle`, `raw_toe`, world) of a root at height `root_height`:
    /// the raw ankle shifted from the start ground to the landing ground (eased), then lifted so
    /// the foot box (its sole `foot_height` below the ankle, tilted with the ground) stays on or
    /// above the hull where the box is, plus the clearance.
    #[inline]
    #[must_use]
    pub fn pose_at(
        &self,
        raw_ankle: Vec3,
        raw_toe: Vec3,
        root_height: f32,
        u: f32,
        foot_height: f32,
    ) -> (Vec3, Quat) {
        let tilt = self.tilt_at(u);
        let ground = self.start_sole + (self.end_sole - self.start_sole) * smootherstep(u);
        // The ankle stands `foot_height` above the sole along the ground normal.
        let normal = tilt * Vec3::Y;
        let mut target =
            raw_ankle + Vec3::Y * (ground - root_height) + (normal - Vec3::Y) * foot_height;
        let centre = (raw_ankle + raw_toe) * 0.5;
        let along = Vec2::new(centre.x - self.start.x, centre.z - self.start.z).dot(self.direction);
        let s = along.clamp(0.0, self.distance);
        let Some(h) = self.hull.max_over(s - self.spacing, s + self.spacing) else {
            return (target, tilt);
        };
        // The clearance fades in and out at the ends so lift-off and landing stay on the ground
        // (a swing planned again mid-air keeps it from its start, where the foot already is).
        let rise = if self.starts_in_air { 1.0 } else { u * 8.0 };
        let fade = smootherstep(rise.min((1.0 - u) * 8.0).clamp(0.0, 1.0));
        let need = h + self.clearance * fade;
        // No corner of the box can hang lower than its diagonal below the sole: far above the
        // path, nothing to check.
        let d = raw_toe - raw_ankle;
        let flat = Vec2::new(d.x, d.z);
        let reach = flat.length() * 0.5;
        let (back, front) = (reach - self.foot_half.z, reach + self.foot_half.z);
        let diagonal = Vec2::new(self.foot_half.x, back.abs().max(front.abs())).length();
        if target.y - foot_height - diagonal >= need {
            return (target, tilt);
        }
        // The foot box's lowest corner (it tilts with the ground) must clear the path. Only
        // the corners' heights are needed: the tilt's rotation matrix's middle row, dotted
        // with each (four dot products, not four rotations).
        let fwd = flat.try_normalize().unwrap_or(Vec2::Y);
        let (x_axis, z_axis) = (Vec3::new(fwd.y, 0.0, -fwd.x), Vec3::new(fwd.x, 0.0, fwd.y));
        let q = tilt;
        let row_y = Vec3::new(
            2.0 * (q.x * q.y + q.w * q.z),
            1.0 - 2.0 * (q.x * q.x + q.z * q.z),
            2.0 * (q.y * q.z - q.w * q.x),
        );
        let mut lowest = f32::INFINITY;
        for (cx, cz) in [
            (self.foot_half.x, back),
            (-self.foot_half.x, back),
            (self.foot_half.x, front),
            (-self.foot_half.x, front),
        ] {
            let c = x_axis * cx + Vec3::Y * -foot_height + z_axis * cz;
            lowest = lowest.min(row_y.dot(c));
        }
        let floor = need - lowest;
        if target.y < floor {
            target.y = floor;
        }
        (target, tilt)
    }

    /// The foot's ground tilt at swing progress `u`: eased from the lift-off's to the landing's
    /// by a normalised lerp. It keeps to the slerp's arc, only ahead of or behind it along the
    /// arc: by under 0.001 rad for tilts 0.6 rad apart, 0.007 rad for 1.2 (the most two tilts of
    /// the predictor's 0.6 rad limit can be), without the slerp's chain of `acos`, `sin` and a
    /// division on every swinging frame.
    #[inline]
    #[must_use]
    pub fn tilt_at(&self, u: f32) -> Quat {
        if self.start_tilt == self.end_tilt {
            return self.start_tilt; // level or one slope from lift-off to landing
        }
        self.start_tilt.lerp(self.end_tilt, smootherstep(u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(hull: &[Vec2], landing: f32) -> SwingPlan {
        SwingPlan {
            start_tilt: Quat::IDENTITY,
            end_tilt: Quat::from_rotation_x(0.1),
            start: Vec3::ZERO,
            direction: Vec2::Y,
            distance: 1.0,
            start_sole: 0.0,
            end_sole: 0.1,
            clearance: 0.02,
            starts_in_air: false,
            foot_half: Vec3::new(0.06, 0.05, 0.13),
            spacing: 0.1,
            landing: Vec3::new(0.0, landing, 1.0),
            duration: 0.5,
            hull: UpperHull::from_sorted(hull),
        }
    }

    #[test]
    fn the_tilt_eases_from_lift_off_to_landing_as_a_slerp_would() {
        // The rotation angle from `a` to `b` (by its sine: precise for small angles).
        let apart = |a: Quat, b: Quat| 2.0 * (a * b.inverse()).xyz().length().min(1.0).asin();
        let mut p = plan(&[Vec2::ZERO, Vec2::X], 0.0);
        for (a, b, bound) in [
            (Quat::IDENTITY, Quat::from_rotation_x(0.6), 1e-3),
            (
                Quat::from_rotation_x(-0.6),
                Quat::from_rotation_x(0.6),
                7.5e-3,
            ),
            (
                Quat::from_rotation_z(-0.6),
                Quat::from_rotation_x(0.6),
                3e-3,
            ),
            (Quat::from_rotation_x(0.3), Quat::from_rotation_z(0.1), 5e-4),
        ] {
            (p.start_tilt, p.end_tilt) = (a, b);
            assert!(apart(p.tilt_at(0.0), a) < 1e-5);
            assert!(apart(p.tilt_at(1.0), b) < 1e-5);
            for k in 0..=40 {
                let u = k as f32 / 40.0;
                let t = p.tilt_at(u);
                assert!((t.length() - 1.0).abs() < 1e-5);
                let slerp = a.slerp(b, smootherstep(u));
                assert!(apart(t, slerp) < bound, "u {u}: {t:?} against {slerp:?}");
            }
        }
    }

    #[test]
    fn a_plan_stored_over_another_equals_it() {
        let long: alloc::vec::Vec<Vec2> = (0..12)
            .map(|i| Vec2::new(i as f32 * 0.1, 0.3 - (i as f32 * 0.1 - 0.5).powi(2)))
            .collect();
        let (a, b) = (
            plan(&long, 0.2),
            plan(&[Vec2::ZERO, Vec2::new(1.0, 0.1)], 0.1),
        );
        let mut slot = None;
        SwingPlan::store(&mut slot, &a);
        assert_eq!(slot, Some(a));
        SwingPlan::store(&mut slot, &b);
        assert_eq!(slot, Some(b));
        assert_eq!(slot.unwrap().hull.points(), b.hull.points());
    }
}
