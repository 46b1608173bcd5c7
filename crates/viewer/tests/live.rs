//! The viewer's simulation is the evaluator's: same frames, plus the forecast it draws.

use predict_core::config::PredictConfig;
use predict_eval::sim::{Character, Mode, simulate};
use viewer::live::{Body, Live, LoadedScene, PREDICTIVE, REACTIVE};

fn live(scenario: &str) -> Live {
    let scene = LoadedScene::scenario(scenario).unwrap();
    Live::new(scene, Body::generated(), PredictConfig::default(), 60)
}

#[test]
fn both_sides_match_the_evaluator_frame_for_frame() {
    let mut l = live("stairs_up_15cm");
    for _ in 1..240 {
        l.step();
    }
    let terrain = &l.scene.terrain;
    let character = Character::generated();
    for (side, mode) in [(PREDICTIVE, Mode::Predictive), (REACTIVE, Mode::Reactive)] {
        let run = simulate(
            terrain,
            &character,
            l.scene.schedule,
            mode,
            60,
            4.0,
            &PredictConfig::default(),
        )
        .unwrap();
        assert_eq!(
            l.history(side).frames.as_slice(),
            &run.frames[..240],
            "{mode:?}"
        );
    }
}

#[test]
fn the_forecast_swing_ends_on_the_predicted_landing() {
    let mut l = live("stairs_up_15cm");
    let mut checked = 0;
    for _ in 0..400 {
        l.step();
        let ik = l.walker(PREDICTIVE).ik();
        let (debug, output) = (ik.debug().to_vec(), *ik.output());
        for (foot, d) in debug.iter().enumerate().take(2) {
            if output.lifted_off(foot) {
                let Some(plan) = d.plan else { continue };
                let path = l.planned(foot);
                assert!(path.len() > 5, "{} samples", path.len());
                let end = *path.last().unwrap();
                assert!(
                    end.distance(plan.landing) < 0.01,
                    "forecast ends at {end}, predicted landing {}",
                    plan.landing
                );
                assert!(l.planned_pelvis().is_some());
                checked += 1;
            }
        }
    }
    assert!(checked >= 6, "only {checked} swings checked");
}

#[test]
fn the_run_restarts_at_its_end() {
    let mut l = live("flat_run");
    let duration = l.scene.schedule.duration();
    let frames = (duration * 60.0) as usize + 5;
    let mut restarted = false;
    for _ in 0..frames {
        let before = l.time();
        l.step();
        restarted |= l.time() < before;
    }
    assert!(restarted);
    assert!(l.history(PREDICTIVE).frames.len() < 10);
}

#[test]
fn bad_inputs_name_what_is_wrong() {
    let e = LoadedScene::scenario("stairs_sideways").unwrap_err();
    assert!(
        e.contains("stairs_sideways") && e.contains("stairs_up_15cm"),
        "{e}"
    );
    let e = LoadedScene::gltf("/nonexistent/terrain.glb".as_ref()).unwrap_err();
    assert!(e.contains("/nonexistent/terrain.glb"), "{e}");
    let e = Body::load("/tmp/hero.fbx".as_ref()).unwrap_err();
    assert!(e.contains("/tmp/hero.fbx") && e.contains(".bvh"), "{e}");
    let e = Body::load("/nonexistent/walk.bvh".as_ref()).unwrap_err();
    assert!(e.contains("/nonexistent/walk.bvh"), "{e}");
}

/// A shared asset, by its path under `../shared/assets/`.
fn shared(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/assets")
        .join(rel)
}

/// Steps `body` over `scenario` for `frames` frames: no refused frame, and it got somewhere.
fn assert_walks(body: Body, scenario: &str, frames: usize) {
    let mut l = Live::new(
        LoadedScene::scenario(scenario).unwrap(),
        body,
        PredictConfig::default(),
        60,
    );
    for _ in 0..frames {
        l.step();
    }
    assert!(l.error.is_none(), "{:?}", l.error);
    let root = l.frame(PREDICTIVE).root;
    assert!(root.z > 1.0, "{root}");
}

#[test]
fn a_bvh_take_walks_in_the_viewer() {
    let body = Body::load(&shared("mocap-bandai/walk_normal_001.bvh")).unwrap();
    assert_walks(body, "flat", 120);
}

#[test]
fn a_gltf_biped_walks_in_the_viewer() {
    let body = Body::load(&shared("characters/CesiumMan.glb")).unwrap();
    assert_eq!(body.name(), "CesiumMan");
    assert_walks(body, "stairs_up_15cm", 240);
}

#[test]
fn a_quadruped_walks_in_the_viewer_on_four_feet() {
    let body = Body::load(&shared("characters/Fox.glb")).unwrap();
    assert_eq!(body.name(), "Fox");
    let mut l = Live::new(
        LoadedScene::scenario("flat").unwrap(),
        body,
        PredictConfig::default(),
        60,
    );
    for _ in 0..60 {
        l.step();
    }
    assert!(l.error.is_none(), "{:?}", l.error);
    let frame = l.frame(PREDICTIVE);
    assert_eq!(frame.feet().len(), 4);
    assert!(frame.feet().iter().any(|f| f.in_swing));
    let mut g = viewer::render::Geometry::default();
    viewer::draw::character(&mut g, frame, 1.0, [1.0; 4]);
    assert!(!g.triangles.is_empty());
}

#[test]
fn the_skinned_mesh_follows_the_solved_legs() {
    use viewer::render::Geometry;
    let mut l = live("stairs_up_15cm");
    l.mesh = Some(viewer::skin::SkinnedMesh::generated().unwrap());
    for _ in 0..150 {
        l.step();
    }
    let mut g = Geometry::default();
    l.mesh
        .as_ref()
        .unwrap()
        .draw(&mut g, l.frame(PREDICTIVE), [1.0; 4]);
    assert!(g.triangles.len() > 100);
    let frame = l.frame(PREDICTIVE);
    for foot in frame.feet() {
        // Some vertex of the foot's and shin's flesh lies around each solved joint.
        for (joint, reach) in [(foot.ankle, 0.1), (foot.knee, 0.1), (foot.hip, 0.12)] {
            let near = g
                .triangles
                .iter()
                .map(|v| predict_core::glam::Vec3::from(v.position).distance(joint))
                .fold(f32::MAX, f32::min);
            assert!(near < reach, "nearest vertex {near} m from {joint}");
        }
    }
    // A glTF character's own mesh loads and poses too.
    let cesium = viewer::skin::SkinnedMesh::load(&shared("characters/CesiumMan.glb")).unwrap();
    let mut g = Geometry::default();
    cesium.draw(&mut g, frame, [1.0; 4]);
    assert!(
        g.triangles
            .iter()
            .all(|v| v.position.iter().all(|c| c.is_finite()))
    );
    let e = viewer::skin::SkinnedMesh::load("/nonexistent/hero.glb".as_ref()).unwrap_err();
    assert!(e.contains("/nonexistent/hero.glb"), "{e}");
}

#[test]
fn the_keyboard_strafes_along_the_path() {
    use predict_core::glam::{Quat, Vec3};
    use viewer::live::{Control, Steer};
    let mut l = live("stairs_up_15cm");
    l.control = Control::Keyboard;
    let left = Steer {
        left: true,
        ..Steer::default()
    };
    for _ in 0..240 {
        l.steer(left, 1.0 / 60.0);
        l.step();
    }
    assert!(l.error.is_none(), "{:?}", l.error);
    // The body has turned to face across the path (its right toward the stairs) and strafes
    // left along it.
    let frame = *l.frame(PREDICTIVE);
    let facing = frame.rotation * Vec3::Z;
    assert!(
        frame
            .rotation
            .angle_between(Quat::from_rotation_y(-core::f32::consts::FRAC_PI_2))
            < 1e-3,
        "facing {facing}"
    );
    assert!(
        frame.root.z > 1.5 && frame.root.x.abs() < 1e-3,
        "{}",
        frame.root
    );
    let m = l.measure(PREDICTIVE);
    assert_eq!(m.swing_collision_frames, 0, "{m:?}");
    // Letting go stops without swinging round.
    for _ in 0..120 {
        l.steer(Steer::default(), 1.0 / 60.0);
        l.step();
    }
    assert!(l.key_heading.angle > 1.5, "{:?}", l.key_heading);
    assert_eq!(l.keys.0, 0.0);
}
