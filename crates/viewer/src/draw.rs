//! What the 3D view shows, as triangles and lines: the terrain mesh, the characters as bones, and
//! SPEC §4's prediction steps (raw landing, landing sweep and hit, transition sweeps and points,
//! filtered hull, planned swing, predicted pelvis) or the reactive traces.

use predict_core::glam::{Quat, Vec2, Vec3};
use predict_core::reactive::ReactiveConfig;
use predict_core::terrain::{BoxSweep, Ray, Terrain};
use predict_eval::sim::Frame;

use crate::live::{Live, PREDICTIVE, REACTIVE};
use crate::render::{Geometry, Vertex};

/// Linear RGBA colours of the debug drawing.
pub mod palette {
    /// The raw landing point from the clips' own curves.
    pub const RAW_LANDING: [f32; 4] = [1.0, 0.85, 0.05, 1.0];
    /// The landing sweep.
    pub const SWEEP: [f32; 4] = [0.95, 0.95, 0.95, 1.0];
    /// The landing hit.
    pub const HIT: [f32; 4] = [0.1, 0.9, 0.2, 1.0];
    /// The start-inside retry sweep.
    pub const RETRY: [f32; 4] = [1.0, 0.5, 0.0, 1.0];
    /// Transition sweeps.
    pub const TRANSITION: [f32; 4] = [0.55, 0.55, 0.6, 1.0];
    /// Transition points that hit ground.
    pub const POINT: [f32; 4] = [0.95, 0.15, 0.15, 1.0];
    /// The filtered upper hull.
    pub const HULL: [f32; 4] = [0.95, 0.2, 0.95, 1.0];
    /// The planned swing path.
    pub const SWING: [f32; 4] = [0.1, 0.85, 0.95, 1.0];
    /// The predicted pelvis.
    pub const PELVIS: [f32; 4] = [0.2, 0.35, 1.0, 1.0];
    /// Reactive traces.
    pub const TRACE: [f32; 4] = [1.0, 0.45, 0.1, 1.0];
    /// Predictive character's bones.
    pub const PREDICTIVE_BODY: [f32; 4] = [0.25, 0.45, 0.85, 1.0];
    /// Reactive character's bones.
    pub const REACTIVE_BODY: [f32; 4] = [0.9, 0.45, 0.15, 1.0];
    /// Terrain.
    pub const TERRAIN: [f32; 4] = [0.62, 0.60, 0.55, 1.0];
}

/// What to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layers {
    /// Draw the other mode's character too, ghosted.
    pub both: bool,
    /// Draw the prediction steps (predictive side) or the traces (reactive side).
    pub debug: bool,
    /// Draw the character's skinned mesh (translucent, over the bones) when it has one.
    pub mesh: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self {
            both: false,
            debug: true,
            mesh: true,
        }
    }
}

/// The terrain as a flat-shaded triangle list (both sides are drawn).
#[must_use]
pub fn terrain_mesh(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vertex> {
    let mut out = Vec::with_capacity(triangles.len() * 3);
    for t in triangles {
        let [a, b, c] = t.map(|i| vertices[i as usize]);
        let n = (b - a).cross(c - a).normalize_or(Vec3::Y);
        // Face the light's side: both sides of a riser are seen.
        let n = if n.y < -0.5 { -n } else { n };
        for p in [a, b, c] {
            out.push(Vertex::new(p, n, palette::TERRAIN));
        }
    }
    out
}

/// Appends one box (12 triangles) with face normals.
fn solid_box(g: &mut Geometry, centre: Vec3, half: Vec3, rotation: Quat, color: [f32; 4]) {
    let axes = [rotation * Vec3::X, rotation * Vec3::Y, rotation * Vec3::Z];
    for (axis, sign) in [
        (0, 1.0),
        (0, -1.0),
        (1, 1.0),
        (1, -1.0),
        (2, 1.0),
        (2, -1.0),
    ] {
        let n = axes[axis] * sign;
        let (u, v) = (axes[(axis + 1) % 3], axes[(axis + 2) % 3]);
        let (hn, hu, hv) = (half[axis], half[(axis + 1) % 3], half[(axis + 2) % 3]);
        let c = centre + n * hn;
        let corner = |a: f32, b: f32| c + u * (hu * a) + v * (hv * b);
        let (p00, p10, p11, p01) = (
            corner(-1.0, -1.0),
            corner(1.0, -1.0),
            corner(1.0, 1.0),
            corner(-1.0, 1.0),
        );
        for p in [p00, p10, p11, p00, p11, p01] {
            g.triangles.push(Vertex::new(p, n, color));
        }
    }
}

/// A bone from `a` to `b`: a square prism `radius` thick.
fn bone(g: &mut Geometry, a: Vec3, b: Vec3, radius: f32, color: [f32; 4]) {
    let d = b - a;
    let length = d.length();
    if length < 1e-5 {
        return;
    }
    let rotation = Quat::from_rotation_arc(Vec3::Y, d / length);
    solid_box(
        g,
        (a + b) * 0.5,
        Vec3::new(radius, length * 0.5, radius),
        rotation,
        color,
    );
}

fn line(g: &mut Geometry, a: Vec3, b: Vec3, color: [f32; 4]) {
    g.lines.push(Vertex::new(a, Vec3::ZERO, color));
    g.lines.push(Vertex::new(b, Vec3::ZERO, color));
}

/// A small axis-aligned cross of three lines.
fn cross(g: &mut Geometry, p: Vec3, size: f32, color: [f32; 4]) {
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        line(g, p - axis * size, p + axis * size, color);
    }
}

fn wire_box(g: &mut Geometry, centre: Vec3, half: Vec3, rotation: Quat, color: [f32; 4]) {
    let corner = |i: usize| {
        let s = Vec3::new(
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { -1.0 } else { 1.0 },
            if i & 4 == 0 { -1.0 } else { 1.0 },
        );
        centre + rotation * (half * s)
    };
    for (a, b) in [
        (0, 1),
        (2, 3),
        (4, 5),
        (6, 7),
        (0, 2),
        (1, 3),
        (4, 6),
        (5, 7),
        (0, 4),
        (1, 5),
        (2, 6),
        (3, 7),
    ] {
        line(g, corner(a), corner(b), color);
    }
}

fn sweep(g: &mut Geometry, s: &BoxSweep, toi: Option<f32>, color: [f32; 4], hit: [f32; 4]) {
    wire_box(g, s.center, s.half_extents, s.rotation, color);
    let end = s.center + s.direction * s.max_distance;
    line(g, s.center, end, color);
    if let Some(t) = toi {
        wire_box(
            g,
            s.center + s.direction * t,
            s.half_extents,
            s.rotation,
            hit,
        );
    }
}

/// One character from a frame's joints: pelvis, spine and head fixed above the hips (sized for
/// a leg of `leg` metres, hip to ankle), legs as solved (hip, knee, ankle), feet tilted to the
/// ground. A quadruped (four feet: hind legs first) gets a spine from its hind to its front hips
/// and a head ahead of the front ones instead of a torso and arms.
pub fn character(g: &mut Geometry, frame: &Frame, leg: f32, color: [f32; 4]) {
    let k = (leg / 0.93).clamp(0.1, 10.0);
    let feet = frame.feet();
    if let [l, r, ..] = feet {
        let mid = (l.hip + r.hip) * 0.5;
        bone(g, l.hip, r.hip, 0.035 * k, color);
        if let [_, _, fl, fr] = feet {
            let front = (fl.hip + fr.hip) * 0.5;
            bone(g, fl.hip, fr.hip, 0.035 * k, color);
            bone(g, mid, front, 0.05 * k, color);
            let ahead = (front - mid).normalize_or(Vec3::Z);
            let head = front + ahead * (0.15 * k) + Vec3::Y * (0.08 * k);
            bone(g, front, head, 0.03 * k, color);
            solid_box(g, head, Vec3::splat(0.06 * k), frame.rotation, color);
        } else {
            torso(
                g,
                mid,
                (l.hip - r.hip).length() * 0.5,
                k,
                frame.rotation,
                color,
            );
        }
    }
    for foot in feet {
        bone(g, foot.hip, foot.knee, 0.04 * k, color);
        bone(g, foot.knee, foot.ankle, 0.035 * k, color);
        let toe = foot.ankle + foot.tilt * (foot.toe - foot.raw_ankle);
        bone(g, foot.ankle, toe, 0.03 * k, color);
    }
}

/// A biped's spine, head and arms above the middle of its hips (`half` apart), turned with the
/// body.
fn torso(g: &mut Geometry, mid: Vec3, half: f32, k: f32, rotation: Quat, color: [f32; 4]) {
    let chest = mid + Vec3::Y * (0.48 * k);
    let neck = chest + Vec3::Y * (0.1 * k);
    bone(g, mid, chest, 0.05 * k, color);
    bone(g, chest, neck, 0.03 * k, color);
    let head = neck + Vec3::Y * (0.12 * k);
    solid_box(g, head, Vec3::splat(0.09 * k), rotation, color);
    for side in [-1.0f32, 1.0] {
        let shoulder = chest + rotation * (Vec3::X * ((half + 0.09 * k) * side));
        let elbow = shoulder + rotation * (Vec3::new(0.03 * side, -0.28, 0.0) * k);
        bone(g, chest, shoulder, 0.03 * k, color);
        bone(g, shoulder, elbow, 0.028 * k, color);
        bone(
            g,
            elbow,
            elbow + rotation * (Vec3::new(0.0, -0.25, 0.04) * k),
            0.025 * k,
            color,
        );
    }
}

/// Everything for the current frame of `live` into `g` (cleared first).
pub fn scene(g: &mut Geometry, live: &Live, layers: Layers) {
    g.clear();
    let main = live.main_side();
    let other = 1 - main;
    let body_color = |side: usize| {
        if side == PREDICTIVE {
            palette::PREDICTIVE_BODY
        } else {
            palette::REACTIVE_BODY
        }
    };
    let rig = live.body.rig();
    let leg = rig.thigh + rig.shin;
    character(g, live.frame(main), leg, body_color(main));
    g.ghost_from = g.triangles.len();
    if layers.mesh
        && let Some(mesh) = &live.mesh
    {
        let mut c = body_color(main);
        c[3] = 0.45;
        mesh.draw(g, live.frame(main), c);
    }
    if layers.both {
        let mut c = body_color(other);
        c[3] = 0.35;
        character(g, live.frame(other), leg, c);
    }
    if layers.debug {
        if main == PREDICTIVE {
            prediction(g, live);
        } else {
            reactive_traces(g, live, REACTIVE);
        }
    }
}

/// SPEC §4 for each foot of the predictive side: only while that foot swings.
fn prediction(g: &mut Geometry, live: &Live) {
    let ik = live.walker(PREDICTIVE).ik();
    let frame = live.frame(PREDICTIVE);
    for (foot, debug) in ik.debug().iter().enumerate().take(2) {
        if !ik.output().in_swing[foot] {
            continue;
        }
        if let Some(raw) = debug.raw_landing {
            cross(g, raw, 0.07, palette::RAW_LANDING);
        }
        let landing = &debug.landing;
        if let Some(s) = &landing.sweep {
            sweep(
                g,
                s,
                landing.hit.map(|h| h.time_of_impact),
                palette::SWEEP,
                palette::HIT,
            );
        }
        if let Some(h) = &landing.hit {
            cross(g, h.point, 0.04, palette::HIT);
        }
        if let Some(s) = &landing.retry {
            sweep(
                g,
                s,
                landing.retry_hit.map(|h| h.time_of_impact),
                palette::RETRY,
                palette::HIT,
            );
        }
        let profile = &debug.profile;
        if let Some(q) = &profile.query {
            // Each transition sweep down to where it hit (its point), or its whole reach.
            for i in 0..q.count {
                let s = q.sweep(i);
                let reach = match profile.points().get(i) {
                    Some(p) if p.hit => (s.center.y - p.height).max(0.0),
                    _ => s.max_distance,
                };
                line(
                    g,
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
                    cross(g, at(p.progress, p.height), 0.025, palette::POINT);
                }
            }
            for w in plan.hull.points().windows(2) {
                line(g, at(w[0].x, w[0].y), at(w[1].x, w[1].y), palette::HULL);
            }
            cross(g, plan.landing, 0.06, palette::HIT);
        }
        let planned = live.planned(foot);
        for w in planned.windows(2) {
            line(g, w[0], w[1], palette::SWING);
        }
    }
    if let Some(end) = live.planned_pelvis() {
        let now = Vec3::new(frame.root.x, frame.pelvis, frame.root.z);
        line(g, now, end, palette::PELVIS);
        wire_box(
            g,
            end,
            Vec3::new(0.15, 0.005, 0.08),
            Quat::IDENTITY,
            palette::PELVIS,
        );
    }
}

/// The ALS traces of one side: per foot, down from 0.50 m above to 0.45 m below the root height
/// under the animated ankle, with the hit.
fn reactive_traces(g: &mut Geometry, live: &Live, side: usize) {
    let config = ReactiveConfig::default();
    let frame = live.frame(side);
    for foot in frame.feet() {
        let top = Vec3::new(
            foot.raw_ankle.x,
            frame.root.y + config.trace_above,
            foot.raw_ankle.z,
        );
        let ray = Ray::new(top, Vec3::NEG_Y, config.trace_above + config.trace_below);
        line(g, top, top + Vec3::NEG_Y * ray.max_distance, palette::TRACE);
        if let Ok(Some(hit)) = live.scene.terrain.cast_ray(&ray) {
            cross(g, hit.point, 0.04, palette::HIT);
        }
    }
}
