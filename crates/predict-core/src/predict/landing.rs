//! The actual landing: a foot-box sweep through the raw landing point (SPEC §4 step 2).

use glam::Vec3;

use super::Rejection;
use crate::config::PredictConfig;
use crate::terrain::{BoxSweep, HitStatus, SweepHit, Terrain};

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
    if d.x * d.x + d.z * d.z < 1e-10 { fallback } else { crate::math::atan2(d.x, d.z) }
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
    /// Ground (sole) height at the landing, world space.
    pub sole_height: f32,
    /// The predicted ankle target: the raw ankle moved onto the ground, `foot_height_modify` above it.
    pub ankle_target: Vec3,
    /// Ground normal under the foot.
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
    let sweep = BoxSweep::vertical(Vec3::new(centre_xz.x, start_bottom + half.y, centre_xz.z), half, query.yaw, 2.0 * vth);
    trace.sweep = Some(sweep);
    let hit = terrain.sweep_box(&sweep).map_err(|_| Rejection::Query)?;
    trace.hit = hit;
    let (sole, normal) = match hit {
        None => return Err(Rejection::NoLandingHit),
        Some(h) if h.status == HitStatus::Clear => (start_bottom - h.time_of_impact, h.normal),
        Some(_) => {
            // Started inside: the real top surface is hidden. Look again from high above.
            let lift = config.enable_trace_height;
            let retry = BoxSweep { center: sweep.center + lift, max_distance: lift.y.max(0.0) + 2.0 * vth, ..sweep };
            trace.retry = Some(retry);
            let h = terrain.sweep_box(&retry).map_err(|_| Rejection::Query)?;
            trace.retry_hit = h;
            match h {
                Some(h) if h.status == HitStatus::Clear => (retry.center.y - half.y - h.time_of_impact, h.normal),
                _ => return Err(Rejection::NoLandingHit),
            }
        }
    };
    if sole - raw_sole > vth {
        return Err(Rejection::LandingTooHigh { height: sole - raw_sole });
    }
    if raw_sole - sole > vth {
        return Err(Rejection::NoLandingHit);
    }
    let ankle_target = Vec3::new(query.ankle_world.x, sole + config.foot_height_modify, query.ankle_world.z);
    Ok(Landing { sole_height: sole, ankle_target, normal })
}
