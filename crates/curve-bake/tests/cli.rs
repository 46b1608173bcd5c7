//! The command line on the real Bandai walk in `../shared/assets/mocap-bandai/`.

use std::path::{Path, PathBuf};

fn walk() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/assets/mocap-bandai/walk_normal_001.bvh");
    assert!(
        p.is_file(),
        "the shared motion capture is missing: {} (see ../shared/assets/README.md)",
        p.display()
    );
    p
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("curve-bake-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn cli_bake_and_inspect() {
    let exe = env!("CARGO_BIN_EXE_curve-bake");
    let dir = tempdir("cli");
    let walk = walk();
    let help = std::process::Command::new(exe)
        .arg("--help")
        .output()
        .unwrap();
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("USAGE"));
    let inspect = std::process::Command::new(exe)
        .arg("inspect")
        .arg(&walk)
        .output()
        .unwrap();
    assert!(inspect.status.success());
    assert!(String::from_utf8_lossy(&inspect.stdout).contains("left foot: 7 swings"));
    let bake = std::process::Command::new(exe)
        .args(["bake", "--out"])
        .arg(&dir)
        .arg(&walk)
        .output()
        .unwrap();
    assert!(
        bake.status.success(),
        "{}",
        String::from_utf8_lossy(&bake.stderr)
    );
    assert!(dir.join("walk_normal_001.clip.json").is_file());
    let again = std::process::Command::new(exe)
        .args(["bake", "--out"])
        .arg(&dir)
        .arg(&walk)
        .output()
        .unwrap();
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("already exists"));
    let missing = std::process::Command::new(exe)
        .args(["inspect", "/nonexistent/take.bvh"])
        .output()
        .unwrap();
    assert!(
        !missing.status.success()
            && String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/take.bvh")
    );
}

#[test]
fn cli_layout_and_bind() {
    let exe = env!("CARGO_BIN_EXE_curve-bake");
    let root = tempdir("layout");
    let clips = root.join("Male_01/Animation/EA_GU/Run");
    std::fs::create_dir_all(&clips).unwrap();
    let body = std::fs::read(walk()).unwrap();
    let mut files = Vec::new();
    for d in ["F", "B", "L", "R", "LB", "RB"] {
        let f = clips.join(format!("Run_{d}.bvh"));
        std::fs::write(&f, &body).unwrap();
        files.push(f);
    }
    let bake = std::process::Command::new(exe)
        .args(["bake", "--layout"])
        .args(&files)
        .output()
        .unwrap();
    assert!(
        bake.status.success(),
        "{}",
        String::from_utf8_lossy(&bake.stderr)
    );
    let curves = root.join("Male_01/Animation/EA_GU/Male_01_EA_GU_RunCurves");
    for d in ["F", "B", "LF", "RF", "LB", "RB"] {
        assert!(curves.join(format!("Run_{d}")).is_dir(), "missing Run_{d}");
    }
    assert!(curves.join("Run_LF/Run_L.clip.json").is_file());
    // Bind it as the normal state's run, keeping what the character file already holds.
    let characters = root.join("characters");
    std::fs::create_dir_all(&characters).unwrap();
    std::fs::write(
        characters.join("male.json"),
        r#"{"name": "Male_01", "states": {"guard_rifle": {"walk": {"F": "x"}}}}"#,
    )
    .unwrap();
    let map = root.join("map.json");
    std::fs::write(&map, r#"{"Male_01": "characters/male.json"}"#).unwrap();
    let bind = std::process::Command::new(exe)
        .args(["bind", "--map"])
        .arg(&map)
        .args([
            "--character",
            "Male_01",
            "--state",
            "normal",
            "--gait",
            "run",
            "--curves",
        ])
        .arg(&curves)
        .output()
        .unwrap();
    assert!(
        bind.status.success(),
        "{}",
        String::from_utf8_lossy(&bind.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(characters.join("male.json")).unwrap())
            .unwrap();
    assert_eq!(doc["name"], "Male_01");
    assert_eq!(doc["states"]["guard_rifle"]["walk"]["F"], "x");
    let run = doc["states"]["normal"]["run"].as_object().unwrap();
    assert_eq!(run.len(), 6);
    assert!(run["LF"].as_str().unwrap().ends_with("Run_LF"));
    // An unknown character names the map and lists what it has; a missing direction is named.
    let unknown = std::process::Command::new(exe)
        .args(["bind", "--map"])
        .arg(&map)
        .args([
            "--character",
            "Female_02",
            "--state",
            "normal",
            "--gait",
            "run",
            "--curves",
        ])
        .arg(&curves)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&unknown.stderr);
    assert!(
        !unknown.status.success() && err.contains("Female_02") && err.contains("Male_01"),
        "{err}"
    );
    std::fs::remove_dir_all(curves.join("Run_RB")).unwrap();
    let missing = std::process::Command::new(exe)
        .args(["bind", "--map"])
        .arg(&map)
        .args([
            "--character",
            "Male_01",
            "--state",
            "normal",
            "--gait",
            "run",
            "--curves",
        ])
        .arg(&curves)
        .output()
        .unwrap();
    assert!(!missing.status.success() && String::from_utf8_lossy(&missing.stderr).contains("RB"));
}

#[test]
fn cli_bakes_every_gait_of_a_gltf_and_reports_the_rest() {
    let exe = env!("CARGO_BIN_EXE_curve-bake");
    let dir = tempdir("gltf");
    let fox =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets/characters/Fox.glb");
    let out = std::process::Command::new(exe)
        .args(["bake", "--unit", "0.01", "--out"])
        .arg(&dir)
        .arg(&fox)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("skipped animation Survey"), "{err}");
    for clip in ["Walk", "Run"] {
        let path = dir.join(format!("{clip}.clip.json"));
        let baked = curve_bake::read_clip(&path).unwrap();
        assert_eq!(baked.feet.len(), 4);
    }
    let out = std::process::Command::new(exe)
        .args(["inspect", "--unit", "0.01", "--clip", "Walk"])
        .arg(&fox)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("clip Walk") && text.contains("(loop)") && text.contains("front right foot"),
        "{text}"
    );
    // The compact binary format, read back the same.
    let bin = tempdir("gltf-bin");
    let out = std::process::Command::new(exe)
        .args([
            "bake", "--unit", "0.01", "--binary", "--clip", "Walk", "--out",
        ])
        .arg(&bin)
        .arg(&fox)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        curve_bake::read_clip(&bin.join("Walk.clip.bin")).unwrap(),
        curve_bake::read_clip(&dir.join("Walk.clip.json")).unwrap()
    );
    // An animation that is not there: exit 1, the message lists what is.
    let out = std::process::Command::new(exe)
        .args(["inspect", "--clip", "Trot"])
        .arg(&fox)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("Trot") && err.contains("Survey, Walk, Run"),
        "{err}"
    );
}

#[test]
fn a_failed_gltf_bake_leaves_earlier_outputs_byte_identical() {
    let exe = env!("CARGO_BIN_EXE_curve-bake");
    let dir = tempdir("gltf-intact");
    let cesium = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/assets/characters/CesiumMan.glb");
    let ok = std::process::Command::new(exe)
        .args(["bake", "--out"])
        .arg(&dir)
        .arg(&cesium)
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let snapshot = |d: &Path| {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| {
                let p = e.unwrap().path();
                (p.display().to_string(), std::fs::read(&p).unwrap())
            })
            .collect();
        v.sort();
        v
    };
    let before = snapshot(&dir);
    assert_eq!(before.len(), 1);
    let junk = dir.parent().unwrap().join("junk-character.glb");
    std::fs::write(&junk, b"glTF\x02\x00\x00\x00garbage").unwrap();
    let bad_map = dir.parent().unwrap().join("bad-bones.json");
    std::fs::write(&bad_map, r#"{"pelvis": "Nope", "feet": []}"#).unwrap();
    for args in [
        vec![
            "bake".to_string(),
            "--force".into(),
            junk.display().to_string(),
        ],
        vec![
            "bake".into(),
            "--force".into(),
            "--clip".into(),
            "Dance".into(),
            cesium.display().to_string(),
        ],
        vec![
            "bake".into(),
            "--force".into(),
            "--bones".into(),
            bad_map.display().to_string(),
            cesium.display().to_string(),
        ],
    ] {
        let out = std::process::Command::new(exe)
            .args(&args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(!String::from_utf8_lossy(&out.stderr).is_empty());
        assert_eq!(snapshot(&dir), before, "{args:?} touched the output folder");
    }
}
