//! The `predict-eval` command line: any glTF terrain by flag, the JSON document, bad input.

use std::path::Path;

#[test]
fn terrain_flag_and_json_document() {
    let exe = env!("CARGO_BIN_EXE_predict-eval");
    let terrain =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/terrain/box_20cm_at_337cm.glb");
    let out = std::env::temp_dir().join(format!("predict-eval-cli-{}.json", std::process::id()));
    let run = std::process::Command::new(exe)
        .args(["--fps", "60", "--terrain"])
        .arg(&terrain)
        .arg("--json")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2, "one terrain, one rate, two modes");
    for key in [
        "scenario",
        "character",
        "mode",
        "fps",
        "frames",
        "penetration_max_mm",
        "penetration_frames_over_5mm_pct",
        "swing_collision_frames",
        "min_swing_clearance_cm",
        "stance_float_max_mm",
        "skating_ratio",
        "pelvis_jerk_rms",
        "landing_error_cm_p95",
        "reaction_lead_ms",
        "over_reach_frames",
    ] {
        assert!(runs[0].get(key).is_some(), "missing {key}");
    }
    assert_eq!(runs[0]["mode"], "reactive");
    assert_eq!(runs[1]["mode"], "predictive");
    assert_eq!(runs[1]["scenario"], "box_20cm_at_337cm.glb");
    assert!(runs[0]["swing_collision_frames"].as_u64().unwrap() > 0);
    assert_eq!(runs[1]["swing_collision_frames"].as_u64().unwrap(), 0);
    let _ = std::fs::remove_file(&out);
}

#[test]
fn bad_flags_and_files_fail_with_a_message() {
    let exe = env!("CARGO_BIN_EXE_predict-eval");
    let bad = std::process::Command::new(exe)
        .args(["--fps", "sixty"])
        .output()
        .unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("sixty"));
    let missing = std::process::Command::new(exe)
        .args(["--terrain", "/nonexistent/ground.glb"])
        .output()
        .unwrap();
    assert!(
        !missing.status.success()
            && String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/ground.glb")
    );
    let help = std::process::Command::new(exe)
        .arg("--help")
        .output()
        .unwrap();
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("--terrain"));
}

#[test]
fn plot_flag_writes_png_files() {
    let exe = env!("CARGO_BIN_EXE_predict-eval");
    let dir = std::env::temp_dir().join(format!("predict-eval-plots-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = std::process::Command::new(exe)
        .args(["--fps", "30", "--scenario", "box_10cm_at_300cm", "--plot"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let png = std::fs::read(dir.join("box_10cm_at_300cm_30hz.png")).unwrap();
    assert_eq!(&png[..8], &[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]);
    let _ = std::fs::remove_dir_all(&dir);
}
