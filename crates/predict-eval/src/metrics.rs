//! The motion-quality metrics of BENCHMARK.md, measured on a simulated [`Run`].
//!
//! Every foot measure uses the foot box: its sole `foot_height_modify` below the ankle after IK,
//! its length and width from `foot_box_trace_half_size`, turned to the foot's yaw. The ground
//! under a box is found by sweeping that box down from 1 m above the sole (the highest terrain
//! under its footprint). A swing's first and last 10 % are its lift-off and touchdown, where the
//! foot is on the ground by design; clearance and collisions are counted over the middle 80 %.

// Per-foot loops index frames, gaps and feet by the same side index.
#![allow(clippy::needless_range_loop)]

use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::landing::{foot_box_half_extents, foot_yaw};
use predict_core::terrain::{BoxSweep, HitStatus, Terrain};

use crate::sim::{FootFrame, Run};

/// Every metric of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Frames in the run.
    pub frames: usize,
    /// Deepest foot-box penetration, any phase, mm.
    pub penetration_max_mm: f64,
    /// Deepest penetration of a planted foot, mm.
    pub penetration_stance_max_mm: f64,
    /// Deepest penetration of a swinging foot, mm.
    pub penetration_swing_max_mm: f64,
    /// Share of foot-frames deeper than 5 mm, percent.
    pub penetration_frames_over_5mm_pct: f64,
    /// Swing foot-frames (middle 80 %) whose box intersects the terrain (deeper than 1 mm).
    pub swing_collision_frames: usize,
    /// Lowest sole clearance over the terrain in the middle 80 % of swings, cm.
    pub min_swing_clearance_cm: f64,
    /// Highest planted-foot sole above the terrain, mm.
    pub stance_float_max_mm: f64,
    /// Share of foot-frames that skate (below 5 cm in both neighbouring frames, faster than
    /// 0.5 m/s horizontally).
    pub skating_ratio: f64,
    /// RMS of the pelvis height's third difference, m/s³.
    pub pelvis_jerk_rms: f64,
    /// 95th percentile of the distance between the predicted landing ankle and the ankle at
    /// touchdown, cm (`None` when nothing was predicted).
    pub landing_error_cm_p95: Option<f64>,
    /// Mean time between a swing foot starting to rise above its animated height and the foot
    /// box reaching a rise in the ground, ms (`None` when no swing met a rise).
    pub reaction_lead_ms: Option<f64>,
    /// Foot-frames whose IK target lay beyond the leg's reach.
    pub over_reach_frames: usize,
}

/// The foot box's vertical gap to the terrain: positive above it, negative below (penetration),
/// `None` with no ground under it. The box is the foot: its sole the frame's `foot_height`
/// (`foot_height_modify`, or the foot's own) below the ankle along the foot's tilted up, reaching from the ankle toward the toe, turned by the foot's
/// yaw and ground tilt. The gap is how far the box can drop (or must rise) to touch the terrain.
pub fn foot_gap<T: Terrain + ?Sized>(
    terrain: &T,
    f: &FootFrame,
    config: &PredictConfig,
) -> Option<f32> {
    let half = foot_box_half_extents(config);
    let yaw = foot_yaw(f.raw_ankle, f.toe, 0.0);
    let rotation = f.tilt * Quat::from_rotation_y(yaw);
    let reach = Vec3::new(f.toe.x - f.raw_ankle.x, 0.0, f.toe.z - f.raw_ankle.z).length() * 0.5;
    let centre = f.ankle + rotation * Vec3::new(0.0, half.y - f.foot_height, reach);
    let lift = 1.0;
    let sweep = BoxSweep {
        center: centre + Vec3::Y * lift,
        half_extents: half,
        rotation,
        direction: Vec3::NEG_Y,
        max_distance: 3.0,
    };
    terrain
        .sweep_box(&sweep)
        .ok()
        .flatten()
        .and_then(|h| match h.status {
            HitStatus::Clear => Some(h.time_of_impact - lift),
            HitStatus::StartInside => Some(-lift),
            HitStatus::BackFace => None,
        })
}

/// Height of the highest terrain under a foot's (untilted) footprint.
fn ground_under<T: Terrain + ?Sized>(
    terrain: &T,
    f: &FootFrame,
    config: &PredictConfig,
) -> Option<f32> {
    let flat = FootFrame {
        tilt: Quat::IDENTITY,
        ..*f
    };
    let sole = f.ankle.y - f.foot_height;
    foot_gap(terrain, &flat, config).map(|gap| sole - gap)
}

fn percentile(values: &mut [f64], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let i = ((values.len() - 1) as f64 * p).round() as usize;
    Some(values[i])
}

/// Measures `run` over `terrain`.
#[must_use]
pub fn measure<T: Terrain + ?Sized>(run: &Run, terrain: &T, config: &PredictConfig) -> Metrics {
    let frames = &run.frames;
    let fps = run.fps as f64;
    let mut m = Metrics {
        frames: frames.len(),
        min_swing_clearance_cm: f64::INFINITY,
        ..Metrics::default()
    };
    let mut over5 = 0usize;
    let mut foot_frames = 0usize;
    // Per foot, per frame: the foot box's gap to the terrain.
    let feet = frames.first().map_or(0, |f| f.foot_count);
    let mut gaps = vec![[None::<f32>; crate::sim::MAX_FEET]; frames.len()];
    for (k, fr) in frames.iter().enumerate() {
        for side in 0..feet {
            gaps[k][side] = foot_gap(terrain, &fr.feet[side], config);
        }
    }
    for side in 0..feet {
        // Swing spans, to find each frame's progress within its swing.
        let mut k = 0;
        while k < frames.len() {
            let swing = frames[k].feet[side].in_swing;
            let start = k;
            while k < frames.len() && frames[k].feet[side].in_swing == swing {
                k += 1;
            }
            for (j, g) in gaps.iter().enumerate().take(k).skip(start) {
                let f = &frames[j].feet[side];
                foot_frames += 1;
                if f.over_reach {
                    m.over_reach_frames += 1;
                }
                let Some(gap) = g[side] else { continue };
                let gap = f64::from(gap); // + above ground, − below
                let depth_mm = (-gap * 1000.0).max(0.0);
                m.penetration_max_mm = m.penetration_max_mm.max(depth_mm);
                if depth_mm > 5.0 {
                    over5 += 1;
                }
                if swing {
                    m.penetration_swing_max_mm = m.penetration_swing_max_mm.max(depth_mm);
                    let u = (j - start) as f64 / (k - start).max(1) as f64;
                    if (0.1..=0.9).contains(&u) {
                        m.min_swing_clearance_cm = m.min_swing_clearance_cm.min(gap * 100.0);
                        if depth_mm > 1.0 {
                            m.swing_collision_frames += 1;
                        }
                    }
                } else {
                    m.penetration_stance_max_mm = m.penetration_stance_max_mm.max(depth_mm);
                    m.stance_float_max_mm = m.stance_float_max_mm.max(gap * 1000.0);
                }
            }
        }
    }
    if !m.min_swing_clearance_cm.is_finite() {
        m.min_swing_clearance_cm = 0.0;
    }
    m.penetration_frames_over_5mm_pct = if foot_frames > 0 {
        100.0 * over5 as f64 / foot_frames as f64
    } else {
        0.0
    };

    // Skating (Guided Motion Diffusion's calculate_skating_ratio, on the sole's height over ground).
    let mut skating = 0usize;
    let mut counted = 0usize;
    for side in 0..feet {
        for k in 1..frames.len() {
            let low = |j: usize| gaps[j][side].is_some_and(|g| g < 0.05);
            counted += 1;
            let (a, b) = (frames[k - 1].feet[side].ankle, frames[k].feet[side].ankle);
            let speed = f64::from(Vec3::new(b.x - a.x, 0.0, b.z - a.z).length()) * fps;
            if low(k - 1) && low(k) && speed > 0.5 {
                skating += 1;
            }
        }
    }
    m.skating_ratio = if counted > 0 {
        skating as f64 / counted as f64
    } else {
        0.0
    };

    // Pelvis jerk: third difference of the pelvis height.
    let p: Vec<f64> = frames.iter().map(|f| f64::from(f.pelvis)).collect();
    let jerks: Vec<f64> = p
        .windows(4)
        .map(|w| (w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0]) * fps * fps * fps)
        .collect();
    m.pelvis_jerk_rms = if jerks.is_empty() {
        0.0
    } else {
        (jerks.iter().map(|j| j * j).sum::<f64>() / jerks.len() as f64).sqrt()
    };

    // Landing error: at each touchdown, the prediction made for that swing against the ankle.
    let mut errors = Vec::new();
    for side in 0..feet {
        for k in 1..frames.len() {
            let (prev, now) = (&frames[k - 1].feet[side], &frames[k].feet[side]);
            if prev.in_swing
                && !now.in_swing
                && let Some(pred) = prev.predicted_landing
            {
                errors.push(f64::from(pred.distance(now.ankle)) * 100.0);
            }
        }
    }
    m.landing_error_cm_p95 = percentile(&mut errors, 0.95);

    // Reaction lead: per swing that meets a rise of more than 5 cm over its lift-off ground.
    let mut leads = Vec::new();
    for side in 0..feet {
        let mut k = 0;
        while k < frames.len() {
            if !frames[k].feet[side].in_swing {
                k += 1;
                continue;
            }
            let start = k;
            while k < frames.len() && frames[k].feet[side].in_swing {
                k += 1;
            }
            let base_offset =
                frames[start].feet[side].ankle.y - frames[start].feet[side].raw_ankle.y;
            let rise = (start..k).find(|&j| {
                let f = &frames[j].feet[side];
                f.ankle.y - f.raw_ankle.y > base_offset + 0.01
            });
            // The edge: the first frame where the ground under the animated foot, had it kept its
            // lift-off offset, is more than 5 cm higher than at lift-off.
            let base = ground_under(terrain, &frames[start].feet[side], config);
            let edge = (start..k).find(|&j| {
                let f = &frames[j].feet[side];
                let g = ground_under(
                    terrain,
                    &FootFrame {
                        ankle: f.raw_ankle + Vec3::Y * base_offset,
                        ..*f
                    },
                    config,
                );
                matches!((g, base), (Some(g), Some(b)) if g > b + 0.05)
            });
            if let (Some(r), Some(e)) = (rise, edge) {
                leads.push((e as f64 - r as f64) / fps * 1000.0);
            } else if let (None, Some(_)) = (rise, edge) {
                leads.push(0.0);
            }
        }
    }
    m.reaction_lead_ms = if leads.is_empty() {
        None
    } else {
        Some(leads.iter().sum::<f64>() / leads.len() as f64)
    };
    m
}
