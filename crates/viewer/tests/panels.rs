//! The configuration panel driven through egui_kittest (AccessKit), without a window or GPU.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use predict_core::config::PredictConfig;
use viewer::panels::config_panel;

#[test]
fn clicking_the_checkbox_turns_prediction_off_and_on() {
    let mut harness = Harness::new_ui_state(
        |ui, config: &mut PredictConfig| {
            config_panel(ui, config);
        },
        PredictConfig::default(),
    );
    assert!(harness.state().is_apply_predict_ik);
    harness.get_by_label("is_apply_predict_ik").click();
    harness.run();
    assert!(!harness.state().is_apply_predict_ik);
    harness.get_by_label("is_apply_predict_ik").click();
    harness.run();
    assert!(harness.state().is_apply_predict_ik);
}

#[test]
fn defaults_button_restores_every_field() {
    let edited = PredictConfig {
        vertical_trace_height: 0.3,
        foot_height_modify: 0.2,
        is_apply_predict_ik: false,
        ..PredictConfig::default()
    };
    let mut harness = Harness::new_ui_state(
        |ui, config: &mut PredictConfig| {
            config_panel(ui, config);
        },
        edited,
    );
    assert_eq!(*harness.state(), edited);
    harness.get_by_label("Defaults").click();
    harness.run();
    assert_eq!(*harness.state(), PredictConfig::default());
}

#[test]
fn an_invalid_value_is_reported_in_the_panel() {
    let bad = PredictConfig {
        transition_sub_section_length: 0.0,
        ..PredictConfig::default()
    };
    let harness = Harness::new_ui_state(
        |ui, config: &mut PredictConfig| {
            config_panel(ui, config);
        },
        bad,
    );
    let shown = harness.query_by_label_contains("invalid");
    assert!(shown.is_some(), "no error shown for {bad:?}");
}

#[test]
fn setting_a_field_through_accesskit_sets_it_alone() {
    let mut harness = Harness::new_ui_state(
        |ui, config: &mut PredictConfig| {
            config_panel(ui, config);
        },
        PredictConfig::default(),
    );
    harness
        .get_by_label("vertical_trace_height")
        .set_value_accesskit(0.35);
    harness.run();
    assert_eq!(harness.state().vertical_trace_height, 0.35);
    assert_eq!(
        harness.state().foot_height_modify,
        PredictConfig::default().foot_height_modify
    );
}
