//! Baking the real Bandai-Namco motion capture in `../shared/assets/mocap-bandai/` (research use
//! only, loaded from there, never copied): detected phases, landing heights, round trips, and
//! bad input that names the file and leaves earlier outputs alone.

use std::path::{Path, PathBuf};

use curve_bake::{BakeError, BakeOptions, bake_bvh, read_clip, write_clip};

fn mocap() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/assets/mocap-bandai");
    assert!(
        dir.is_dir(),
        "the shared motion capture is missing: {} (see ../shared/assets/README.md)",
        dir.display()
    );
    dir
}

fn takes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(mocap())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    v.sort();
    assert_eq!(v.len(), 6, "expected the six Bandai takes: {v:?}");
    v
}

#[test]
fn bandai_takes_have_alternating_plausible_phases() {
    for path in takes() {
        let baked = bake_bvh(&path, &BakeOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let name = baked.clip.name.clone();
        // Feet alternate: in lift-off order, no foot lifts twice before the other lifts.
        let mut lifts: Vec<(f32, usize)> = baked
            .report
            .swings
            .iter()
            .enumerate()
            .flat_map(|(f, s)| s.iter().map(move |w| (w.lift_off, f)))
            .collect();
        lifts.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert!(!lifts.is_empty(), "{name}: no swings");
        for w in lifts.windows(2) {
            assert_ne!(
                w[0].1, w[1].1,
                "{name}: foot {} lifts twice in a row at {} and {}",
                w[0].1, w[0].0, w[1].0
            );
        }
        // Swings the take's ends cut (a foot in the air at its first frame, or not down again
        // by its last) are swings too, but hold no whole step.
        let length = baked.clip.length();
        let cut =
            |s: &curve_bake::phase::DetectedSwing| s.lift_off <= 0.0 || s.landing >= length - 1e-3;
        for (foot, swings) in baked.report.swings.iter().enumerate() {
            // Walking swings take 30–50 % of the foot's cycle (lift-off to next lift-off).
            if baked.clip.gait == predict_core::clip::Gait::Walk {
                for w in swings.windows(2).filter(|w| !cut(&w[0]) && !cut(&w[1])) {
                    let cycle = w[1].lift_off - w[0].lift_off;
                    let share = (w[0].landing - w[0].lift_off) / cycle;
                    assert!(
                        (0.3..=0.5).contains(&share),
                        "{name} foot {foot}: swing is {:.0} % of its cycle",
                        share * 100.0
                    );
                }
            }
            // At every detected landing the foot (heel or toe, whichever strikes) is within 2 cm
            // of its lowest height.
            for s in swings.iter().filter(|s| !cut(s)) {
                let heel =
                    baked.clip.ankle_root_space(foot, s.landing).y - baked.lowest_ankle[foot];
                let toe = baked.clip.toe_root_space(foot, s.landing).y - baked.lowest_toe[foot];
                assert!(
                    heel.min(toe) <= 0.02,
                    "{name} foot {foot}: heel {heel:.3} m, toe {toe:.3} m above their lowest at landing {}",
                    s.landing
                );
            }
        }
        // The clip's phases hold the detected swings, and remaining swing time falls to 0 at landing.
        for (foot, swings) in baked.report.swings.iter().enumerate() {
            assert_eq!(baked.clip.phases.swings(foot).len(), swings.len());
            for s in swings {
                let mid = (s.lift_off + s.landing) * 0.5;
                assert!(
                    (baked.clip.phases.remaining_swing(foot, mid) - (s.landing - mid)).abs() < 1e-4
                );
            }
        }
        // The root's mean velocity: the walks travel about 1–1.5 m/s; and its motion over the
        // whole take is that velocity over its length.
        let speed = baked.clip.root_velocity.length();
        assert!(speed > 0.5, "{name}: root speed {speed}");
        let whole = baked.clip.root_motion(0.0, length);
        let mean = baked.clip.root_velocity * length;
        assert!(
            (whole.translation - glam_flat(mean)).length() < 0.05 * mean.length().max(1.0),
            "{name}: root motion {:?} against the mean velocity's {mean}",
            whole.translation
        );
    }
}

#[test]
fn bake_write_read_round_trips() {
    let dir = tempdir("roundtrip");
    let path = takes()
        .into_iter()
        .find(|p| p.to_string_lossy().contains("walk_normal"))
        .unwrap();
    let baked = bake_bvh(&path, &BakeOptions::default()).unwrap();
    let out = dir.join("walk.clip.json");
    write_clip(&baked.clip, &out, false).unwrap();
    assert_eq!(read_clip(&out).unwrap(), baked.clip);
    // An existing output is kept unless forced.
    assert!(matches!(
        write_clip(&baked.clip, &out, false),
        Err(BakeError::Exists { .. })
    ));
    write_clip(&baked.clip, &out, true).unwrap();
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("curve-bake-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn bad_input_names_the_file_and_keeps_earlier_outputs() {
    let dir = tempdir("bad");
    let good = takes()
        .into_iter()
        .find(|p| p.to_string_lossy().contains("walk_normal"))
        .unwrap();
    let text = std::fs::read_to_string(&good).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let existing = out.join("walk_normal_001.clip.json");
    std::fs::write(&existing, "previous output").unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "malformed.bvh",
            text.replacen("CHANNELS 6", "CHANNELS six", 1),
            "is not a channel count",
        ),
        (
            "nan.bvh",
            text.replacen(
                "Frame Time:\t0.0333333\n0 ",
                "Frame Time:\t0.0333333\nNaN ",
                1,
            ),
            "not finite",
        ),
        (
            "empty.bvh",
            text.replacen("Frames:\t195", "Frames:\t0", 1),
            "zero-length",
        ),
        ("nojoint.bvh", text.replace("Foot_L", "Paw_L"), "left ankle"),
        ("truncated.bvh", text[..text.len() / 2].to_string(), "frame"),
    ];
    for (file, body, want) in cases {
        let p = dir.join(file);
        std::fs::write(&p, body).unwrap();
        let err = bake_bvh(&p, &BakeOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(file),
            "{file}: error does not name the file: {err}"
        );
        assert!(err.contains(want), "{file}: expected `{want}` in: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(&existing).unwrap(),
        "previous output"
    );
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        1,
        "no partial outputs"
    );
}

/// `v` on the ground plane.
fn glam_flat(v: predict_core::glam::Vec3) -> predict_core::glam::Vec3 {
    predict_core::glam::Vec3::new(v.x, 0.0, v.z)
}
