//! Choosing lift-off points across clips: the seed's rules (a), (b) and (c) (SPEC §2.1).
//!
//! - (a) each foot swings for half the clip and the feet alternate instantly;
//! - (b) with sync markers, a foot lifts at a fixed offset, as a fraction of the clip, from its
//!   own marker, the same offset in every clip (the markers must obey (a));
//! - (c) without markers, a foot lifts at the same fraction of every clip.
//!
//! ```
//! use predict_core::phase::{PhasePlacement, LEFT};
//!
//! // Rule (c): the left foot lifts at 10 % of every clip, the right half a clip later.
//! let placement = PhasePlacement::biped(0.1);
//! let walk = placement.place(1.2, &[])?;
//! let run = placement.place(0.8, &[])?;
//! assert!((walk.swings(LEFT)[0].lift_off / 1.2 - run.swings(LEFT)[0].lift_off / 0.8).abs() < 1e-6);
//! # Ok::<(), predict_core::phase::PhaseError>(())
//! ```

use alloc::vec::Vec;

use super::{FootSwing, PhaseCurves, PhaseError};
use crate::math::wrap;

/// A sync marker: a named instant of a foot's cycle (e.g. its contact), placed per clip.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SyncMarker {
    /// The foot the marker belongs to.
    pub foot: usize,
    /// Clip time of the marker, seconds.
    pub time: f32,
}

/// How each foot's lift-off is placed in a clip.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LiftRule {
    /// Rule (c): foot `i` lifts at `fractions[i]` of the clip length.
    Fractions(Vec<f32>),
    /// Rule (b): foot `i` lifts `offsets[i]` clip-fractions after its own sync marker
    /// (negative: before it).
    MarkerOffsets(Vec<f32>),
}

/// A placement of lift-off points that applies to clips of any length.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhasePlacement {
    /// Each swing's duration as a fraction of the clip; rule (a) says 0.5 for bipeds.
    pub swing_fraction: f32,
    /// Where each foot lifts.
    pub lift: LiftRule,
}

impl PhasePlacement {
    /// Rules (a) and (c) for a biped: the left foot lifts at `left_lift_fraction` of the clip,
    /// the right half a clip later, each swinging for half the clip.
    #[must_use]
    pub fn biped(left_lift_fraction: f32) -> Self {
        let right = wrap(left_lift_fraction + 0.5, 1.0);
        Self {
            swing_fraction: 0.5,
            lift: LiftRule::Fractions(alloc::vec![left_lift_fraction, right]),
        }
    }

    /// Rules (a) and (b) for a biped: each foot lifts `offset_fraction` of the clip after its own
    /// sync marker (negative: before), each swinging for half the clip.
    #[must_use]
    pub fn biped_from_markers(offset_fraction: f32) -> Self {
        Self {
            swing_fraction: 0.5,
            lift: LiftRule::MarkerOffsets(alloc::vec![offset_fraction, offset_fraction]),
        }
    }

    /// Rule (c) from a reference clip: the same lift-off fractions and swing fraction as the
    /// first swing of each of `reference`'s feet, so every clip placed with it matches.
    #[must_use]
    pub fn matching(reference: &PhaseCurves) -> Self {
        let length = reference.length();
        let fractions = (0..reference.foot_count())
            .map(|f| {
                reference
                    .swings(f)
                    .first()
                    .map_or(0.0, |s| s.lift_off / length)
            })
            .collect();
        let swing_fraction = reference
            .swings(0)
            .first()
            .map_or(0.5, |s| s.duration / length);
        Self {
            swing_fraction,
            lift: LiftRule::Fractions(fractions),
        }
    }

    /// Rule (b) from a reference clip and its markers: the same offset from each foot's marker.
    ///
    /// # Errors
    /// [`PhaseError::MissingMarker`] if a foot of `reference` has no marker.
    pub fn matching_markers(
        reference: &PhaseCurves,
        markers: &[SyncMarker],
    ) -> Result<Self, PhaseError> {
        let length = reference.length();
        let mut offsets = Vec::with_capacity(reference.foot_count());
        for foot in 0..reference.foot_count() {
            let marker = marker_of(markers, foot)?;
            let lift = reference
                .swings(foot)
                .first()
                .map_or(marker, |s| s.lift_off);
            // Offsets in (−0.5, 0.5]: the nearest way round the loop.
            let mut offset = wrap((lift - marker) / length, 1.0);
            if offset > 0.5 {
                offset -= 1.0;
            }
            offsets.push(offset);
        }
        let swing_fraction = reference
            .swings(0)
            .first()
            .map_or(0.5, |s| s.duration / length);
        Ok(Self {
            swing_fraction,
            lift: LiftRule::MarkerOffsets(offsets),
        })
    }

    /// The looping phases of a clip of `length` seconds with `markers`, by this placement.
    ///
    /// # Errors
    /// [`PhaseError::BadPlacement`] for a non-finite fraction or offset or a swing fraction
    /// outside `(0, 1)`; [`PhaseError::MissingMarker`] when rule (b) lacks a foot's marker;
    /// [`PhaseError::MarkersNotAlternating`] when a biped's two markers are not half a clip apart
    /// (within 2 % of the clip) while the swing fraction is 0.5; and the errors of
    /// [`PhaseCurves::new`].
    pub fn place(&self, length: f32, markers: &[SyncMarker]) -> Result<PhaseCurves, PhaseError> {
        if !(length.is_finite() && length > 0.0) {
            return Err(PhaseError::BadLength(length));
        }
        if !(self.swing_fraction > 0.0 && self.swing_fraction < 1.0) {
            return Err(PhaseError::BadPlacement { foot: 0 });
        }
        let (values, by_marker) = match &self.lift {
            LiftRule::Fractions(f) => (f, false),
            LiftRule::MarkerOffsets(o) => (o, true),
        };
        if let Some(foot) = values.iter().position(|v| !v.is_finite()) {
            return Err(PhaseError::BadPlacement { foot });
        }
        if by_marker && values.len() == 2 && (self.swing_fraction - 0.5).abs() < 1e-6 {
            let (m0, m1) = (marker_of(markers, 0)?, marker_of(markers, 1)?);
            let spacing = wrap((m1 - m0) / length, 1.0);
            if (spacing - 0.5).abs() > 0.02 {
                return Err(PhaseError::MarkersNotAlternating {
                    spacing_fraction: spacing,
                });
            }
        }
        let mut feet = Vec::with_capacity(values.len());
        for (foot, &v) in values.iter().enumerate() {
            let base = if by_marker {
                marker_of(markers, foot)? / length
            } else {
                0.0
            };
            let lift = wrap(base + v, 1.0) * length;
            // Rounding can put `lift` a hair below `length`'s successor; keep it inside the clip.
            let lift = if lift >= length { 0.0 } else { lift };
            feet.push(alloc::vec![FootSwing::new(
                lift,
                self.swing_fraction * length
            )]);
        }
        PhaseCurves::new(length, true, feet)
    }
}

fn marker_of(markers: &[SyncMarker], foot: usize) -> Result<f32, PhaseError> {
    markers
        .iter()
        .find(|m| m.foot == foot && m.time.is_finite())
        .map(|m| m.time)
        .ok_or(PhaseError::MissingMarker { foot })
}

#[cfg(test)]
mod tests {
    use super::super::{LEFT, RIGHT};
    use super::*;

    #[test]
    fn placement_seed_example_by_fraction() {
        let p = PhasePlacement::biped(0.5 / 0.77).place(0.77, &[]).unwrap();
        assert!((p.swings(LEFT)[0].lift_off - 0.5).abs() < 1e-5);
        assert!((p.swings(RIGHT)[0].lift_off - 0.115).abs() < 1e-5);
        assert!((p.swings(RIGHT)[0].duration - 0.385).abs() < 1e-6);
    }

    #[test]
    fn placement_marker_offset_seed_wording() {
        // Clip A: left marker at 30 %, left lift at 20 %: offset −10 %. Clip B keeps it.
        let a =
            PhaseCurves::biped(1.0, FootSwing::new(0.2, 0.5), FootSwing::new(0.7, 0.5)).unwrap();
        let ma = [
            SyncMarker { foot: 0, time: 0.3 },
            SyncMarker { foot: 1, time: 0.8 },
        ];
        let rule = PhasePlacement::matching_markers(&a, &ma).unwrap();
        let mb = [
            SyncMarker { foot: 0, time: 0.6 },
            SyncMarker { foot: 1, time: 1.6 },
        ];
        let b = rule.place(2.0, &mb).unwrap();
        assert!((b.swings(LEFT)[0].lift_off - 0.4).abs() < 1e-5);
        assert!((b.swings(RIGHT)[0].lift_off - 1.4).abs() < 1e-5);
    }

    #[test]
    fn placement_refuses_bad_markers() {
        let rule = PhasePlacement::biped_from_markers(-0.1);
        assert_eq!(
            rule.place(1.0, &[SyncMarker { foot: 0, time: 0.3 }])
                .unwrap_err(),
            PhaseError::MissingMarker { foot: 1 }
        );
        let close = [
            SyncMarker { foot: 0, time: 0.3 },
            SyncMarker { foot: 1, time: 0.5 },
        ];
        assert!(matches!(
            rule.place(1.0, &close).unwrap_err(),
            PhaseError::MarkersNotAlternating { .. }
        ));
        let nan = PhasePlacement::biped(f32::NAN);
        assert_eq!(
            nan.place(1.0, &[]).unwrap_err(),
            PhaseError::BadPlacement { foot: 0 }
        );
    }
}
