//! Property invariants of the filtered path and the two-bone IK.

use predict_core::config::PredictConfig;
use predict_core::glam::{Vec2, Vec3};
use predict_core::ik::{TwoBone, solve_two_bone};
use predict_core::predict::Rejection;
use predict_core::predict::hull::UpperHull;
use predict_core::predict::transitions::{SwingEnds, SwingProfile, profile_swing};
use predict_core::terrain::{HitStatus, Terrain, TriangleTerrain};
use predict_tests::strategies::{proptest_config, rough_heightfield};
use proptest::prelude::*;

proptest! {
    #![proptest_config(proptest_config(256))]

    /// The transition boxes sweep down only to the line from the start's sole to the landing's,
    /// yet the filtered path is the one every box swept all the way down gives: ground on or
    /// below that line is never on the hull. Each point found is that box's own sweep's, and a
    /// swing is rejected exactly when some box starts inside or finds ground too high.
    #[test]
    fn sweeps_to_the_chord_keep_the_hull_of_full_sweeps(mesh in rough_heightfield(), at in (0.0f32..1.0, 0.0f32..1.0), step in (-1.5f32..1.5, -1.5f32..1.5), soles in (-0.15f32..0.5, -0.15f32..0.5), yaw in -3.2f32..3.2) {
        let terrain = TriangleTerrain::new(mesh.vertices, mesh.triangles).unwrap();
        let brute = terrain.to_brute_force();
        let (lo, hi) = terrain.bounds().unwrap();
        let start = Vec3::new(lo.x + (hi.x - lo.x) * at.0, 0.0, lo.z + (hi.z - lo.z) * at.1);
        let ends = SwingEnds {
            start,
            start_sole: soles.0,
            end: start + Vec3::new(step.0, 0.0, step.1),
            end_sole: soles.1,
            yaw,
        };
        let config = PredictConfig::default();
        let mut out = SwingProfile::default();
        let result = profile_swing(&terrain, &ends, &config, &mut out);
        // A record written over an earlier, longer profile's (only what a profile sets is
        // written) reads the same as a fresh one: nothing of the earlier profile shows.
        let mut reused = SwingProfile::default();
        let longer = SwingEnds { end: start + Vec3::new(1.2 - step.1, 0.0, 1.3 + step.0), ..ends };
        let _ = profile_swing(&terrain, &longer, &config, &mut reused);
        prop_assert_eq!(profile_swing(&terrain, &ends, &config, &mut reused), result);
        prop_assert_eq!(reused.points(), out.points());
        prop_assert_eq!(reused.hull.points(), out.hull.points());
        prop_assert_eq!(reused, out);
        let Some(query) = out.query else {
            prop_assert!(result.is_ok());
            return Ok(());
        };
        let top_end = soles.0.max(soles.1);
        let (mut full, mut too_high) = (vec![Vec2::new(0.0, soles.0)], false);
        for k in 0..query.count {
            let mut sweep = query.sweep(k);
            let bottom = sweep.center.y - sweep.half_extents.y;
            sweep.max_distance = bottom - (soles.0.min(soles.1) - 10.0);
            let progress = out.spacing * (k + 1) as f32;
            match brute.sweep_box(&sweep).unwrap() {
                Some(h) if h.status == HitStatus::StartInside => too_high = true,
                Some(h) if h.status == HitStatus::Clear => {
                    let height = bottom - h.time_of_impact;
                    too_high |= height - top_end > config.transition_height_threshold;
                    full.push(Vec2::new(progress, height));
                    if !too_high && let Some(p) = out.points().get(k) && p.hit {
                        prop_assert!((p.height - height).abs() <= 1e-6, "box {}: {} against {}", k, p.height, height);
                    }
                }
                _ => {}
            }
        }
        prop_assert_eq!(matches!(result, Err(Rejection::TransitionTooHigh { .. })), too_high);
        if too_high {
            return Ok(());
        }
        prop_assert!(result.is_ok());
        let distance = Vec2::new(step.0, step.1).length();
        full.push(Vec2::new(distance, soles.1));
        let full = UpperHull::from_sorted(&full);
        for p in full.points().iter().chain(out.hull.points()) {
            let (a, b) = (full.height_at(p.x).unwrap(), out.hull.height_at(p.x).unwrap());
            prop_assert!((a - b).abs() <= 1e-5, "at {}: full sweeps' hull {} against {}", p.x, a, b);
        }
    }

    #[test]
    fn filtered_path_is_upper_convex_and_above_every_point(mut pts in prop::collection::vec((0.0f32..2.0, -0.5f32..0.5), 2..34)) {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let points: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let hull = UpperHull::from_sorted(&points);
        let h = hull.points();
        prop_assert!(!h.is_empty());
        // Upper convex: slopes never increase.
        for w in h.windows(3) {
            let s1 = (w[1].y - w[0].y) / (w[1].x - w[0].x);
            let s2 = (w[2].y - w[1].y) / (w[2].x - w[1].x);
            prop_assert!(s2 <= s1 + 1e-4, "slopes {s1} then {s2}");
        }
        // Every point lies on or below the path; the path's ends are the first and last points' x.
        for p in &points {
            let y = hull.height_at(p.x).unwrap();
            prop_assert!(p.y <= y + 1e-5, "{p} above path {y}");
        }
        prop_assert_eq!(h[0].x, points[0].x);
        prop_assert_eq!(h[h.len() - 1].x, points[points.len() - 1].x);
    }

    #[test]
    fn two_bone_reaches_reachable_targets_and_clamps_the_rest(
        thigh in 0.2f32..0.6, shin in 0.2f32..0.6,
        dir in prop::array::uniform3(-1.0f32..1.0), reach in 0.0f32..1.6,
        pole in prop::array::uniform3(-1.0f32..1.0),
    ) {
        let hip = Vec3::new(0.0, 1.0, 0.0);
        let knee = hip + Vec3::new(0.0, -thigh, 0.05).normalize() * thigh;
        let ankle = knee + Vec3::new(0.0, -1.0, -0.05).normalize() * shin;
        let leg = TwoBone { hip, knee, ankle };
        let d = Vec3::from_array(dir).normalize_or(Vec3::NEG_Y);
        let full = thigh + shin;
        let target = hip + d * (reach * full);
        let s = solve_two_bone(&leg, target, Vec3::from_array(pole), 0.999);
        prop_assert!((s.knee.distance(hip) - thigh).abs() < 1e-4);
        prop_assert!((s.knee.distance(s.ankle) - shin).abs() < 1e-4);
        let dist = reach * full;
        let min = (thigh - shin).abs() + 1e-5;
        if dist >= min + 1e-4 && dist <= full * 0.999 - 1e-4 {
            prop_assert!(s.ankle.distance(target) < 1e-4, "missed a reachable target by {}", s.ankle.distance(target));
            prop_assert!(!s.over_reach);
        }
        if dist > full {
            prop_assert!(s.over_reach && s.clamped);
            prop_assert!(s.ankle.distance(hip) <= full * 0.999 + 1e-4, "leg straightened fully");
        }
    }
}
