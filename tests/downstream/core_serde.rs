//! predict-core with `features = ["serde"]`: clips and configuration from JSON.

mod common;

use predict_core::clip::Clip;
use predict_core::config::PredictConfig;

fn main() {
    let clip = common::walk_clip();
    let json = serde_json::to_string(&clip).expect("a clip serialises");
    let back: Clip = serde_json::from_str(&json).expect("and reads back");
    assert_eq!(back, clip);

    // A clip whose phases name fewer feet than its curves is refused when it is read.
    let mut bad: serde_json::Value = serde_json::from_str(&json).unwrap();
    let feet = bad["feet"].as_array().unwrap().clone();
    bad["feet"] = serde_json::Value::Array([feet.clone(), feet].concat());
    let err = serde_json::from_value::<Clip>(bad).expect_err("a clip with 4 curves, 2 phases");
    assert!(err.to_string().contains("feet"), "{err}");

    let config: PredictConfig =
        serde_json::from_str(r#"{ "vertical_trace_height": 0.5 }"#).expect("a partial config");
    assert_eq!(config.vertical_trace_height, 0.5);

    let path = std::env::args().nth(1).expect("usage: core-serde CLIP.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let baked: Clip = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    let (landings, pelvis) = common::walk(&baked, &common::step_terrain(), 3.0);
    assert!(landings.len() >= 4, "{path}: {} landings", landings.len());
    println!(
        "core-serde: {} landings of {path} (pelvis offset up to {pelvis:.3} m)",
        landings.len()
    );
}
