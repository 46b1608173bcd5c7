//! The reactive baseline: ALS-style foot IK, faithfully (SPEC §5).
//!
//! Every frame, per foot, one downward trace from 0.50 m above to 0.45 m below the foot at root
//! height; the foot offset target is `(hit + normal·foot_height) − (floor + up·foot_height)`, with
//! each foot's own ankle height above its sole (the same height the predictor uses); the
//! current offset moves toward it with Unreal's `VInterpTo` at 30/s going down and 15/s going up;
//! the ground rotation at 30/s; the pelvis toward the lower foot's target offset at 10/s going up
//! and 15/s going down. It reacts only once a foot is over a change, which is what prediction fixes.

use glam::{Quat, Vec3};

use crate::ik::ground_tilt;
use crate::phase::MAX_FEET;
use crate::targets::IkTargets;
use crate::terrain::{Ray, Terrain, TerrainError};

/// ALS's foot IK constants, in metres and 1/s.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct ReactiveConfig {
    /// Trace start above the foot's floor point. ALS: 50 cm.
    pub trace_above: f32,
    /// Trace end below the floor point. ALS: 45 cm.
    pub trace_below: f32,
    /// Offset interpolation speed while the offset goes down. ALS: 30.
    pub interp_down: f32,
    /// Offset interpolation speed while the offset goes up. ALS: 15.
    pub interp_up: f32,
    /// Ground rotation interpolation speed. ALS: 30.
    pub rotation_speed: f32,
    /// Pelvis interpolation speed going up. ALS: 10.
    pub pelvis_up: f32,
    /// Pelvis interpolation speed going down. ALS: 15.
    pub pelvis_down: f32,
    /// Largest ground tilt applied to a foot, radians.
    pub max_tilt: f32,
}

impl Default for ReactiveConfig {
    fn default() -> Self {
        Self {
            trace_above: 0.5,
            trace_below: 0.45,
            interp_down: 30.0,
            interp_up: 15.0,
            rotation_speed: 30.0,
            pelvis_up: 10.0,
            pelvis_down: 15.0,
            max_tilt: 0.6,
        }
    }
}

/// Unreal's `FMath::VInterpTo`: a fraction `clamp(dt·speed, 0, 1)` of the gap per frame.
#[inline]
fn vinterp_to(current: Vec3, target: Vec3, dt: f32, speed: f32) -> Vec3 {
    if speed <= 0.0 {
        return target;
    }
    let gap = target - current;
    if gap.length_squared() < 1e-8 {
        return target;
    }
    current + gap * (dt * speed).clamp(0.0, 1.0)
}

/// The reactive foot IK state of one character.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReactiveFootIk {
    offsets: [Vec3; MAX_FEET],
    targets: [Vec3; MAX_FEET],
    tilts: [Quat; MAX_FEET],
    pelvis: Vec3,
    count: usize,
    traces: u64,
}

impl ReactiveFootIk {
    /// A character with `foot_count` feet (at most [`MAX_FEET`]), all offsets zero.
    #[must_use]
    pub fn new(foot_count: usize) -> Self {
        Self {
            offsets: [Vec3::ZERO; MAX_FEET],
            targets: [Vec3::ZERO; MAX_FEET],
            tilts: [Quat::IDENTITY; MAX_FEET],
            pelvis: Vec3::ZERO,
            count: foot_count.min(MAX_FEET),
            traces: 0,
        }
    }

    /// Number of terrain traces made so far.
    #[must_use]
    pub fn trace_count(&self) -> u64 {
        self.traces
    }

    /// Advances one frame. `ankles_world` are the animated ankles this frame, `foot_heights`
    /// each foot's ankle height above its sole (one per ankle; a missing one counts as 0.1 m),
    /// `root_height` the root's (capsule bottom's) world height.
    ///
    /// # Errors
    /// [`TerrainError`] if a trace is refused (a non-finite input); the state is unchanged then.
    pub fn update<T: Terrain + ?Sized>(
        &mut self,
        dt: f32,
        root_height: f32,
        ankles_world: &[Vec3],
        foot_heights: &[f32],
        terrain: &T,
        config: &ReactiveConfig,
    ) -> Result<IkTargets, TerrainError> {
        let n = self.count.min(ankles_world.len());
        let mut hits = [None; MAX_FEET];
        for (hit, &ankle) in hits.iter_mut().zip(ankles_world).take(n) {
            *hit = terrain.cast_ray(&Self::trace(ankle, root_height, config))?;
        }
        Ok(self.apply(dt, root_height, ankles_world, foot_heights, &hits, config))
    }

    /// As [`update`](Self::update), a refused trace counting as one that met nothing (the foot
    /// keeps its animated height): the solver's frame, which never fails once under way.
    pub(crate) fn update_or_miss<T: Terrain + ?Sized>(
        &mut self,
        dt: f32,
        root_height: f32,
        ankles_world: &[Vec3],
        foot_heights: &[f32],
        terrain: &T,
        config: &ReactiveConfig,
    ) -> IkTargets {
        let n = self.count.min(ankles_world.len());
        let mut hits = [None; MAX_FEET];
        for (hit, &ankle) in hits.iter_mut().zip(ankles_world).take(n) {
            *hit = terrain
                .cast_ray(&Self::trace(ankle, root_height, config))
                .ok()
                .flatten();
        }
        self.apply(dt, root_height, ankles_world, foot_heights, &hits, config)
    }

    /// The trace down through the foot's floor point (the ankle at root height).
    #[inline]
    fn trace(ankle: Vec3, root_height: f32, config: &ReactiveConfig) -> Ray {
        let floor = Vec3::new(ankle.x, root_height, ankle.z);
        Ray::new(
            floor + Vec3::Y * config.trace_above,
            Vec3::NEG_Y,
            config.trace_above + config.trace_below,
        )
    }

    /// The frame's interpolation from the traces' hits.
    fn apply(
        &mut self,
        dt: f32,
        root_height: f32,
        ankles_world: &[Vec3],
        foot_heights: &[f32],
        hits: &[Option<crate::terrain::RayHit>; MAX_FEET],
        config: &ReactiveConfig,
    ) -> IkTargets {
        let n = self.count.min(ankles_world.len());
        for (i, &ankle) in ankles_world.iter().enumerate().take(n) {
            let floor = Vec3::new(ankle.x, root_height, ankle.z);
            let foot_height = foot_heights.get(i).copied().unwrap_or(0.1);
            self.traces += 1;
            let (target, tilt) = match hits[i] {
                Some(hit) if !hit.back_face => {
                    let target =
                        (hit.point + hit.normal * foot_height) - (floor + Vec3::Y * foot_height);
                    (target, ground_tilt(hit.normal, config.max_tilt))
                }
                _ => (Vec3::ZERO, Quat::IDENTITY),
            };
            self.targets[i] = target;
            let speed = if self.offsets[i].y > target.y {
                config.interp_down
            } else {
                config.interp_up
            };
            self.offsets[i] = vinterp_to(self.offsets[i], target, dt, speed);
            self.tilts[i] = self.tilts[i].slerp(tilt, (dt * config.rotation_speed).clamp(0.0, 1.0));
        }
        // The pelvis follows the lower foot's target (ALS `SetPelvisIKOffset`).
        let lowest = self.targets[..n]
            .iter()
            .copied()
            .reduce(|a, b| if b.y < a.y { b } else { a })
            .unwrap_or(Vec3::ZERO);
        let speed = if lowest.y > self.pelvis.y {
            config.pelvis_up
        } else {
            config.pelvis_down
        };
        self.pelvis = vinterp_to(self.pelvis, lowest, dt, speed);
        self.targets_for(ankles_world)
    }

    /// The current targets for these animated ankles, without tracing or interpolating.
    #[must_use]
    pub fn targets_for(&self, ankles_world: &[Vec3]) -> IkTargets {
        let mut out = IkTargets::new(self.count);
        for (i, f) in out.feet_mut().iter_mut().enumerate() {
            let ankle = ankles_world.get(i).copied().unwrap_or(Vec3::ZERO);
            f.offset_world = self.offsets[i];
            f.ankle_world = ankle + self.offsets[i];
            f.tilt = self.tilts[i];
        }
        out.pelvis_offset = self.pelvis;
        out
    }

    /// Makes the reactive state continue from `targets` (the pose actually shown), so a later
    /// hand-over from prediction starts where the feet are, never with a jump.
    pub fn follow(&mut self, targets: &IkTargets) {
        for (i, f) in targets.feet().iter().enumerate().take(self.count) {
            self.offsets[i] = f.offset_world;
            self.targets[i] = f.offset_world;
            self.tilts[i] = f.tilt;
        }
        self.pelvis = targets.pelvis_offset;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::TriangleTerrain;
    use alloc::vec;

    fn step_terrain() -> TriangleTerrain {
        // Ground at 0 for z < 1, a 0.2 m step for z ≥ 1.
        let v = vec![
            Vec3::new(-2.0, 0.0, -2.0),
            Vec3::new(-2.0, 0.0, 1.0),
            Vec3::new(2.0, 0.0, 1.0),
            Vec3::new(2.0, 0.0, -2.0),
            Vec3::new(-2.0, 0.2, 1.0),
            Vec3::new(-2.0, 0.2, 4.0),
            Vec3::new(2.0, 0.2, 4.0),
            Vec3::new(2.0, 0.2, 1.0),
        ];
        TriangleTerrain::new(v, vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]).unwrap()
    }

    #[test]
    fn reactive_flat_ground_gives_zero_offset() {
        let t = step_terrain();
        let mut r = ReactiveFootIk::new(2);
        let out = r
            .update(
                1.0 / 60.0,
                0.0,
                &[Vec3::new(0.1, 0.1, 0.0), Vec3::new(-0.1, 0.1, 0.0)],
                &[0.1, 0.1],
                &t,
                &ReactiveConfig::default(),
            )
            .unwrap();
        assert!(out.feet().iter().all(|f| f.offset_world.length() < 1e-6));
        assert_eq!(r.trace_count(), 2);
    }

    #[test]
    fn reactive_interpolates_up_a_step() {
        let t = step_terrain();
        let mut r = ReactiveFootIk::new(2);
        let c = ReactiveConfig::default();
        let feet = [Vec3::new(0.1, 0.1, 1.5), Vec3::new(-0.1, 0.1, 0.0)];
        let first = r
            .update(1.0 / 60.0, 0.0, &feet, &[0.1, 0.1], &t, &c)
            .unwrap();
        // 15/s · 1/60 s = a quarter of the 0.2 m gap in the first frame.
        assert!((first.feet()[0].offset_world.y - 0.05).abs() < 1e-4);
        for _ in 0..120 {
            r.update(1.0 / 60.0, 0.0, &feet, &[0.1, 0.1], &t, &c)
                .unwrap();
        }
        let settled = r.targets_for(&feet);
        assert!((settled.feet()[0].offset_world.y - 0.2).abs() < 1e-3);
        // The pelvis follows the lower foot: the one on flat ground.
        assert!(settled.pelvis_offset.y.abs() < 1e-3);
    }
}
