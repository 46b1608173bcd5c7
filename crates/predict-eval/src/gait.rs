//! A procedural biped and its locomotion clips: walk and run in six directions.
//!
//! Each clip is in place (the root does not move; [`Clip::root_velocity`] says how fast the
//! character travels), so a foot in stance slides backward in root space at exactly the travel
//! speed and stays planted in the world. Swings follow rule (a): each foot swings for half the
//! cycle, the left lifting at [`LEFT_LIFT_FRACTION`] of every clip (rule (c)).

use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait, RootMotion};
use predict_core::curve::{Key, Vec3Curve};
use predict_core::glam::Vec3;
use predict_core::ik::{TwoBone, solve_two_bone};
use predict_core::phase::PhasePlacement;
use predict_core::predict::LegPose;

pub use curve_bake::Limb;

/// Where in every clip the left foot lifts, as a fraction of the clip.
pub const LEFT_LIFT_FRACTION: f32 = 0.0;

/// Samples per second of the baked curves.
pub const CURVE_RATE: f32 = 60.0;

/// The biped's proportions, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rig {
    /// Hip joint height above the ground when standing.
    pub hip_height: f32,
    /// Half the distance between the hips (and the feet's tracks).
    pub hip_half_width: f32,
    /// Thigh length.
    pub thigh: f32,
    /// Shin length.
    pub shin: f32,
    /// Ankle height above the sole.
    pub ankle_height: f32,
    /// Ankle to toe (ball) horizontal distance.
    pub toe_length: f32,
    /// Toe joint height above the sole.
    pub toe_height: f32,
}

impl Rig {
    /// The two legs: left (+X) then right, hips at the rig's height, knees bending forward.
    #[must_use]
    pub fn limbs(&self) -> [Limb; 2] {
        [self.hip_half_width, -self.hip_half_width].map(|x| Limb {
            hip: Vec3::new(x, self.hip_height, 0.0),
            thigh: self.thigh,
            shin: self.shin,
            bends_forward: true,
        })
    }
}

impl Default for Rig {
    fn default() -> Self {
        Self {
            hip_height: 0.88,
            hip_half_width: 0.1,
            thigh: 0.47,
            shin: 0.46,
            ankle_height: 0.1,
            toe_length: 0.13,
            toe_height: 0.02,
        }
    }
}

/// The shape of one gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitParams {
    /// Gait.
    pub gait: Gait,
    /// Travel speed, m/s.
    pub speed: f32,
    /// Cycle length (two steps), seconds.
    pub cycle: f32,
    /// Peak sole lift of a swing above the stance level, metres.
    pub step_height: f32,
}

impl GaitParams {
    /// A walk: 1.4 m/s, 1.1 s cycle, 10 cm foot lift.
    pub const WALK: Self = Self {
        gait: Gait::Walk,
        speed: 1.4,
        cycle: 1.1,
        step_height: 0.1,
    };
    /// A run: 3.5 m/s, 0.56 s cycle, 14 cm foot lift.
    pub const RUN: Self = Self {
        gait: Gait::Run,
        speed: 3.5,
        cycle: 0.56,
        step_height: 0.14,
    };
}

/// Quintic smootherstep on `[0, 1]`.
fn ease(u: f32) -> f32 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (u * (u * 6.0 - 15.0) + 10.0)
}

/// Travel direction of a directional clip in root space (+Z forward, +X left) and whether the
/// feet face backward (the hips-backward strafes).
#[must_use]
pub fn travel(direction: Direction) -> (Vec3, bool) {
    match direction {
        Direction::F => (Vec3::Z, false),
        Direction::B => (Vec3::NEG_Z, false),
        Direction::LF => (Vec3::X, false),
        Direction::RF => (Vec3::NEG_X, false),
        Direction::LB => (Vec3::X, true),
        Direction::RB => (Vec3::NEG_X, true),
    }
}

/// The sole position (relative to the root, root space) of foot `side` (0 left, 1 right) at
/// clip time `t`, and the foot's facing; the ankle is `ankle_height` above it.
fn sole_at(rig: &Rig, p: &GaitParams, direction: Direction, side: usize, t: f32) -> Vec3 {
    let (dir, _) = travel(direction);
    let lift = if side == 0 {
        LEFT_LIFT_FRACTION
    } else {
        LEFT_LIFT_FRACTION + 0.5
    };
    // Cycle phase from this foot's lift-off: swing on [0, 0.5), stance on [0.5, 1).
    let s = (t / p.cycle - lift).rem_euclid(1.0);
    let half_stride = p.speed * p.cycle * 0.25; // the root travels speed·cycle/2 during a stance
    let (along, height) = if s < 0.5 {
        let u = s * 2.0;
        // The foot rises at toe-off before it travels, and travels (eased from rest to rest in the
        // world) before it comes down at heel strike; minus the root's own travel.
        let w = ease((u - 0.1) / 0.8);
        let along = -half_stride + 2.0 * half_stride * (2.0 * w - u);
        (along, p.step_height * (u * core::f32::consts::PI).sin())
    } else {
        let u = (s - 0.5) * 2.0;
        (half_stride - 2.0 * half_stride * u, 0.0)
    };
    let side_x = if side == 0 {
        rig.hip_half_width
    } else {
        -rig.hip_half_width
    };
    Vec3::new(side_x, height, 0.0) + dir * along
}

/// One directional clip of a gait, baked at [`CURVE_RATE`].
#[must_use]
pub fn make_clip(rig: &Rig, p: &GaitParams, direction: Direction) -> Clip {
    let (dir, backward) = travel(direction);
    let facing = if backward { Vec3::NEG_Z } else { Vec3::Z };
    let frames = (p.cycle * CURVE_RATE).round() as usize;
    let mut feet = Vec::new();
    for side in 0..2 {
        let mut ankle = Vec::with_capacity(frames + 1);
        let mut toe = Vec::with_capacity(frames + 1);
        for k in 0..=frames {
            let t = p.cycle * k as f32 / frames as f32;
            let sole = sole_at(rig, p, direction, side, t);
            ankle.push(Key::linear(t, sole + Vec3::Y * rig.ankle_height));
            toe.push(Key::linear(
                t,
                sole + facing * rig.toe_length + Vec3::Y * rig.toe_height,
            ));
        }
        feet.push(FootCurves {
            ankle_root_space: Vec3Curve::new(ankle).expect("sorted finite keys"),
            toe_root_space: Vec3Curve::new(toe).expect("sorted finite keys"),
        });
    }
    let phases = PhasePlacement::biped(LEFT_LIFT_FRACTION)
        .place(p.cycle, &[])
        .expect("valid placement");
    Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: format!("{}_{}", p.gait.name(), direction.suffix()),
        gait: p.gait,
        direction,
        phases,
        feet,
        sync_markers: Vec::new(),
        root_velocity: dir * p.speed,
        root_motion: RootMotion::constant(dir * p.speed, p.cycle, rig.hip_height),
    }
}

/// The six directional clips of a gait, in [`Direction::ALL`] order.
#[must_use]
pub fn make_gait(rig: &Rig, p: &GaitParams) -> Vec<Clip> {
    Direction::ALL
        .iter()
        .map(|&d| make_clip(rig, p, d))
        .collect()
}

/// A standing clip: both feet planted, no swings.
#[must_use]
pub fn make_idle(rig: &Rig) -> Clip {
    let feet: Vec<(Vec3, Vec3)> = rig
        .limbs()
        .iter()
        .map(|l| {
            let x = l.hip.x;
            (
                Vec3::new(x, rig.ankle_height, 0.0),
                Vec3::new(x, rig.toe_height, rig.toe_length),
            )
        })
        .collect();
    make_stand(&feet)
}

/// A standing clip for any number of feet: each foot's ankle and toe (root space) held still,
/// no swings.
///
/// # Panics
/// If a position is not finite.
#[must_use]
pub fn make_stand(feet: &[(Vec3, Vec3)]) -> Clip {
    let length = 2.0;
    let hold = |p: Vec3| {
        Vec3Curve::new(vec![Key::linear(0.0, p), Key::linear(length, p)]).expect("finite keys")
    };
    Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: "Idle".into(),
        gait: Gait::Idle,
        direction: Direction::F,
        phases: predict_core::phase::PhaseCurves::new(length, true, vec![vec![]; feet.len()])
            .expect("valid"),
        feet: feet
            .iter()
            .map(|&(ankle, toe)| FootCurves {
                ankle_root_space: hold(ankle),
                toe_root_space: hold(toe),
            })
            .collect(),
        sync_markers: Vec::new(),
        root_velocity: Vec3::ZERO,
        root_motion: RootMotion::constant(Vec3::ZERO, length, 0.0),
    }
}

/// A whole leg in root space: the hip and knee the evaluator's own two-bone IK starts from, and
/// the foot the solver reads ([`foot`](Self::foot)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimbPose {
    /// Hip (upper leg root).
    pub hip: Vec3,
    /// Knee.
    pub knee: Vec3,
    /// Ankle.
    pub ankle: Vec3,
    /// Toe (ball of the foot).
    pub toe: Vec3,
}

impl LimbPose {
    /// The foot, as the solver reads it.
    #[must_use]
    pub fn foot(&self) -> LegPose {
        LegPose {
            ankle: self.ankle,
            toe: self.toe,
        }
    }
}

/// A whole leg pose in root space from an ankle and toe: the hip above the foot's track at the
/// rig's hip height, the knee from two-bone IK bending forward (the ankle kept within reach).
#[must_use]
pub fn leg_pose(rig: &Rig, side: usize, ankle: Vec3, toe: Vec3) -> LimbPose {
    limb_pose(&rig.limbs()[side], ankle, toe)
}

/// The direction a limb's knee bends toward, root space: along the foot's heading (ankle to
/// toe, horizontally; +Z when the toe is right above the ankle), against it for a limb that
/// bends backward.
#[must_use]
pub fn limb_pole(limb: &Limb, ankle: Vec3, toe: Vec3) -> Vec3 {
    let heading = Vec3::new(toe.x - ankle.x, 0.0, toe.z - ankle.z)
        .try_normalize()
        .unwrap_or(Vec3::Z);
    if limb.bends_forward {
        heading
    } else {
        -heading
    }
}

/// A whole leg pose in root space from an ankle and toe: the limb's hip, the knee from two-bone
/// IK bending along the foot's heading (against it for a limb that bends backward), the ankle
/// kept within reach.
#[must_use]
pub fn limb_pose(limb: &Limb, ankle: Vec3, toe: Vec3) -> LimbPose {
    let hip = limb.hip;
    let pole = limb_pole(limb, ankle, toe);
    // Any knee with the right bone lengths seeds the solver.
    let seed = TwoBone {
        hip,
        knee: hip + Vec3::new(0.0, -limb.thigh, 0.0),
        ankle: hip + Vec3::new(0.0, -limb.thigh - limb.shin, 0.0),
    };
    let solved = solve_two_bone(&seed, ankle, pole, 0.999);
    LimbPose {
        hip,
        knee: solved.knee,
        ankle: solved.ankle,
        toe: toe + (solved.ankle - ankle),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stance_foot_is_planted_in_world() {
        let rig = Rig::default();
        let p = GaitParams::WALK;
        let clip = make_clip(&rig, &p, Direction::F);
        // Left stance: second half of the cycle from its lift-off.
        let t0 = p.cycle * 0.55;
        let w0 = clip.ankle_root_space(0, t0) + Vec3::Z * p.speed * t0;
        let t1 = p.cycle * 0.95;
        let w1 = clip.ankle_root_space(0, t1) + Vec3::Z * p.speed * t1;
        assert!((w0 - w1).length() < 1e-3, "{w0} vs {w1}");
        assert_eq!(clip.phases.remaining_swing(0, t0), 0.0);
        assert!(clip.phases.remaining_swing(0, p.cycle * 0.1) > 0.0);
        // Swing peak lifts the sole by the step height.
        let peak = clip.ankle_root_space(0, p.cycle * 0.25).y - rig.ankle_height;
        assert!((peak - p.step_height).abs() < 1e-3);
    }
}
