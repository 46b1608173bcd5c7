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
    assert!(String::from_utf8_lossy(&inspect.stdout).contains("left foot: 5 swings"));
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
