//! The predictor's configuration (SPEC §6, the seed's "Predict Foot IK Config").
//!
//! Units are metres, seconds and 1/s. Where ALS uses centimetres the defaults here are converted.
//!
//! ```
//! use predict_core::config::PredictConfig;
//!
//! let config = PredictConfig::default().with_vertical_trace_height(0.4);
//! assert!(config.validate().is_ok());
//! let bad = PredictConfig::default().with_vertical_trace_height(f32::NAN);
//! assert_eq!(bad.validate().unwrap_err().field, "vertical_trace_height");
//! ```

use core::fmt;

use glam::Vec3;

/// Every tunable of the predictor and its blending with reactive IK.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct PredictConfig {
    /// Half extents of the box that wraps the foot, metres, in the seed's order: `x` half the
    /// height (the sole-to-ankle height is `2·x`), `y` half the length (heel to toe, along the
    /// foot's forward), `z` half the width. Default `(0.05, 0.13, 0.06)`.
    pub foot_box_trace_half_size: Vec3,
    /// Reach of the landing sweep above and below the raw landing point, metres; a larger height
    /// difference between the raw and the actual landing rejects the prediction. Default 0.7.
    pub vertical_trace_height: f32,
    /// Highest transition point above the swing's endpoints that the foot can step over, metres.
    /// Default 0.45.
    pub transition_height_threshold: f32,
    /// Length of each section of the transition sweeps along the swing path, metres (the seed's
    /// integer centimetres, converted). Default 0.1.
    pub transition_sub_section_length: f32,
    /// Ankle height above the sole, metres: the predicted ankle target is the landing hit plus
    /// this along up. Default 0.1.
    pub foot_height_modify: f32,
    /// Offset of the high start point used when a sweep starts inside geometry, metres, world
    /// space. Default `(0, 2, 0)`.
    pub enable_trace_height: Vec3,
    /// Walk↔run transition time, seconds: how long reactive foot IK takes over at a gait
    /// switch that a swing in flight could not be planned again for (too near its landing; a
    /// swing with time left is re-planned instead, SPEC §5's jump avoided). Default 0.3.
    pub max_trans_time: f32,
    /// Pelvis offset scale at a full `vertical_trace_height` difference when running. Default 0.6.
    pub min_pelvis_scale: f32,
    /// Pelvis offset scale at a full `vertical_trace_height` difference when walking. Default 1.0.
    pub max_pelvis_scale: f32,
    /// Prediction↔reactive blend speed when running on slopes, 1/s. Default 10.
    pub feet_interp_speed: f32,
    /// Walk↔run transition blend speed, 1/s. Default 8.
    pub transition_interp_speed: f32,
    /// Idle↔moving blend speed, 1/s. Default 5.
    pub idle_move_interp_speed: f32,
    /// Whether prediction is applied; `false` uses reactive foot IK alone. Default `true`.
    pub is_apply_predict_ik: bool,
}

impl Default for PredictConfig {
    fn default() -> Self {
        Self {
            foot_box_trace_half_size: Vec3::new(0.05, 0.13, 0.06),
            vertical_trace_height: 0.7,
            transition_height_threshold: 0.45,
            transition_sub_section_length: 0.1,
            foot_height_modify: 0.1,
            enable_trace_height: Vec3::new(0.0, 2.0, 0.0),
            max_trans_time: 0.3,
            min_pelvis_scale: 0.6,
            max_pelvis_scale: 1.0,
            feet_interp_speed: 10.0,
            transition_interp_speed: 8.0,
            idle_move_interp_speed: 5.0,
            is_apply_predict_ik: true,
        }
    }
}

/// What is wrong with a configuration field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ConfigProblem {
    /// NaN or infinite.
    NotFinite,
    /// Negative where a size or speed is meant.
    Negative,
    /// Zero where only a positive value makes sense.
    NotPositive,
    /// `min_pelvis_scale` is above `max_pelvis_scale`.
    MinAboveMax,
    /// A length longer than [`MAX_COORDINATE`](crate::MAX_COORDINATE).
    TooLarge,
}

/// A refused configuration: the field's name, as in [`PredictConfig`], and the problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// Name of the offending field (`"vertical_trace_height"`, …).
    pub field: &'static str,
    /// What is wrong with it.
    pub problem: ConfigProblem,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.problem {
            ConfigProblem::NotFinite => "is NaN or infinite",
            ConfigProblem::Negative => "is negative",
            ConfigProblem::NotPositive => "must be positive",
            ConfigProblem::MinAboveMax => "is above max_pelvis_scale",
            ConfigProblem::TooLarge => "is longer than MAX_COORDINATE (1,000 km)",
        };
        write!(f, "predict config field `{}` {what}", self.field)
    }
}

impl core::error::Error for ConfigError {}

fn check(field: &'static str, v: f32, positive: bool) -> Result<(), ConfigError> {
    let problem = if !v.is_finite() {
        ConfigProblem::NotFinite
    } else if v < 0.0 {
        ConfigProblem::Negative
    } else if positive && v == 0.0 {
        ConfigProblem::NotPositive
    } else {
        return Ok(());
    };
    Err(ConfigError { field, problem })
}

/// As [`check`], for a length, which may be no longer than [`MAX_COORDINATE`](crate::MAX_COORDINATE).
fn length(field: &'static str, v: f32, positive: bool) -> Result<(), ConfigError> {
    check(field, v, positive)?;
    if v > crate::MAX_COORDINATE {
        return Err(ConfigError {
            field,
            problem: ConfigProblem::TooLarge,
        });
    }
    Ok(())
}

macro_rules! with {
    ($($(#[$doc:meta])* $name:ident: $field:ident: $ty:ty;)*) => {
        impl PredictConfig {
            $(
                $(#[$doc])*
                #[must_use]
                pub fn $name(mut self, $field: $ty) -> Self {
                    self.$field = $field;
                    self
                }
            )*
        }
    };
}

with! {
    /// Sets [`foot_box_trace_half_size`](Self::foot_box_trace_half_size).
    with_foot_box_trace_half_size: foot_box_trace_half_size: Vec3;
    /// Sets [`vertical_trace_height`](Self::vertical_trace_height).
    with_vertical_trace_height: vertical_trace_height: f32;
    /// Sets [`transition_height_threshold`](Self::transition_height_threshold).
    with_transition_height_threshold: transition_height_threshold: f32;
    /// Sets [`transition_sub_section_length`](Self::transition_sub_section_length).
    with_transition_sub_section_length: transition_sub_section_length: f32;
    /// Sets [`foot_height_modify`](Self::foot_height_modify).
    with_foot_height_modify: foot_height_modify: f32;
    /// Sets [`enable_trace_height`](Self::enable_trace_height).
    with_enable_trace_height: enable_trace_height: Vec3;
    /// Sets [`max_trans_time`](Self::max_trans_time).
    with_max_trans_time: max_trans_time: f32;
    /// Sets [`min_pelvis_scale`](Self::min_pelvis_scale).
    with_min_pelvis_scale: min_pelvis_scale: f32;
    /// Sets [`max_pelvis_scale`](Self::max_pelvis_scale).
    with_max_pelvis_scale: max_pelvis_scale: f32;
    /// Sets [`feet_interp_speed`](Self::feet_interp_speed).
    with_feet_interp_speed: feet_interp_speed: f32;
    /// Sets [`transition_interp_speed`](Self::transition_interp_speed).
    with_transition_interp_speed: transition_interp_speed: f32;
    /// Sets [`idle_move_interp_speed`](Self::idle_move_interp_speed).
    with_idle_move_interp_speed: idle_move_interp_speed: f32;
    /// Sets [`is_apply_predict_ik`](Self::is_apply_predict_ik).
    with_is_apply_predict_ik: is_apply_predict_ik: bool;
}

impl PredictConfig {
    /// Checks every field: no NaN or infinity, no negative size or speed, no length past
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE), a positive foot box and section length, and
    /// `min_pelvis_scale ≤ max_pelvis_scale`.
    ///
    /// # Errors
    /// [`ConfigError`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let b = self.foot_box_trace_half_size;
        for v in [b.x, b.y, b.z] {
            length("foot_box_trace_half_size", v, true)?;
        }
        length("vertical_trace_height", self.vertical_trace_height, true)?;
        length(
            "transition_height_threshold",
            self.transition_height_threshold,
            false,
        )?;
        length(
            "transition_sub_section_length",
            self.transition_sub_section_length,
            true,
        )?;
        length("foot_height_modify", self.foot_height_modify, false)?;
        let e = self.enable_trace_height;
        if !e.is_finite() {
            return Err(ConfigError {
                field: "enable_trace_height",
                problem: ConfigProblem::NotFinite,
            });
        }
        if e.abs().max_element() > crate::MAX_COORDINATE {
            return Err(ConfigError {
                field: "enable_trace_height",
                problem: ConfigProblem::TooLarge,
            });
        }
        check("max_trans_time", self.max_trans_time, false)?;
        check("min_pelvis_scale", self.min_pelvis_scale, false)?;
        check("max_pelvis_scale", self.max_pelvis_scale, false)?;
        if self.min_pelvis_scale > self.max_pelvis_scale {
            return Err(ConfigError {
                field: "min_pelvis_scale",
                problem: ConfigProblem::MinAboveMax,
            });
        }
        check("feet_interp_speed", self.feet_interp_speed, false)?;
        check(
            "transition_interp_speed",
            self.transition_interp_speed,
            false,
        )?;
        check("idle_move_interp_speed", self.idle_move_interp_speed, false)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_default_is_valid() {
        assert_eq!(PredictConfig::default().validate(), Ok(()));
    }

    #[test]
    fn config_names_every_bad_field() {
        let c = PredictConfig::default;
        let cases: [(PredictConfig, &str, ConfigProblem); 10] = [
            (
                c().with_vertical_trace_height(1.0e30),
                "vertical_trace_height",
                ConfigProblem::TooLarge,
            ),
            (
                c().with_enable_trace_height(Vec3::new(0.0, -2.0e6, 0.0)),
                "enable_trace_height",
                ConfigProblem::TooLarge,
            ),
            (
                c().with_foot_box_trace_half_size(Vec3::new(0.1, -0.1, 0.1)),
                "foot_box_trace_half_size",
                ConfigProblem::Negative,
            ),
            (
                c().with_vertical_trace_height(f32::INFINITY),
                "vertical_trace_height",
                ConfigProblem::NotFinite,
            ),
            (
                c().with_transition_sub_section_length(0.0),
                "transition_sub_section_length",
                ConfigProblem::NotPositive,
            ),
            (
                c().with_foot_height_modify(-0.01),
                "foot_height_modify",
                ConfigProblem::Negative,
            ),
            (
                c().with_enable_trace_height(Vec3::NAN),
                "enable_trace_height",
                ConfigProblem::NotFinite,
            ),
            (
                c().with_min_pelvis_scale(2.0),
                "min_pelvis_scale",
                ConfigProblem::MinAboveMax,
            ),
            (
                c().with_idle_move_interp_speed(f32::NAN),
                "idle_move_interp_speed",
                ConfigProblem::NotFinite,
            ),
            (
                c().with_max_trans_time(-1.0),
                "max_trans_time",
                ConfigProblem::Negative,
            ),
        ];
        for (config, field, problem) in cases {
            assert_eq!(
                config.validate(),
                Err(ConfigError { field, problem }),
                "{field}"
            );
        }
    }
}
