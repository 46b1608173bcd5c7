//! The planned swing never puts the foot box into the terrain: random curbs and blocks lower than
//! `transition_height_threshold`, every planned swing checked by brute force at 1 ms steps.

use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::landing::{foot_box_half_extents, foot_yaw};
use predict_core::predict::{ClipTimes, FootIk, FrameInput};
use predict_core::terrain::{BoxSweep, BruteForceTerrain, HitStatus, Terrain, TriangleTerrain};
use predict_eval::gait;
use predict_eval::scenes::Scene;
use predict_eval::sim::Character;
use predict_tests::strategies::proptest_config;
use proptest::prelude::*;

/// Flat ground with blocks across the path: `(near face z, depth, height)`.
fn blocks(list: &[(f32, f32, f32)]) -> Scene {
    let mut profile = vec![(-2.0f32, 0.0f32)];
    let mut z = 0.5f32;
    for &(gap, depth, height) in list {
        z += gap;
        profile.extend([(z, 0.0), (z, height), (z + depth, height), (z + depth, 0.0)]);
        z += depth;
    }
    profile.push((z + 4.0, 0.0));
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for w in profile.windows(2) {
        let ((z0, y0), (z1, y1)) = (w[0], w[1]);
        let b = vertices.len() as u32;
        vertices.extend([
            Vec3::new(-1.5, y0, z0),
            Vec3::new(1.5, y0, z0),
            Vec3::new(1.5, y1, z1),
            Vec3::new(-1.5, y1, z1),
        ]);
        let want = Vec3::new(0.0, z1 - z0, -(y1 - y0));
        for t in [[b, b + 1, b + 2], [b, b + 2, b + 3]] {
            let [p, q, r] = t.map(|i| vertices[i as usize]);
            triangles.push(if (q - p).cross(r - p).dot(want) >= 0.0 {
                t
            } else {
                [t[0], t[2], t[1]]
            });
        }
    }
    Scene {
        name: "blocks".into(),
        vertices,
        triangles,
    }
}

/// Vertical gap of a (tilted) foot box to the terrain: negative when it penetrates.
fn gap(
    terrain: &BruteForceTerrain,
    ankle: Vec3,
    toe: Vec3,
    tilt: Quat,
    config: &PredictConfig,
) -> Option<f32> {
    let half = foot_box_half_extents(config);
    let rotation = tilt * Quat::from_rotation_y(foot_yaw(ankle, toe, 0.0));
    let reach = Vec3::new(toe.x - ankle.x, 0.0, toe.z - ankle.z).length() * 0.5;
    let centre = ankle + rotation * Vec3::new(0.0, half.y - config.foot_height_modify, reach);
    let sweep = BoxSweep {
        center: centre + Vec3::Y,
        half_extents: half,
        rotation,
        direction: Vec3::NEG_Y,
        max_distance: 3.0,
    };
    terrain
        .sweep_box(&sweep)
        .unwrap()
        .and_then(|h| match h.status {
            HitStatus::Clear => Some(h.time_of_impact - 1.0),
            HitStatus::StartInside => Some(-1.0),
            HitStatus::BackFace => None,
        })
}

proptest! {
    #![proptest_config(proptest_config(64))]

    #[test]
    fn planned_swings_never_penetrate(list in prop::collection::vec((0.3f32..1.5, 0.1f32..0.6, 0.02f32..0.3), 1..5)) {
        let scene = blocks(&list);
        let terrain = TriangleTerrain::new(scene.vertices.clone(), scene.triangles.clone()).unwrap();
        let brute = terrain.to_brute_force();
        let c = Character::generated();
        let config = PredictConfig::default();
        let clips = [&c.walk];
        let mut ik = FootIk::new(2).unwrap();
        let fps = 60.0;
        let root_at = |t: f32| Vec3::new(0.0, 0.0, 1.4 * t);
        let mut swings = 0;
        let end = scene.vertices.iter().map(|v| v.z).fold(f32::MIN, f32::max) - 1.5;
        let frames = ((end / 1.4) * fps) as usize;
        for k in 0..frames {
            let t = k as f32 / fps;
            let times = [t % c.walk.length()];
            let legs = [0, 1].map(|s| gait::leg_pose(&c.rig, s, c.walk.ankle_root_space(s, times[0]), c.walk.toe_root_space(s, times[0])).foot());
            let input = FrameInput {
                dt: if k == 0 { 0.0 } else { 1.0 / fps }, root_position: root_at(t), root_rotation: Quat::IDENTITY,
                root_velocity: Vec3::Z * 1.4, yaw_rate: 0.0, clips: &clips, weights: &[1.0],
                times: ClipTimes::PerClip(&times), legs: &legs, run_weight: 0.0, moving: true, root_prediction: Default::default(),
            };
            let out = *ik.update(&input, &terrain, &config).unwrap();
            for f in 0..2 {
                let d = &ik.debug()[f];
                let Some(plan) = d.plan else { continue };
                if !out.lifted_off(f) {
                    continue;
                }
                swings += 1;
                // Replay the swing at 1 ms steps with the animation the plan will see.
                let steps = (plan.duration * 1000.0) as usize;
                for ms in 0..=steps {
                    let dt = ms as f32 / 1000.0;
                    let u = (dt / plan.duration).min(1.0);
                    let clip_t = t + dt;
                    let root = root_at(clip_t);
                    let raw = root + c.walk.ankle_root_space(f, clip_t % c.walk.length());
                    let toe = root + c.walk.toe_root_space(f, clip_t % c.walk.length());
                    let (ankle, tilt) = plan.pose_at(raw, toe, root.y, u, config.foot_height_modify);
                    if let Some(g) = gap(&brute, ankle, toe - raw + ankle, tilt, &config) {
                        prop_assert!(g > -2e-3, "foot {f} swing from t = {t}: box {:.1} mm deep at u = {u:.3}", -g * 1000.0);
                    }
                }
            }
        }
        prop_assert!(swings >= 4, "{swings} swings planned");
    }
}
