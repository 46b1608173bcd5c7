//! The generated skinned biped (`assets/character/generated_biped.glb`): the committed file
//! equals a fresh generation, its bake equals the committed expected curves (golden), the bake
//! recovers the clips it was made from, and import → bake → load round-trips for random gaits.
//!
//! Regenerate with `cargo run --release -p predict-eval -- --write-character
//! assets/character/generated_biped.glb`, then the expected bakes with `cargo run --release -p
//! curve-bake -- bake assets/character/generated_biped.glb --out assets/character/baked --force`.

use std::path::{Path, PathBuf};

use curve_bake::{BakeOptions, bake_file, read_clip, write_clip};
use predict_core::clip::{Clip, Direction};
use predict_eval::character_glb::{character_glb, character_glb_with, clips};
use predict_eval::gait::{self, GaitParams, Rig};
use predict_tests::strategies::proptest_config;
use proptest::prelude::*;

fn asset(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/character")
        .join(rel)
}

#[test]
fn committed_character_equals_a_fresh_generation() {
    let path = asset("generated_biped.glb");
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes == character_glb(&Rig::default()),
        "{} differs from a fresh generation; rerun the commands in this file's doc",
        path.display()
    );
    assert!(bytes.len() < 1 << 20, "{} bytes", bytes.len());
}

/// Largest difference between two clips' ankle and toe keys (times and values).
fn curve_distance(a: &Clip, b: &Clip) -> f32 {
    let mut worst = 0.0f32;
    for (fa, fb) in a.feet.iter().zip(&b.feet) {
        for (ca, cb) in [
            (&fa.ankle_root_space, &fb.ankle_root_space),
            (&fa.toe_root_space, &fb.toe_root_space),
        ] {
            assert_eq!(ca.keys().len(), cb.keys().len(), "{}", a.name);
            for (ka, kb) in ca.keys().iter().zip(cb.keys()) {
                worst = worst
                    .max((ka.time - kb.time).abs())
                    .max((ka.value - kb.value).abs().max_element());
            }
        }
    }
    worst
}

#[test]
fn baking_the_generated_character_matches_the_committed_curves() {
    let baked = bake_file(&asset("generated_biped.glb"), &BakeOptions::default(), &[]).unwrap();
    assert_eq!(baked.baked.len(), 12, "walk and run in six directions");
    // The idle moves no joint: it has no gait and is reported, not baked.
    assert_eq!(baked.skipped.len(), 1);
    assert_eq!(baked.skipped[0].0, "Idle");
    for b in &baked.baked {
        let expected_path = asset(&format!("baked/{}.clip.json", b.clip.name));
        let expected = read_clip(&expected_path).unwrap();
        let d = curve_distance(&b.clip, &expected);
        assert!(d <= 1e-5, "{}: curves differ by {d}", b.clip.name);
        assert_eq!(b.clip.phases, expected.phases, "{}", b.clip.name);
        assert!((b.clip.root_velocity - expected.root_velocity).length() <= 1e-5);
        assert_eq!(
            (b.clip.gait, b.clip.direction),
            (expected.gait, expected.direction)
        );
    }
}

#[test]
fn the_bake_recovers_the_clips_the_file_was_made_from() {
    let rig = Rig::default();
    let source = clips(&rig);
    let baked = bake_file(&asset("generated_biped.glb"), &BakeOptions::default(), &[]).unwrap();
    for b in &baked.baked {
        let original = source.iter().find(|c| c.name == b.clip.name).unwrap();
        assert_eq!(b.clip.direction, original.direction);
        // In place, the root velocity is the stance feet's slide: the clip's own velocity.
        let dv = (b.clip.root_velocity - original.root_velocity).length();
        assert!(
            dv < 0.01,
            "{}: {} vs {}",
            b.clip.name,
            b.clip.root_velocity,
            original.root_velocity
        );
        // The ankles are where the skeleton put them: the clip's, drawn in to the leg's reach
        // where a run stretches past it.
        let times: Vec<f32> = original.feet[0]
            .ankle_root_space
            .keys()
            .iter()
            .map(|k| k.time)
            .collect();
        for &t in times.iter().step_by(3) {
            for side in 0..2 {
                let posed = gait::leg_pose(
                    &rig,
                    side,
                    original.ankle_root_space(side, t),
                    original.toe_root_space(side, t),
                );
                let d = b.clip.ankle_root_space(side, t).distance(posed.ankle);
                assert!(d < 1e-4, "{} foot {side} at {t}: {d}", b.clip.name);
            }
        }
        // Detection finds the designed swings, inside them (the first and last centimetres of
        // a swing are within the 5 cm contact band).
        for side in 0..2 {
            let given = original.phases.swings(side);
            let found = b.clip.phases.swings(side);
            assert_eq!(found.len(), given.len(), "{} foot {side}", b.clip.name);
            for (g, f) in given.iter().zip(found) {
                let (g0, g1) = (g.lift_off, g.lift_off + g.duration);
                let f0 = f.lift_off;
                let f1 = f.lift_off + f.duration;
                let wrap = |x: f32| x.rem_euclid(original.length());
                assert!(
                    wrap(f0 - g0) < 0.3 * g.duration && wrap(g1 - f1) < 0.3 * g.duration,
                    "{} foot {side}: given {g0}..{g1}, found {f0}..{f1}",
                    b.clip.name
                );
            }
        }
    }
}

proptest! {
    #![proptest_config(proptest_config(24))]

    /// Any walk the generator can make survives glTF export, import, bake, the asset file and
    /// loading: same root velocity, one swing per foot per cycle, identical clip after the file.
    #[test]
    fn import_bake_load_round_trips(
        speed in 0.6f32..2.5,
        cycle in 0.7f32..1.4,
        step in 0.06f32..0.2,
        direction in prop::sample::select(Direction::ALL.to_vec()),
    ) {
        let rig = Rig::default();
        let params = GaitParams { speed, cycle, step_height: step, ..GaitParams::WALK };
        let clip = gait::make_clip(&rig, &params, direction);
        let dir = std::env::temp_dir().join(format!("char-rt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let glb = dir.join("walk.glb");
        std::fs::write(&glb, character_glb_with(&rig, std::slice::from_ref(&clip))).unwrap();
        let baked = bake_file(&glb, &BakeOptions::default(), &[]).unwrap();
        prop_assert_eq!(baked.baked.len(), 1);
        let b = &baked.baked[0].clip;
        prop_assert!((b.root_velocity - clip.root_velocity).length() < 0.02 * speed.max(1.0),
            "{} vs {}", b.root_velocity, clip.root_velocity);
        for side in 0..2 {
            prop_assert_eq!(b.phases.swings(side).len(), 1);
        }
        let file = dir.join("walk.clip.json");
        write_clip(b, &file, true).unwrap();
        prop_assert_eq!(&read_clip(&file).unwrap(), b);
    }
}

#[test]
fn explicit_phases_replace_detection_and_warn_where_they_disagree() {
    use predict_core::phase::PhasePlacement;
    let mut options = BakeOptions::default();
    // The generator's own parameters: rules (a) and (c), left foot lifting at the clip start.
    options.phases.insert(
        "Walk_F".into(),
        PhasePlacement::biped(gait::LEFT_LIFT_FRACTION),
    );
    let file = asset("generated_biped.glb");
    let baked = bake_file(&file, &options, &["Walk_F".to_string()]).unwrap();
    let b = &baked.baked[0];
    let source = gait::make_clip(&Rig::default(), &GaitParams::WALK, Direction::F);
    assert_eq!(b.clip.phases, source.phases);
    // Detection lifts later and lands earlier than the design (the first and last centimetres of
    // the swing are inside the contact band): beyond the default 0.08 s, so both feet warn.
    assert_eq!(b.warnings.len(), 2, "{:?}", b.warnings);
    assert!(b.warnings[0].contains("Walk_F foot 0"), "{}", b.warnings[0]);
    options.phase_tolerance = 0.2;
    let quiet = bake_file(&file, &options, &["Walk_F".to_string()]).unwrap();
    assert!(quiet.baked[0].warnings.is_empty());
    // A take (it travels) takes no explicit phases.
    options
        .phases
        .insert("*".into(), PhasePlacement::biped(0.0));
    let take = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/assets/mocap-bandai/walk_normal_001.bvh");
    let e = bake_file(&take, &options, &[]).unwrap_err().to_string();
    assert!(e.contains("looping"), "{e}");
}

#[test]
fn the_evaluator_drives_a_folder_of_baked_clips() {
    use predict_eval::sim::{Character, Mode, Schedule, simulate};
    let c = Character::from_baked_folder(&asset("baked")).unwrap();
    assert_eq!(
        (c.walk.name.as_str(), c.run.name.as_str()),
        ("Walk_F", "Run_F")
    );
    let terrain = predict_eval::scenes::flat().terrain().unwrap();
    let run = simulate(
        &terrain,
        &c,
        Schedule::Walk,
        Mode::Predictive,
        60,
        2.0,
        &c.config(),
    )
    .unwrap();
    assert!(run.frames.last().unwrap().root.z > 2.0);
    let empty = std::env::temp_dir().join(format!("empty-baked-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let e = Character::from_baked_folder(&empty).unwrap_err();
    assert!(e.contains("no walking clip"), "{e}");
}
