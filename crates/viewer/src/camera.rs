//! An orbit camera that follows the character: yaw and pitch around it, distance to it.

use predict_core::glam::Vec3;

use crate::render::CameraView;

/// Orbit parameters; the target is the character's pelvis each frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Angle around +Y from +Z toward +X, radians.
    pub yaw: f32,
    /// Angle above the horizontal, radians.
    pub pitch: f32,
    /// Distance from the target, metres.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Default for Orbit {
    /// From the character's left side, a little ahead and above, 3.6 m away: the steps it walks
    /// onto and both feet are in view.
    fn default() -> Self {
        Self {
            yaw: 1.15,
            pitch: 0.32,
            distance: 3.6,
            fov_y: 0.75,
        }
    }
}

impl Orbit {
    /// Turns by a mouse drag of `(dx, dy)` pixels.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-0.2, 1.45);
    }

    /// Zooms by a scroll of `delta` points (positive: closer).
    pub fn zoom(&mut self, delta: f32) {
        self.distance = (self.distance * (-delta * 0.002).exp()).clamp(0.8, 30.0);
    }

    /// The camera looking at `target`.
    #[must_use]
    pub fn view(&self, target: Vec3) -> CameraView {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let offset = Vec3::new(cp * sy, sp, cp * cy) * self.distance;
        CameraView {
            eye: target + offset,
            target,
            fov_y: self.fov_y,
        }
    }
}

/// What the camera follows in a frame: the pelvis, lowered a little toward the feet and moved
/// ahead so the coming ground shows.
#[must_use]
pub fn follow_target(frame: &predict_eval::sim::Frame) -> Vec3 {
    Vec3::new(frame.root.x, frame.pelvis - 0.35, frame.root.z + 0.6)
}
