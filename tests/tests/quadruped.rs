//! The Fox (`../shared/assets/characters/Fox.glb`, a quadruped in centimetres) driven on its four
//! feet by the evaluator: each foot at its own ankle height, predictive against reactive on the
//! same frames.

use std::path::{Path, PathBuf};

use predict_eval::metrics::{Metrics, measure};
use predict_eval::scenes::{self, Scene};
use predict_eval::sim::{Character, Mode, Schedule, simulate};

fn fox() -> Character {
    let path: PathBuf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/assets/characters/Fox.glb");
    Character::from_gltf(&path, Some(0.01)).unwrap_or_else(|e| panic!("{e}"))
}

fn both(c: &Character, scene: &Scene) -> (Metrics, Metrics) {
    let terrain = scene.terrain().unwrap();
    let config = c.config();
    let run = |mode| {
        let r = simulate(
            &terrain,
            c,
            Schedule::Walk,
            mode,
            60,
            Schedule::Walk.duration(),
            &config,
        )
        .unwrap();
        assert!(r.frames.iter().all(|f| f.feet().len() == 4));
        measure(&r, &terrain, &config)
    };
    (run(Mode::Reactive), run(Mode::Predictive))
}

#[test]
fn the_fox_stands_on_four_feet_at_their_own_heights() {
    let c = fox();
    assert_eq!(c.foot_count(), 4);
    let h = c.foot_heights.clone().expect("hocks and wrists differ");
    // Hind feet (hocks) stand well above the front paws' wrists.
    assert!(h[0] > 2.0 * h[2] && h[1] > 2.0 * h[3], "{h:?}");
    assert!(c.limbs[0].bends_forward && !c.limbs[2].bends_forward);
    let (r, p) = both(&c, &scenes::flat());
    for m in [&r, &p] {
        assert_eq!(m.swing_collision_frames, 0, "{m:?}");
        assert!(m.penetration_max_mm <= 1.0, "{m:?}");
    }
    assert!(p.landing_error_cm_p95.unwrap() <= 2.0, "{p:?}");
}

#[test]
fn the_fox_steps_over_boxes_and_bumps_it_would_kick() {
    let c = fox();
    let mut scenes: Vec<Scene> = [10, 20, 30]
        .into_iter()
        .map(|h| scenes::single_box(h, 3.37))
        .collect();
    scenes.push(scenes::bumps(5, 0.6, 2));
    scenes.push(scenes::bumps(5, 0.4, 4));
    for scene in &scenes {
        let (r, p) = both(&c, scene);
        let name = &scene.name;
        assert!(r.swing_collision_frames > 0, "{name}: {r:?}");
        assert_eq!(p.swing_collision_frames, 0, "{name}: {p:?}");
    }
}

#[test]
fn the_fox_climbs_stairs_with_far_fewer_collisions() {
    let c = fox();
    let (r, p) = both(&c, &scenes::stairs(15, true));
    assert!(
        p.swing_collision_frames * 10 <= r.swing_collision_frames,
        "predictive {} vs reactive {}",
        p.swing_collision_frames,
        r.swing_collision_frames
    );
    assert!(p.pelvis_jerk_rms < r.pelvis_jerk_rms, "{p:?} vs {r:?}");
}
