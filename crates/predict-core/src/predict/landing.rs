//! The actual landing: a foot-box sweep through the raw landing point (SPEC §4 step 2).

use glam::Vec3;

use super::Rejection;
use super::hull::UpperHull;
use crate::config::PredictConfig;
use crate::terrain::{
    BoxSweep, HitStatus, ProfileHit, ProfileQuery, Ray, RayHit, SweepHit, Terrain, TerrainError,
    TrianglePatch,
};

/// Points sampled along the sole to rest the foot on the ground.
const REST_SAMPLES: usize = 5;

/// How far (metres) samples may lie below the sole's supporting line with the ground still fully
/// planar, and how far past that the foot has fully turned level again. Between the two the
/// tilt fades, so a landing never flips between tilted and level for a tiny change of input.
const PLANAR_TOLERANCE: (f32, f32) = (0.005, 0.015);

/// How the foot rests once the box has found the highest ground under its footprint (`sole`):
/// like a rigid sole on a rocker. The ground along the foot's centre line is sampled from heel to
/// toe; the sole lies on the edge of those samples' upper hull that passes under the ankle (a
/// supporting line: every sample is on or below it). That edge gives the ground height under the
/// ankle and the foot's pitch; the roll comes from the box contact's normal. Returns the ground
/// height under the ankle and the ground normal.
fn rest_foot<T: Terrain + ?Sized>(
    terrain: &T,
    query: &LandingQuery,
    sole: f32,
    contact: Vec3,
    contact_normal: Vec3,
    half: Vec3,
    config: &PredictConfig,
) -> (f32, Vec3) {
    // Resting on a level face: the foot stays level on it, nothing to sample.
    if contact_normal.y > 0.9999 {
        return (sole, Vec3::Y);
    }
    let a = query.ankle_world;
    let fwd = glam::Vec2::new(crate::math::sin(query.yaw), crate::math::cos(query.yaw));
    let fwd = Vec3::new(fwd.x, 0.0, fwd.y);
    let side = Vec3::Y.cross(fwd);
    let reach = glam::Vec2::new(query.toe_world.x - a.x, query.toe_world.z - a.z).length() * 0.5;
    let (back, front) = (reach - half.z, reach + half.z);
    // The ground under the sole: samples heel to toe along the centre line, then either side of
    // the ankle (for the roll), all in one batch of rays.
    let above = Vec3::new(a.x, sole + 0.01, a.z);
    let along = |k: usize| back + (front - back) * k as f32 / (REST_SAMPLES - 1) as f32;
    let mut origins = [above; REST_SAMPLES + 2];
    for (k, o) in origins[..REST_SAMPLES].iter_mut().enumerate() {
        *o = above + fwd * along(k);
    }
    origins[REST_SAMPLES] = above + side * half.x;
    origins[REST_SAMPLES + 1] = above - side * half.x;
    let mut hits = [None; REST_SAMPLES + 2];
    if terrain
        .cast_rays_down(&origins, config.vertical_trace_height * 2.0, &mut hits)
        .is_err()
    {
        hits = [None; REST_SAMPLES + 2];
    }
    let ground_at = |k: usize| hits[k].filter(|h| !h.back_face).map(|h| h.point.y);
    let mut pts = [glam::Vec2::ZERO; REST_SAMPLES];
    let mut n = 0;
    for k in 0..REST_SAMPLES {
        if let Some(y) = ground_at(k) {
            pts[n] = glam::Vec2::new(along(k), y);
            n += 1;
        }
    }
    let hull = UpperHull::from_sorted(&pts[..n]);
    let Some(ground) = hull.height_at(0.0) else {
        return (
            sole,
            if contact_normal.y > 0.5 {
                contact_normal
            } else {
                Vec3::Y
            },
        );
    };
    let p = hull.points();
    let i = p
        .partition_point(|q| q.x <= 0.0)
        .clamp(1, p.len().max(2) - 1);
    let pitch = if p.len() >= 2 {
        (p[i].y - p[i - 1].y) / (p[i].x - p[i - 1].x)
    } else {
        0.0
    };
    // A rigid sole only rocks onto planar ground (a slope). Over an edge (a step's nose, a curb)
    // the samples fall away from the supporting line; the foot then stays level on the box's
    // resting height, as the swing's flat-box profile assumes.
    let line = |x: f32| p[i - 1].y + pitch * (x - p[i - 1].x);
    let residual = pts[..n].iter().map(|q| line(q.x) - q.y).fold(0.0, f32::max);
    let (tol0, tol1) = PLANAR_TOLERANCE;
    let planar = 1.0 - super::smootherstep((residual - tol0) / (tol1 - tol0));
    if planar <= 0.0 || p.len() < 2 {
        return (sole, Vec3::Y);
    }
    // Roll from the ground either side of the ankle (a triangle's own normal would jump between
    // neighbouring faces).
    let roll = match (ground_at(REST_SAMPLES), ground_at(REST_SAMPLES + 1)) {
        (Some(l), Some(r)) => (l - r) / (2.0 * half.x),
        _ => 0.0,
    };
    let normal = (Vec3::Y - (fwd * pitch + side * roll) * planar).normalize_or(Vec3::Y);
    // The tilted sole must stay on or above everything under the footprint, off the centre line
    // too: drop the tilted sole (the foot box's bottom face, a flat box) onto the ground, exact.
    let _ = contact;
    let tilt = glam::Quat::from_rotation_arc(Vec3::Y, normal);
    let rotation = tilt * glam::Quat::from_rotation_y(query.yaw);
    let sole_point = Vec3::new(a.x, ground, a.z);
    // The sole's centre relative to the sole point under the ankle, in the tilted foot frame.
    let offset = rotation * Vec3::new(0.0, 0.0, reach);
    let lift = (sole - ground).max(0.0) + 0.02;
    let sweep = BoxSweep {
        center: sole_point + offset + Vec3::Y * lift,
        half_extents: Vec3::new(half.x, 0.0, half.z),
        rotation,
        direction: Vec3::NEG_Y,
        max_distance: lift + config.vertical_trace_height,
    };
    match terrain.sweep_box_time(&sweep) {
        Ok(Some(h)) if h.status == HitStatus::Clear => (ground + lift - h.time_of_impact, normal),
        // Touching already at the lifted start, or nothing found: stay level on the box's rest.
        _ => (sole, Vec3::Y),
    }
}

/// The foot box of the configuration in [`BoxSweep`] terms: half extents along the box's own
/// x (width), y (height) and z (length, the foot's forward).
#[must_use]
pub fn foot_box_half_extents(config: &PredictConfig) -> Vec3 {
    let s = config.foot_box_trace_half_size;
    Vec3::new(s.z, s.x, s.y)
}

/// Yaw (radians about +Y) of the horizontal direction from `ankle` to `toe`, with +Z at 0;
/// `fallback` when the two are vertically aligned.
#[must_use]
pub fn foot_yaw(ankle: Vec3, toe: Vec3, fallback: f32) -> f32 {
    let d = toe - ankle;
    if d.x * d.x + d.z * d.z < 1e-10 {
        fallback
    } else {
        crate::math::atan2(d.x, d.z)
    }
}

/// A landing query: where the raw animation puts the foot at landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandingQuery {
    /// Raw ankle at landing, world space.
    pub ankle_world: Vec3,
    /// Raw toe at landing, world space.
    pub toe_world: Vec3,
    /// Foot yaw at landing, radians.
    pub yaw: f32,
}

/// What the landing step saw, kept for the debug record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LandingTrace {
    /// The main sweep.
    pub sweep: Option<BoxSweep>,
    /// Its hit.
    pub hit: Option<SweepHit>,
    /// The retry from `enable_trace_height`, when the main sweep started inside geometry.
    pub retry: Option<BoxSweep>,
    /// The retry's hit.
    pub retry_hit: Option<SweepHit>,
}

/// A found landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    /// Ground height under the raw landing ankle, world space: on the plane of the face the foot
    /// box rests on (the box's resting height on a step edge or a non-walkable face).
    pub sole_height: f32,
    /// The predicted ankle target: `foot_height_modify` above that ground point along the normal.
    pub ankle_target: Vec3,
    /// Normal of the ground the foot rests on (+Y for a non-walkable contact).
    pub normal: Vec3,
}

/// Sweeps the foot box down through the raw landing point, within `vertical_trace_height` above
/// and below the raw sole, retrying from `enable_trace_height` above when the sweep starts inside
/// geometry (or meets a back face, which means it runs inside a closed volume).
pub fn find_landing<T: Terrain + ?Sized>(
    terrain: &T,
    query: &LandingQuery,
    config: &PredictConfig,
    trace: &mut LandingTrace,
) -> Result<Landing, Rejection> {
    let half = foot_box_half_extents(config);
    let vth = config.vertical_trace_height;
    let raw_sole = query.ankle_world.y - config.foot_height_modify;
    let centre_xz = (query.ankle_world + query.toe_world) * 0.5;
    let start_bottom = raw_sole + vth;
    let sweep = BoxSweep::vertical(
        Vec3::new(centre_xz.x, start_bottom + half.y, centre_xz.z),
        half,
        query.yaw,
        2.0 * vth,
    );
    // One walk of the terrain's tree for the sweep and the rays that rest the sole, which lie
    // in its footprint and reach at most `2·vth` below its lowest: every triangle there, copied
    // once (a millimetre wider than the sweep's bounds, for rounding). What the patch does not
    // cover (a retry from higher up, the tilted sweep) still goes to the terrain.
    let (sin, cos) = (
        crate::math::sin(query.yaw).abs(),
        crate::math::cos(query.yaw).abs(),
    );
    let reach = Vec3::new(
        cos * half.x + sin * half.z,
        0.0,
        sin * half.x + cos * half.z,
    ) + Vec3::splat(1e-3);
    let mut patch = TrianglePatch::new();
    let gathered = terrain.gather(
        Vec3::new(centre_xz.x, start_bottom - 4.0 * vth, centre_xz.z) - reach,
        Vec3::new(centre_xz.x, start_bottom + 2.0 * half.y, centre_xz.z) + reach,
        &mut patch,
    );
    let terrain = &Local {
        terrain,
        patch: gathered.then_some(&patch),
    };
    trace.sweep = Some(sweep);
    let hit = terrain.sweep_box(&sweep).map_err(|_| Rejection::Query)?;
    trace.hit = hit;
    let (sole, normal) = match hit {
        None => return Err(Rejection::NoLandingHit),
        Some(h) if h.status == HitStatus::Clear => (start_bottom - h.time_of_impact, h.normal),
        Some(_) => {
            // Started inside: the real top surface is hidden. Look again from high above.
            let lift = config.enable_trace_height;
            let retry = BoxSweep {
                center: sweep.center + lift,
                max_distance: lift.y.max(0.0) + 2.0 * vth,
                ..sweep
            };
            trace.retry = Some(retry);
            let h = terrain.sweep_box(&retry).map_err(|_| Rejection::Query)?;
            trace.retry_hit = h;
            match h {
                Some(h) if h.status == HitStatus::Clear => {
                    (retry.center.y - half.y - h.time_of_impact, h.normal)
                }
                _ => return Err(Rejection::NoLandingHit),
            }
        }
    };
    let contact = trace.retry_hit.or(trace.hit).map_or(
        Vec3::new(query.ankle_world.x, sole, query.ankle_world.z),
        |h| h.point,
    );
    let (ground, normal) = rest_foot(terrain, query, sole, contact, normal, half, config);
    if ground - raw_sole > vth {
        return Err(Rejection::LandingTooHigh {
            height: ground - raw_sole,
        });
    }
    if raw_sole - ground > vth {
        return Err(Rejection::NoLandingHit);
    }
    // The ankle sits `foot_height_modify` above the sole along the ground normal (as ALS does).
    let a = query.ankle_world;
    let ankle_target = Vec3::new(a.x, ground, a.z) + normal * config.foot_height_modify;
    Ok(Landing {
        sole_height: ground,
        ankle_target,
        normal,
    })
}

/// The terrain as a landing asks it: the sweeps and rays the patch gathered around the landing
/// covers from the patch (the very answers the terrain gives), the rest from the terrain.
struct Local<'a, T: Terrain + ?Sized> {
    terrain: &'a T,
    patch: Option<&'a TrianglePatch>,
}

impl<T: Terrain + ?Sized> Terrain for Local<'_, T> {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        match self.patch.and_then(|p| p.sweep_box(sweep)) {
            Some(hit) => hit,
            None => self.terrain.sweep_box(sweep),
        }
    }

    fn sweep_box_time(&self, sweep: &BoxSweep) -> Result<Option<ProfileHit>, TerrainError> {
        match self.patch.and_then(|p| p.sweep_box_time(sweep)) {
            Some(hit) => hit,
            None => self.terrain.sweep_box_time(sweep),
        }
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        self.terrain.cast_ray(ray)
    }

    fn profile(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<SweepHit>],
    ) -> Result<(), TerrainError> {
        self.terrain.profile(query, out)
    }

    fn cast_rays_down(
        &self,
        origins: &[Vec3],
        max_distance: f32,
        out: &mut [Option<RayHit>],
    ) -> Result<(), TerrainError> {
        match self
            .patch
            .and_then(|p| p.cast_rays_down(origins, max_distance, out))
        {
            Some(done) => done,
            None => self.terrain.cast_rays_down(origins, max_distance, out),
        }
    }

    fn profile_times(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<ProfileHit>],
    ) -> Result<(), TerrainError> {
        self.terrain.profile_times(query, out)
    }
}
