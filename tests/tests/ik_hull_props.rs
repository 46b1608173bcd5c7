//! Property invariants of the filtered path and the two-bone IK.

use predict_core::glam::{Vec2, Vec3};
use predict_core::ik::{TwoBone, solve_two_bone};
use predict_core::predict::hull::UpperHull;
use predict_tests::strategies::proptest_config;
use proptest::prelude::*;

proptest! {
    #![proptest_config(proptest_config(256))]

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
