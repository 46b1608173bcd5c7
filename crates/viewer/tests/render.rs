//! The headless render of two fixed scenes against committed reference PNGs.
//!
//! lavapipe's output is byte-stable for the same Mesa build, so the tolerance is small: it
//! absorbs a different LLVM vectorisation of the rasteriser, not a changed scene. After an
//! intended change, regenerate the references with `VIEWER_BLESS=1 cargo test -p viewer --test
//! render` and look at them before committing.

use std::path::PathBuf;

use predict_core::config::PredictConfig;
use viewer::camera::Orbit;
use viewer::draw::Layers;
use viewer::headless::{self, difference, read_png, write_png};
use viewer::live::{Body, Live, LoadedScene};
use viewer::render::Gpu;

const SIZE: (u32, u32) = (640, 360);

fn reference(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(format!("{name}.png"))
}

fn check(name: &str, scenario: &str, predictive: bool, frames: u32) {
    let gpu = Gpu::new().expect("a Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let scene = LoadedScene::scenario(scenario).unwrap();
    let body = Body::generated();
    let config = PredictConfig {
        is_apply_predict_ik: predictive,
        ..PredictConfig::default()
    };
    let mut live = Live::new(scene, body, config, 60);
    let shot = headless::render(
        &gpu,
        &mut live,
        frames,
        SIZE,
        Layers::default(),
        Orbit::default(),
    )
    .unwrap();
    assert_eq!((shot.width, shot.height), SIZE);
    assert_eq!(shot.frame_ms.len(), frames as usize);
    let path = reference(name);
    if std::env::var_os("VIEWER_BLESS").is_some() {
        write_png(&path, shot.width, shot.height, &shot.rgba).unwrap();
        return;
    }
    let (w, h, expected) = read_png(&path).unwrap();
    assert_eq!((w, h), SIZE, "{}", path.display());
    let (mean, off) = difference(&shot.rgba, &expected, 24);
    if mean > 0.25 || off > 0.001 {
        let failed = std::env::temp_dir().join(format!("{name}.actual.png"));
        write_png(&failed, shot.width, shot.height, &shot.rgba).unwrap();
        panic!(
            "{name}: mean channel difference {mean:.3}, {:.3} % of pixels off by more than 24 \
             (rendered image: {})",
            off * 100.0,
            failed.display()
        );
    }
}

#[test]
fn predictive_on_stairs_matches_reference() {
    check("stairs_up_15cm_predictive", "stairs_up_15cm", true, 150);
}

#[test]
fn reactive_on_bumps_matches_reference() {
    check(
        "bumps_5cm_60cm_seed2_reactive",
        "bumps_5cm_60cm_seed2",
        false,
        150,
    );
}

#[test]
fn the_image_shows_the_scene() {
    // The reference test alone would pass an empty image blessed by mistake: the character and
    // the debug drawing must change pixels against the bare terrain.
    let gpu = Gpu::new().unwrap();
    let make = |layers: Layers| {
        let scene = LoadedScene::scenario("stairs_up_15cm").unwrap();
        let body = Body::generated();
        let mut live = Live::new(scene, body, PredictConfig::default(), 60);
        headless::render(&gpu, &mut live, 60, SIZE, layers, Orbit::default()).unwrap()
    };
    let full = make(Layers::default());
    let bare = make(Layers {
        both: false,
        debug: false,
        mesh: false,
    });
    let (_, off) = difference(&full.rgba, &bare.rgba, 24);
    assert!(
        off > 0.001,
        "debug drawing changed only {off} of the pixels"
    );
    // Not one flat colour: terrain, sky and character.
    let first = &full.rgba[..4];
    let distinct = full.rgba.chunks_exact(4).filter(|p| *p != first).count();
    assert!(distinct > full.rgba.len() / 16, "{distinct}");
}
