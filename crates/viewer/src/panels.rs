//! The egui panels, as plain functions of `&mut Ui` and the state they edit, so tests can drive
//! them without a window (egui_kittest).

use egui::{Color32, DragValue, Grid, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use predict_core::config::PredictConfig;
use predict_eval::metrics::Metrics;

use crate::live::{Live, PREDICTIVE, REACTIVE};

fn scalar(ui: &mut Ui, label: &str, value: &mut f32, speed: f32, unit: &str, hint: &str) -> bool {
    let name = ui.label(label).on_hover_text(hint).id;
    let changed = ui
        .add(
            DragValue::new(value)
                .speed(speed)
                .range(0.0..=f32::MAX)
                .suffix(unit),
        )
        .labelled_by(name)
        .changed();
    ui.end_row();
    changed
}

fn vector(ui: &mut Ui, label: &str, v: &mut predict_core::glam::Vec3, hint: &str) -> bool {
    let name = ui.label(label).on_hover_text(hint).id;
    let mut changed = false;
    ui.horizontal(|ui| {
        for (axis, c) in ["x", "y", "z"].iter().zip([&mut v.x, &mut v.y, &mut v.z]) {
            changed |= ui
                .add(DragValue::new(c).speed(0.002).prefix(*axis).suffix(" m"))
                .labelled_by(name)
                .changed();
        }
    });
    ui.end_row();
    changed
}

/// Every field of SPEC §6, with its unit; returns whether anything changed.
pub fn config_panel(ui: &mut Ui, config: &mut PredictConfig) -> bool {
    let mut changed = ui
        .checkbox(&mut config.is_apply_predict_ik, "is_apply_predict_ik")
        .on_hover_text("Apply prediction; off: reactive (ALS) foot IK alone")
        .changed();
    Grid::new("config")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            changed |= vector(
                ui,
                "foot_box_trace_half_size",
                &mut config.foot_box_trace_half_size,
                "Half extents of the foot box: x half its height, y half its length, z half its width",
            );
            changed |= scalar(
                ui,
                "vertical_trace_height",
                &mut config.vertical_trace_height,
                0.005,
                " m",
                "Reach of the landing sweep above and below the raw landing",
            );
            changed |= scalar(
                ui,
                "transition_height_threshold",
                &mut config.transition_height_threshold,
                0.005,
                " m",
                "Highest obstacle above the swing's ends that the foot steps over",
            );
            changed |= scalar(
                ui,
                "transition_sub_section_length",
                &mut config.transition_sub_section_length,
                0.002,
                " m",
                "Spacing of the transition sweeps along the swing",
            );
            changed |= scalar(
                ui,
                "foot_height_modify",
                &mut config.foot_height_modify,
                0.002,
                " m",
                "Ankle height above the sole",
            );
            changed |= vector(
                ui,
                "enable_trace_height",
                &mut config.enable_trace_height,
                "Start offset of the retry sweep when the landing sweep starts inside geometry",
            );
            changed |= scalar(
                ui,
                "max_trans_time",
                &mut config.max_trans_time,
                0.01,
                " s",
                "Walk↔run transition time",
            );
            changed |= scalar(
                ui,
                "min_pelvis_scale",
                &mut config.min_pelvis_scale,
                0.01,
                "",
                "Pelvis offset scale at a full height difference, running",
            );
            changed |= scalar(
                ui,
                "max_pelvis_scale",
                &mut config.max_pelvis_scale,
                0.01,
                "",
                "Pelvis offset scale at a full height difference, walking",
            );
            changed |= scalar(
                ui,
                "feet_interp_speed",
                &mut config.feet_interp_speed,
                0.1,
                " 1/s",
                "Prediction↔reactive blend speed when running on slopes",
            );
            changed |= scalar(
                ui,
                "transition_interp_speed",
                &mut config.transition_interp_speed,
                0.1,
                " 1/s",
                "Walk↔run blend speed",
            );
            changed |= scalar(
                ui,
                "idle_move_interp_speed",
                &mut config.idle_move_interp_speed,
                0.1,
                " 1/s",
                "Idle↔moving blend speed",
            );
        });
    if ui.button("Defaults").clicked() {
        *config = PredictConfig::default();
        changed = true;
    }
    if let Err(e) = config.validate() {
        ui.colored_label(Color32::from_rgb(220, 60, 60), format!("invalid: {e}"));
    }
    changed
}

fn metric_rows(ui: &mut Ui, m: Option<&Metrics>) {
    let f = |v: Option<f64>| v.map_or_else(|| "–".to_owned(), |x| format!("{x:.2}"));
    let Some(m) = m else {
        ui.label("–");
        return;
    };
    ui.label(format!("{:.1}", m.penetration_max_mm));
    ui.label(format!("{}", m.swing_collision_frames));
    ui.label(format!("{:.1}", m.pelvis_jerk_rms));
    ui.label(f(m.landing_error_cm_p95));
    ui.label(format!("{}", m.over_reach_frames));
}

/// The evaluator's metrics for the run so far, both modes.
pub fn metrics_panel(ui: &mut Ui, live: &Live) {
    Grid::new("metrics")
        .num_columns(6)
        .striped(true)
        .show(ui, |ui| {
            for h in [
                "mode",
                "pen. max mm",
                "swing coll. frames",
                "pelvis jerk m/s³",
                "landing p95 cm",
                "over-reach",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for (side, name) in [(PREDICTIVE, "predictive"), (REACTIVE, "reactive")] {
                ui.label(name);
                metric_rows(ui, live.history(side).metrics.as_ref());
                ui.end_row();
            }
        });
}

/// Timeline plots of the last seconds: remaining swing time per foot (the phase curves), sole
/// heights and pelvis height, predictive and reactive.
pub fn timeline(ui: &mut Ui, live: &Live, window_s: f32) {
    let foot = f64::from(live.config.foot_height_modify);
    let now = live.time();
    let from = now - window_s;
    let series =
        |side: usize, f: &dyn Fn(&predict_eval::sim::Frame) -> f64| -> PlotPoints<'static> {
            live.history(side)
                .frames
                .iter()
                .filter(|fr| fr.time >= from)
                .map(|fr| [f64::from(fr.time), f(fr)])
                .collect()
        };
    let colors = [
        [
            Color32::from_rgb(40, 90, 220),
            Color32::from_rgb(30, 170, 90),
        ],
        [
            Color32::from_rgb(230, 120, 30),
            Color32::from_rgb(200, 50, 160),
        ],
    ];
    let half = (ui.available_width() - 8.0) / 2.0;
    ui.horizontal(|ui| {
        ui.vertical(|ui| {
            ui.set_width(half);
            Plot::new("soles")
                .height(150.0)
                .legend(Legend::default())
                .x_axis_label("time s")
                .y_axis_label("height m")
                .show(ui, |p| {
                    for side in [PREDICTIVE, REACTIVE] {
                        let mode = if side == PREDICTIVE {
                            "pred."
                        } else {
                            "react."
                        };
                        for (i, name) in ["left sole", "right sole"].iter().enumerate() {
                            p.line(
                                Line::new(
                                    format!("{mode} {name}"),
                                    series(side, &|fr| f64::from(fr.feet[i].ankle.y) - foot),
                                )
                                .color(colors[side][i]),
                            );
                        }
                        p.line(
                            Line::new(
                                format!("{mode} pelvis − 0.8 m"),
                                series(side, &|fr| f64::from(fr.pelvis) - 0.8),
                            )
                            .color(colors[side][0].gamma_multiply(0.6))
                            .width(2.0),
                        );
                    }
                });
        });
        ui.vertical(|ui| {
            ui.set_width(half);
            let phases: Vec<PlotPoints<'static>> = (0..2)
                .map(|i| {
                    live.phases()
                        .iter()
                        .filter(|(t, _)| *t >= from)
                        .map(|(t, r)| [f64::from(*t), f64::from(r[i])])
                        .collect()
                })
                .collect();
            Plot::new("phases")
                .height(150.0)
                .legend(Legend::default())
                .x_axis_label("time s")
                .y_axis_label("remaining swing s")
                .show(ui, |p| {
                    for (i, (points, name)) in phases
                        .into_iter()
                        .zip(["left foot", "right foot"])
                        .enumerate()
                    {
                        p.line(Line::new(name, points).color(colors[0][i]));
                    }
                });
        });
    });
}
