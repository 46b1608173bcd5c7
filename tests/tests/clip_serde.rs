//! Clip data survives a serde round trip, and invalid data is refused on the way in.

use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, ClipError, Direction, FootCurves, Gait};
use predict_core::config::PredictConfig;
use predict_core::curve::{Key, Vec3Curve};
use predict_core::glam::Vec3;
use predict_core::phase::{FootSwing, PhaseCurves, SyncMarker};

fn clip() -> Clip {
    let curve = |x: f32| {
        Vec3Curve::new(vec![
            Key::linear(0.0, Vec3::new(x, 0.1, 0.2)),
            Key::cubic(0.4, Vec3::new(x, 0.2, 0.0), Vec3::Y, Vec3::NEG_Y),
            Key::constant(0.8, Vec3::new(x, 0.1, 0.2)),
        ])
        .unwrap()
    };
    Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: "Walk_F".into(),
        gait: Gait::Walk,
        direction: Direction::F,
        phases: PhaseCurves::biped(0.8, FootSwing::new(0.1, 0.4), FootSwing::new(0.5, 0.4))
            .unwrap(),
        feet: vec![
            FootCurves {
                ankle_root_space: curve(0.1),
                toe_root_space: curve(0.12),
            },
            FootCurves {
                ankle_root_space: curve(-0.1),
                toe_root_space: curve(-0.12),
            },
        ],
        sync_markers: vec![
            SyncMarker { foot: 0, time: 0.3 },
            SyncMarker { foot: 1, time: 0.7 },
        ],
        root_velocity: Vec3::new(0.0, 0.0, 1.4),
        root_motion: predict_core::clip::RootMotion::constant(Vec3::new(0.0, 0.0, 1.4), 0.8, 0.9),
    }
}

#[test]
fn clip_serde_round_trip() {
    let c = clip();
    c.validate().unwrap();
    let json = serde_json::to_string_pretty(&c).unwrap();
    let back: Clip = serde_json::from_str(&json).unwrap();
    assert_eq!(back, c);
    assert_eq!(back.ankle_root_space(0, 0.4), Vec3::new(0.1, 0.2, 0.0));
}

#[test]
fn clip_deserialize_refuses_invalid_curves_and_phases() {
    let json = serde_json::to_string(&clip()).unwrap();
    // Unsorted curve keys are refused by the curve's own validation.
    let unsorted = json.replacen("\"time\":0.4", "\"time\":0.9", 1);
    let err = serde_json::from_str::<Clip>(&unsorted)
        .unwrap_err()
        .to_string();
    assert!(err.contains("curve key 2"), "{err}");
    // A swing longer than the clip is refused by the phase validation.
    let long = json.replacen("\"duration\":0.4", "\"duration\":0.9", 1);
    let err = serde_json::from_str::<Clip>(&long).unwrap_err().to_string();
    assert!(err.contains("foot 0 swing 0"), "{err}");
}

#[test]
fn clip_validate_names_the_problem() {
    let mut c = clip();
    c.schema_version = 99;
    assert_eq!(c.validate(), Err(ClipError::SchemaVersion { found: 99 }));
    let mut c = clip();
    c.feet.pop();
    assert_eq!(
        c.validate(),
        Err(ClipError::FootCount {
            phases: 2,
            curves: 1
        })
    );
    let mut c = clip();
    c.sync_markers.push(SyncMarker { foot: 3, time: 0.1 });
    assert_eq!(c.validate(), Err(ClipError::BadMarker { marker: 2 }));
    let mut c = clip();
    c.root_velocity = Vec3::NAN;
    assert_eq!(c.validate(), Err(ClipError::NonFiniteRootVelocity));
}

#[test]
fn config_serde_defaults_missing_fields_and_refuses_unknown() {
    let c: PredictConfig = serde_json::from_str(r#"{"vertical_trace_height": 0.3}"#).unwrap();
    assert_eq!(c.vertical_trace_height, 0.3);
    assert_eq!(
        c.foot_height_modify,
        PredictConfig::default().foot_height_modify
    );
    assert!(serde_json::from_str::<PredictConfig>(r#"{"vertical_trace_heigth": 0.3}"#).is_err());
    let json = serde_json::to_string(&PredictConfig::default()).unwrap();
    assert_eq!(
        serde_json::from_str::<PredictConfig>(&json).unwrap(),
        PredictConfig::default()
    );
}

/// A clip of the first schema (no root motion) is refused for its version, with what to do.
#[test]
fn a_clip_of_an_older_schema_is_refused_with_the_way_to_update_it() {
    let mut json: serde_json::Value = serde_json::to_value(clip()).unwrap();
    json["schema_version"] = 1.into();
    json.as_object_mut().unwrap().remove("root_motion");
    let err = serde_json::from_value::<Clip>(json)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("schema version 1") && err.contains("bake the clip again"),
        "{err}"
    );
    // This schema without its root motion is refused by name.
    let mut json: serde_json::Value = serde_json::to_value(clip()).unwrap();
    json.as_object_mut().unwrap().remove("root_motion");
    let err = serde_json::from_value::<Clip>(json)
        .unwrap_err()
        .to_string();
    assert!(err.contains("root_motion"), "{err}");
}

/// `Clip::root_motion` follows the clip's root: a looping clip through its seam, a take clamped
/// to its length; a translation off the ground is refused.
#[test]
fn a_clips_root_motion_wraps_when_it_loops() {
    let mut c = clip();
    c.validate().unwrap();
    // 0.8 s at 1.4 m/s a cycle: from 0.6 s to 0.2 s is 0.4 s on, through the seam.
    let d = c.root_motion(0.6, 0.2);
    assert!((d.translation.z - 0.56).abs() < 1e-5, "{d:?}");
    let d = c.root_motion(0.0, 2.0);
    assert!((d.translation.z - 2.8).abs() < 1e-4, "{d:?}");
    c.root_motion.translation = Vec3Curve::new(vec![
        Key::linear(0.0, Vec3::ZERO),
        Key::linear(0.8, Vec3::Y),
    ])
    .unwrap();
    assert_eq!(c.validate(), Err(ClipError::RootMotionOffGround));
}
