//! Transition points along the swing: one batched profile query (SPEC §4 step 3).

use glam::{Vec2, Vec3};

use super::Rejection;
use super::hull::{MAX_HULL_POINTS, UpperHull};
use super::landing::foot_box_half_extents;
use crate::config::PredictConfig;
use crate::terrain::{HitStatus, MAX_PROFILE_SAMPLES, ProfileHit, ProfileQuery, Terrain};

/// Most transition points of one swing (the profile query's limit).
pub const MAX_TRANSITIONS: usize = MAX_PROFILE_SAMPLES;

/// Ground found at one point along the swing path.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TransitionPoint {
    /// Horizontal distance from the swing start, metres.
    pub progress: f32,
    /// Ground (sole) height there, world space; meaningless when `hit` is false.
    pub height: f32,
    /// Whether the sweep found ground above the straight line from the start's sole to the
    /// landing's. Ground on or below that line cannot shape the filtered path (the upper hull
    /// of start, points and end), so the sweep reaches no further; a gap gives no point either.
    pub hit: bool,
}

/// The swing's ground profile: transition points and their filtered hull.
// Rewritten at every lift-off in a debug record that is usually not in cache: only the points
// measured are written (not the whole array), and equality and `Debug` see those alone.
#[derive(Clone, Copy, Default)]
pub struct SwingProfile {
    /// The profile query that was run (`None` for a swing shorter than one section).
    pub query: Option<ProfileQuery>,
    /// Transition points, in path order; the first `count` are this profile's.
    points: [TransitionPoint; MAX_TRANSITIONS],
    /// How many of `points` are this profile's (at most [`MAX_TRANSITIONS`]).
    count: usize,
    /// Upper convex hull of start, transition points with ground, and end.
    pub hull: UpperHull,
    /// Distance between neighbouring samples (start, transition points, end), metres.
    pub spacing: f32,
}

impl SwingProfile {
    /// The transition points, in path order.
    #[must_use]
    pub fn points(&self) -> &[TransitionPoint] {
        &self.points[..self.count]
    }
}

impl PartialEq for SwingProfile {
    fn eq(&self, other: &Self) -> bool {
        self.query == other.query
            && self.points() == other.points()
            && self.hull == other.hull
            && self.spacing == other.spacing
    }
}

impl core::fmt::Debug for SwingProfile {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SwingProfile")
            .field("query", &self.query)
            .field("points", &self.points())
            .field("hull", &self.hull)
            .field("spacing", &self.spacing)
            .finish()
    }
}

/// Where a swing starts and ends: foot-box centres, world space, with the ground under each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingEnds {
    /// Foot-box centre at lift-off.
    pub start: Vec3,
    /// Ground (sole) height under the foot at lift-off.
    pub start_sole: f32,
    /// Foot-box centre at the landing.
    pub end: Vec3,
    /// Ground (sole) height at the landing.
    pub end_sole: f32,
    /// Foot yaw of the transition boxes, radians.
    pub yaw: f32,
}

/// Sweeps foot boxes down at every `transition_sub_section_length` between the swing's start
/// (ground height `start_sole` under `start`) and its landing, rejects the swing if the ground
/// rises more than `transition_height_threshold` above the higher endpoint, and filters the rest
/// into the upper hull.
pub fn profile_swing<T: Terrain + ?Sized>(
    terrain: &T,
    ends: &SwingEnds,
    config: &PredictConfig,
    out: &mut SwingProfile,
) -> Result<(), Rejection> {
    let SwingEnds {
        start,
        start_sole,
        end,
        end_sole,
        yaw,
    } = *ends;
    // Only what this profile sets is written (the record is usually not in cache): the hull
    // and spacing stay empty until the points are in.
    out.query = None;
    out.count = 0;
    out.hull.clear();
    out.spacing = 0.0;
    let flat = Vec2::new(end.x - start.x, end.z - start.z);
    let distance = flat.length();
    let top_end = start_sole.max(end_sole);
    let mut pts = [Vec2::ZERO; MAX_HULL_POINTS];
    let mut n = 0;
    pts[n] = Vec2::new(0.0, start_sole);
    n += 1;
    let sections = if config.transition_sub_section_length > 0.0 {
        crate::math::ceil(distance / config.transition_sub_section_length) as usize
    } else {
        0
    };
    let count = sections.saturating_sub(1).min(MAX_TRANSITIONS);
    if count > 0 {
        let half = foot_box_half_extents(config);
        let margin = 0.02;
        let bottom = top_end + config.transition_height_threshold + margin;
        let at = |k: usize| start.lerp(end, k as f32 / (count + 1) as f32);
        // Ground on or below the straight line from the start's sole to the landing's is never
        // on the upper hull of start, points and end: each box sweeps down to that line only.
        let chord = |k: usize| start_sole + (end_sole - start_sole) * k as f32 / (count + 1) as f32;
        let (a, b) = (at(1), at(count));
        let query = ProfileQuery {
            start: Vec3::new(a.x, bottom + half.y, a.z),
            end: Vec3::new(b.x, bottom + half.y, b.z),
            count,
            half_extents: half,
            yaw,
            max_distance: (bottom - chord(1)).max(0.0),
            max_distance_last: (bottom - chord(count)).max(0.0),
        };
        out.query = Some(query);
        let mut hits: [Option<ProfileHit>; MAX_TRANSITIONS] = [None; MAX_TRANSITIONS];
        terrain
            .profile_times(&query, &mut hits)
            .map_err(|_| Rejection::Query)?;
        for (k, hit) in hits.iter().enumerate().take(count) {
            let progress = distance * (k + 1) as f32 / (count + 1) as f32;
            let point = match hit {
                Some(h) if h.status == HitStatus::StartInside => {
                    // Ground above the sweep's start: higher than anything the foot can clear.
                    return Err(Rejection::TransitionTooHigh {
                        progress,
                        height: bottom - top_end,
                    });
                }
                Some(h) if h.status == HitStatus::Clear => TransitionPoint {
                    progress,
                    height: bottom - h.time_of_impact,
                    hit: true,
                },
                _ => TransitionPoint {
                    progress,
                    height: 0.0,
                    hit: false,
                },
            };
            out.points[k] = point;
            out.count = k + 1;
            if point.hit {
                if point.height - top_end > config.transition_height_threshold {
                    return Err(Rejection::TransitionTooHigh {
                        progress,
                        height: point.height - top_end,
                    });
                }
                pts[n] = Vec2::new(progress, point.height);
                n += 1;
            }
        }
    }
    pts[n] = Vec2::new(distance, end_sole);
    n += 1;
    out.hull.set_from_sorted(&pts[..n]);
    out.spacing = distance / (count + 1) as f32;
    Ok(())
}
