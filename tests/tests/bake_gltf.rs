//! Baking the real glTF characters in `../shared/assets/characters/` (loaded from there, never
//! copied): RobotExpressive (feet parented to an IK root, no toe joints), CesiumMan (numbered
//! joints under a Z-up root), the Fox (a quadruped in centimetres); and bad input.

use std::path::{Path, PathBuf};

use curve_bake::{BakeError, BakeOptions, BoneMap, bake_file, read_clip, write_clip};
use predict_core::clip::{Clip, Gait};

fn character(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/assets/characters")
        .join(name);
    assert!(
        p.is_file(),
        "the shared character is missing: {} (see ../shared/assets/README.md)",
        p.display()
    );
    p
}

fn bake(name: &str, options: &BakeOptions, clips: &[&str]) -> Vec<Clip> {
    let only: Vec<String> = clips.iter().map(|s| (*s).to_string()).collect();
    bake_file(&character(name), options, &only)
        .unwrap_or_else(|e| panic!("{e}"))
        .baked
        .into_iter()
        .map(|b| b.clip)
        .collect()
}

/// Every foot swings, and in lift-off order the feet take turns at least once: not all lift
/// together.
fn assert_gait(clip: &Clip, feet: usize) {
    assert_eq!(clip.feet.len(), feet, "{}", clip.name);
    assert!(clip.phases.is_looping(), "{} should loop", clip.name);
    let lifts: Vec<f32> = (0..feet)
        .map(|f| {
            let s = clip.phases.swings(f);
            assert!(!s.is_empty(), "{}: foot {f} never swings", clip.name);
            s[0].lift_off
        })
        .collect();
    let spread = lifts.iter().copied().fold(f32::MIN, f32::max)
        - lifts.iter().copied().fold(f32::MAX, f32::min);
    assert!(
        spread > 0.15 * clip.length(),
        "{}: feet lift together ({lifts:?})",
        clip.name
    );
    // Root-space curves are finite over the whole loop; a swing lifts the foot off its stance.
    for f in 0..clip.feet.len() {
        let (lo, hi) = (0..=40)
            .map(|k| clip.ankle_root_space(f, clip.length() * k as f32 / 40.0).y)
            .fold((f32::MAX, f32::MIN), |(a, b), y| (a.min(y), b.max(y)));
        assert!(
            lo.is_finite() && hi - lo > 0.03,
            "{} foot {f}: {lo}..{hi}",
            clip.name
        );
    }
}

/// What a baked biped loop must hold: over two cycles the feet's lift-offs alternate; a
/// walking swing takes 30–50 % of its cycle (when `share` is asked); at every detected landing
/// the heel or toe is within 2 cm (scaled to the leg) of that foot's lowest height.
fn assert_biped_phases(b: &curve_bake::Baked, share: bool) {
    let clip = &b.clip;
    let len = clip.length();
    let mut lifts: Vec<(f32, usize)> = (0..2)
        .flat_map(|f| {
            clip.phases
                .swings(f)
                .iter()
                .flat_map(move |s| [(s.lift_off, f), (s.lift_off + len, f)])
        })
        .collect();
    lifts.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in lifts.windows(2) {
        assert_ne!(
            w[0].1, w[1].1,
            "{}: foot {} lifts twice in a row",
            clip.name, w[0].1
        );
    }
    let scale = (b.legs.thigh + b.legs.shin) / 0.85;
    for f in 0..2 {
        for s in clip.phases.swings(f) {
            if share {
                let p = s.duration / len;
                assert!(
                    (0.3..=0.5).contains(&p),
                    "{} foot {f}: swing is {:.0} %",
                    clip.name,
                    p * 100.0
                );
            }
            let t = (s.lift_off + s.duration).rem_euclid(len);
            let heel = clip.ankle_root_space(f, t).y - b.lowest_ankle[f];
            let ball = clip.toe_root_space(f, t).y - b.lowest_toe[f];
            assert!(
                heel.min(ball) <= 0.02 * scale,
                "{} foot {f}: lands {heel} (heel) / {ball} (toe) above its lowest",
                clip.name
            );
        }
    }
}

#[test]
fn robot_expressive_walk_and_run_bake_without_toe_joints() {
    let clips = bake(
        "RobotExpressive.glb",
        &BakeOptions::default(),
        &["Walking", "Running"],
    );
    assert_eq!(clips.len(), 2);
    // File order: Running comes before Walking in RobotExpressive.
    let (run, walk) = (&clips[0], &clips[1]);
    assert_eq!((walk.name.as_str(), walk.gait), ("Walking", Gait::Walk));
    assert_eq!((run.name.as_str(), run.gait), ("Running", Gait::Run));
    for c in [walk, run] {
        assert_gait(c, 2);
        // An in-place loop: the root travels at the speed the stance feet slide back, forward.
        assert!(c.root_velocity.z > 1.0, "{}: {}", c.name, c.root_velocity);
        assert!(c.root_velocity.x.abs() < 0.2 * c.root_velocity.z);
        // The derived toe sits ahead of the ankle when the foot is down.
        let t = c.phases.swings(0)[0].lift_off - 0.05;
        let d = c.toe_root_space(0, t) - c.ankle_root_space(0, t);
        assert!(d.z > 0.1, "{}: toe − ankle {d}", c.name);
    }
    assert!(run.root_velocity.z > walk.root_velocity.z);
    let baked = bake_file(
        &character("RobotExpressive.glb"),
        &BakeOptions::default(),
        &["Walking".to_string(), "Running".to_string()],
    )
    .unwrap();
    for b in &baked.baked {
        assert_biped_phases(b, b.clip.gait == Gait::Walk);
    }
}

#[test]
fn cesium_man_walks_under_its_z_up_root() {
    let clips = bake("CesiumMan.glb", &BakeOptions::default(), &[]);
    assert_eq!(clips.len(), 1);
    let c = &clips[0];
    assert_gait(c, 2);
    assert!(
        (0.3..1.5).contains(&c.root_velocity.z),
        "{}",
        c.root_velocity
    );
    // Y is up after the file's Z-up root: ankles stay near the floor, far below the hips.
    let y = c.ankle_root_space(0, 0.0).y;
    assert!((-0.05..0.4).contains(&y), "{y}");
    // Its foot slides back while it rises, long before it moves forward: the stance lasts while
    // the foot keeps sliding back (up to 0.4 leg high), which puts the swing at 30–50 %.
    let baked = bake_file(&character("CesiumMan.glb"), &BakeOptions::default(), &[]).unwrap();
    assert_biped_phases(&baked.baked[0], true);
}

#[test]
fn the_fox_is_a_quadruped_with_four_feet() {
    let options = BakeOptions {
        unit: Some(0.01),
        ..BakeOptions::default()
    };
    let clips = bake("Fox.glb", &options, &["Walk", "Run"]);
    for c in &clips {
        assert_gait(c, 4);
        assert!(c.root_velocity.z > 0.3, "{}: {}", c.name, c.root_velocity);
    }
    // Survey (standing and looking around) has no gait: skipped, not fatal, when not asked for.
    let all = bake_file(&character("Fox.glb"), &options, &[]).unwrap();
    assert_eq!(all.baked.len(), 2);
    assert_eq!(all.skipped.len(), 1);
    assert_eq!(all.skipped[0].0, "Survey");
}

#[test]
fn a_mapping_file_gives_the_same_bake_as_detection() {
    let dir = std::env::temp_dir().join(format!("bake-gltf-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = dir.join("robot.bones.json");
    std::fs::write(
        &map,
        r#"{"pelvis": "Hips", "feet": [
            {"hip": "UpperLegL", "knee": "LowerLegL", "ankle": "FootL"},
            {"hip": "UpperLegR", "knee": "LowerLegR", "ankle": "FootR", "toe": null}]}"#,
    )
    .unwrap();
    let mapped = BakeOptions {
        mapping: Some(BoneMap::read_mapping(&map).unwrap()),
        ..BakeOptions::default()
    };
    assert_eq!(
        bake("RobotExpressive.glb", &mapped, &["Walking"]),
        bake("RobotExpressive.glb", &BakeOptions::default(), &["Walking"])
    );
    // A name the skeleton lacks: the error names it and lists the joints there are.
    std::fs::write(
        &map,
        r#"{"pelvis": "Hips", "feet": [{"hip": "Thigh", "knee": "LowerLegL", "ankle": "FootL"}]}"#,
    )
    .unwrap();
    let wrong = BakeOptions {
        mapping: Some(BoneMap::read_mapping(&map).unwrap()),
        ..BakeOptions::default()
    };
    let e = bake_file(&character("RobotExpressive.glb"), &wrong, &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("`Thigh`") && e.contains("UpperLegL"), "{e}");
}

#[test]
fn baked_gltf_clips_round_trip_through_the_asset_file() {
    let dir = std::env::temp_dir().join(format!("bake-gltf-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for clip in bake("CesiumMan.glb", &BakeOptions::default(), &[]) {
        let path = dir.join("cesium.clip.json");
        write_clip(&clip, &path, true).unwrap();
        assert_eq!(read_clip(&path).unwrap(), clip);
    }
}

#[test]
fn bad_gltf_input_names_the_file_and_animation() {
    let dir = std::env::temp_dir().join(format!("bake-gltf-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let junk = dir.join("junk.glb");
    std::fs::write(&junk, b"glTF\x02\x00\x00\x00 not really").unwrap();
    let e = bake_file(&junk, &BakeOptions::default(), &[]).unwrap_err();
    assert!(matches!(e, BakeError::Parse { .. }), "{e:?}");
    assert!(e.to_string().contains("junk.glb"), "{e}");
    let e = bake_file(
        &character("RobotExpressive.glb"),
        &BakeOptions::default(),
        &["Moonwalk".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("Moonwalk") && e.contains("Walking"), "{e}");
    // Asked for by name, an animation without a gait is an error naming it.
    let e = bake_file(
        &character("RobotExpressive.glb"),
        &BakeOptions::default(),
        &["Idle".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("Idle"), "{e}");
    let txt = dir.join("notes.txt");
    std::fs::write(&txt, "hello").unwrap();
    let e = bake_file(&txt, &BakeOptions::default(), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("notes.txt") && e.contains(".glb"), "{e}");
}
