//! The `viewer` binary: options, errors, and a headless render to PNG.

use std::process::Command;

fn viewer() -> Command {
    Command::new(env!("CARGO_BIN_EXE_viewer"))
}

#[test]
fn help_lists_the_options() {
    let out = viewer().arg("--help").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for flag in [
        "--headless",
        "--screenshot",
        "--terrain",
        "--character",
        "--scenario",
        "--mode",
        "--unit",
    ] {
        assert!(text.contains(flag), "{flag} missing from --help");
    }
}

#[test]
fn unknown_options_and_bad_values_exit_2() {
    let out = viewer().arg("--fly").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--fly"));
    let out = viewer().args(["--mode", "telepathic"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("telepathic"));
    let out = viewer().args(["--unit", "-1"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--unit"));
}

#[test]
fn a_bad_terrain_fails_the_headless_run_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("viewer-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("broken.glb");
    std::fs::write(&bad, b"glTF but not really").unwrap();
    let shot = dir.join("never.png");
    let out = viewer()
        .args(["--headless", "--frames", "2", "--terrain"])
        .arg(&bad)
        .arg("--screenshot")
        .arg(&shot)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("broken.glb"));
    assert!(!shot.exists());
}

#[test]
fn headless_writes_a_png_and_frame_times() {
    let dir = std::env::temp_dir().join(format!("viewer-shot-{}", std::process::id()));
    let shot = dir.join("bumps.png");
    let out = viewer()
        .args([
            "--headless",
            "--frames",
            "30",
            "--width",
            "320",
            "--height",
            "180",
            "--mode",
            "both",
            "--scenario",
            "bumps_5cm_60cm_seed2",
            "--screenshot",
        ])
        .arg(&shot)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("30 frames") && text.contains("median"),
        "{text}"
    );
    let (w, h, rgba) = viewer::headless::read_png(&shot).unwrap();
    assert_eq!((w, h, rgba.len()), (320, 180, 320 * 180 * 4));
}
