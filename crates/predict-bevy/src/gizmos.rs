//! Every prediction step drawn (feature `gizmos`): what the viewer draws of SPEC §4, with
//! Bevy's gizmos.

use bevy_color::Color;
pub use bevy_color::LinearRgba;
use bevy_ecs::prelude::*;
use bevy_gizmos::config::GizmoConfigGroup;
use bevy_gizmos::gizmos::Gizmos;
use bevy_math::Isometry3d;
use bevy_reflect::Reflect;
use bevy_transform::components::Transform;
use predict_core::glam::{Quat, Vec2, Vec3};
use predict_core::terrain::BoxSweep;

use crate::FootIkSolver;

/// The gizmo group the plugin draws in (when Bevy's `GizmoPlugin` is in the app): toggle it
/// with `GizmoConfigStore::config_mut::<FootIkGizmos>().0.enabled`.
#[derive(Default, Reflect, GizmoConfigGroup)]
pub struct FootIkGizmos;

/// The colours, as the viewer draws them.
mod palette {
    use bevy_color::LinearRgba;
    pub(super) const RAW_LANDING: LinearRgba = LinearRgba::rgb(1.0, 0.9, 0.1);
    pub(super) const SWEEP: LinearRgba = LinearRgba::rgb(0.95, 0.95, 0.95);
    pub(super) const HIT: LinearRgba = LinearRgba::rgb(0.1, 0.9, 0.2);
    pub(super) const RETRY: LinearRgba = LinearRgba::rgb(1.0, 0.55, 0.1);
    pub(super) const TRANSITION: LinearRgba = LinearRgba::rgb(0.55, 0.55, 0.55);
    pub(super) const POINT: LinearRgba = LinearRgba::rgb(0.95, 0.15, 0.15);
    pub(super) const HULL: LinearRgba = LinearRgba::rgb(0.9, 0.2, 0.9);
    pub(super) const PELVIS: LinearRgba = LinearRgba::rgb(0.2, 0.4, 1.0);
}

/// What the drawing is made of: lines, crosses and boxes.
pub trait DebugSink {
    /// A line.
    fn draw_line(&mut self, from: Vec3, to: Vec3, color: LinearRgba);
    /// A cross of three axis lines, `half` long each way.
    fn draw_cross(&mut self, at: Vec3, half: f32, color: LinearRgba);
    /// A box: its centre, half extents and rotation.
    fn draw_box(&mut self, center: Vec3, half: Vec3, rotation: Quat, color: LinearRgba);
}

impl DebugSink for Gizmos<'_, '_, FootIkGizmos> {
    fn draw_line(&mut self, from: Vec3, to: Vec3, color: LinearRgba) {
        self.line(from, to, Color::from(color));
    }
    fn draw_cross(&mut self, at: Vec3, half: f32, color: LinearRgba) {
        self.cross(Isometry3d::from_translation(at), half, Color::from(color));
    }
    fn draw_box(&mut self, center: Vec3, half: Vec3, rotation: Quat, color: LinearRgba) {
        let t = Transform::from_translation(center)
            .with_rotation(rotation)
            .with_scale(half * 2.0);
        self.cube(t, Color::from(color));
    }
}

fn sweep(sink: &mut impl DebugSink, s: &BoxSweep, hit: Option<f32>, color: LinearRgba) {
    sink.draw_box(s.center, s.half_extents, s.rotation, color);
    let reach = hit.unwrap_or(s.max_distance);
    let end = s.center + s.direction * reach;
    sink.draw_line(s.center, end, color);
    if hit.is_some() {
        sink.draw_box(end, s.half_extents, s.rotation, palette::HIT);
    }
}

/// Draws one character's prediction, for each swinging foot: the raw landing, the landing
/// sweep and its hit, a retry, the transition sweeps down to where they hit, their points, the
/// filtered hull, the landing; and the pelvis's planned rise or drop.
pub fn draw_prediction(solver: &FootIkSolver, sink: &mut impl DebugSink) {
    let ik = solver.ik();
    let out = ik.output();
    for (foot, debug) in ik.debug().iter().enumerate() {
        if !out.in_swing[foot] {
            continue;
        }
        if let Some(raw) = debug.raw_landing {
            sink.draw_cross(raw, 0.07, palette::RAW_LANDING);
        }
        let landing = &debug.landing;
        if let Some(s) = &landing.sweep {
            sweep(
                sink,
                s,
                landing.hit.map(|h| h.time_of_impact),
                palette::SWEEP,
            );
        }
        if let Some(h) = &landing.hit {
            sink.draw_cross(h.point, 0.04, palette::HIT);
        }
        if let Some(s) = &landing.retry {
            sweep(
                sink,
                s,
                landing.retry_hit.map(|h| h.time_of_impact),
                palette::RETRY,
            );
        }
        let profile = &debug.profile;
        if let Some(q) = &profile.query {
            for i in 0..q.count {
                let s = q.sweep(i);
                let reach = match profile.points().get(i) {
                    Some(p) if p.hit => (s.center.y - p.height).max(0.0),
                    _ => s.max_distance,
                };
                sink.draw_line(
                    s.center,
                    s.center + s.direction * reach,
                    palette::TRANSITION,
                );
            }
        }
        if let Some(plan) = &debug.plan {
            let at = |x: f32, y: f32| {
                let xz = Vec2::new(plan.start.x, plan.start.z) + plan.direction * x;
                Vec3::new(xz.x, y, xz.y)
            };
            for p in profile.points() {
                if p.hit {
                    sink.draw_cross(at(p.progress, p.height), 0.025, palette::POINT);
                }
            }
            for w in plan.hull.points().windows(2) {
                sink.draw_line(at(w[0].x, w[0].y), at(w[1].x, w[1].y), palette::HULL);
            }
            sink.draw_cross(plan.landing, 0.06, palette::HIT);
        }
    }
    if let Some((from, to)) = ik.pelvis_plan() {
        let root = solver.root_position();
        let a = Vec3::new(root.x, from, root.z);
        let b = Vec3::new(root.x, to, root.z);
        sink.draw_line(a, b, palette::PELVIS);
        sink.draw_box(
            b,
            Vec3::new(0.15, 0.005, 0.08),
            Quat::IDENTITY,
            palette::PELVIS,
        );
    }
}

/// Draws every character's prediction.
pub(crate) fn draw(solvers: Query<&FootIkSolver>, mut gizmos: Gizmos<FootIkGizmos>) {
    for solver in &solvers {
        draw_prediction(solver, &mut gizmos);
    }
}
