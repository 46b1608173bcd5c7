//! Foot-phase curves: when each foot lifts and lands (SPEC §2.1).
//!
//! The seed bakes three float curves per clip: `CurrentAnimTime` (the clip's own time),
//! `L_UptoDown` and `R_UptoDown` (time left until that foot lands: the swing duration at
//! lift-off, falling linearly to 0 at landing, 0 through the stance). [`PhaseCurves`] holds the
//! same information as swing intervals per foot, for any number of feet (2 for bipeds, 4 for
//! quadrupeds), samples it directly and can emit the seed's curves ([`PhaseCurves::up_to_down_curve`]).
//!
//! A looping clip may have a swing that wraps across the clip end. A non-looping take (a whole
//! mocap walk) has every step in it as its own swing.
//!
//! ```
//! use predict_core::phase::{PhaseCurves, FootSwing, PhaseEventKind};
//!
//! let phases = PhaseCurves::biped(0.77, FootSwing::new(0.5, 0.385), FootSwing::new(0.115, 0.385))?;
//! // From t = 0.7 s a 0.2 s step crosses the loop seam; the left foot lands at 0.885 − 0.77 = 0.115 s
//! // and the right lifts at the same time.
//! let events: Vec<_> = phases.events(0.7, 0.2).collect();
//! assert_eq!(events.len(), 2);
//! assert!(events.iter().any(|e| e.foot == 0 && e.kind == PhaseEventKind::Landing));
//! assert!(events.iter().any(|e| e.foot == 1 && e.kind == PhaseEventKind::LiftOff));
//! # Ok::<(), predict_core::phase::PhaseError>(())
//! ```

mod error;
mod events;
mod placement;

use alloc::vec::Vec;

use crate::curve::{FloatCurve, Key};
use crate::math::wrap;

pub use error::PhaseError;
pub use events::{PhaseEvent, PhaseEventKind, PhaseEvents};
pub use placement::{LiftRule, PhasePlacement, SyncMarker};

/// The most feet a character may have (a quadruped has four).
pub const MAX_FEET: usize = 4;

/// Index of the left foot in a biped's phases.
pub const LEFT: usize = 0;
/// Index of the right foot in a biped's phases.
pub const RIGHT: usize = 1;

/// One swing of one foot: it lifts at `lift_off` and lands `duration` seconds later.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FootSwing {
    /// Lift-off time in the clip, seconds, in `[0, length)`.
    pub lift_off: f32,
    /// Time from lift-off to landing, seconds.
    pub duration: f32,
}

impl FootSwing {
    /// A swing lifting at `lift_off` and lasting `duration` seconds.
    #[must_use]
    pub const fn new(lift_off: f32, duration: f32) -> Self {
        Self { lift_off, duration }
    }
}

/// Where a foot is within a swing at some time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingProgress {
    /// Index of the swing within its foot's swings.
    pub swing: usize,
    /// Seconds since lift-off.
    pub elapsed: f32,
    /// Seconds until landing (the `UptoDown` value); positive.
    pub remaining: f32,
    /// The swing's whole duration.
    pub duration: f32,
}

impl SwingProgress {
    /// Progress through the swing in `[0, 1)`.
    #[must_use]
    pub fn fraction(&self) -> f32 {
        self.elapsed / self.duration
    }
}

/// The seed's parameter set for a biped clip (`CreateAnimFootUpCurve`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BipedPhaseParams {
    /// Clip length `T`, seconds.
    pub anim_length: f32,
    /// Left swing duration (lift to land), seconds.
    pub left_up_foot_time: f32,
    /// Right swing duration, seconds.
    pub right_up_foot_time: f32,
    /// Left lift-off time, seconds.
    pub left_foot_up_time_point: f32,
    /// Right lift-off time, seconds.
    pub right_foot_up_time_point: f32,
}

impl BipedPhaseParams {
    /// The looping phase curves these parameters describe.
    ///
    /// # Errors
    /// As [`PhaseCurves::new`].
    pub fn to_phase_curves(&self) -> Result<PhaseCurves, PhaseError> {
        PhaseCurves::biped(
            self.anim_length,
            FootSwing::new(self.left_foot_up_time_point, self.left_up_foot_time),
            FootSwing::new(self.right_foot_up_time_point, self.right_up_foot_time),
        )
    }
}

/// The swings of every foot of one clip, validated.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "PhaseCurvesData", into = "PhaseCurvesData")
)]
pub struct PhaseCurves {
    length: f32,
    looping: bool,
    feet: Vec<Vec<FootSwing>>,
    /// Every lift-off and landing in `[0, length)`, sorted by time.
    events: Vec<PhaseEvent>,
}

/// The serialised form of [`PhaseCurves`], validated on the way in.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct PhaseCurvesData {
    length: f32,
    looping: bool,
    feet: Vec<Vec<FootSwing>>,
}

#[cfg(feature = "serde")]
impl TryFrom<PhaseCurvesData> for PhaseCurves {
    type Error = PhaseError;
    fn try_from(d: PhaseCurvesData) -> Result<Self, PhaseError> {
        Self::new(d.length, d.looping, d.feet)
    }
}

#[cfg(feature = "serde")]
impl From<PhaseCurves> for PhaseCurvesData {
    fn from(p: PhaseCurves) -> Self {
        Self {
            length: p.length,
            looping: p.looping,
            feet: p.feet,
        }
    }
}

impl PhaseCurves {
    /// Builds the phases of a clip of `length` seconds from each foot's swings, sorted by lift-off.
    ///
    /// In a looping clip a swing may run past the clip end and wrap to its start; in a
    /// non-looping clip every swing must land by the clip end.
    ///
    /// # Errors
    /// [`PhaseError`] for a non-positive or non-finite length, no feet or more than [`MAX_FEET`],
    /// a lift-off outside `[0, length)`, a duration that is not positive or leaves no stance, or
    /// swings of one foot that overlap.
    pub fn new(length: f32, looping: bool, feet: Vec<Vec<FootSwing>>) -> Result<Self, PhaseError> {
        if !(length.is_finite() && length > 0.0) {
            return Err(PhaseError::BadLength(length));
        }
        if feet.is_empty() {
            return Err(PhaseError::NoFeet);
        }
        if feet.len() > MAX_FEET {
            return Err(PhaseError::TooManyFeet(feet.len()));
        }
        for (foot, swings) in feet.iter().enumerate() {
            for (i, s) in swings.iter().enumerate() {
                if !(s.lift_off.is_finite() && s.lift_off >= 0.0 && s.lift_off < length) {
                    return Err(PhaseError::BadLiftOff { foot, swing: i });
                }
                let fits = if looping {
                    s.duration < length
                } else {
                    s.lift_off + s.duration <= length
                };
                if !(s.duration.is_finite() && s.duration > 0.0 && fits) {
                    return Err(PhaseError::BadDuration { foot, swing: i });
                }
                if i > 0 {
                    let prev = swings[i - 1];
                    if s.lift_off < prev.lift_off + prev.duration {
                        return Err(PhaseError::Overlap { foot, swing: i });
                    }
                }
            }
            // A looping foot's last swing must land before its first lifts again.
            if looping && swings.len() > 1 {
                let (first, last) = (swings[0], swings[swings.len() - 1]);
                if last.lift_off + last.duration > first.lift_off + length {
                    return Err(PhaseError::Overlap {
                        foot,
                        swing: swings.len() - 1,
                    });
                }
            }
        }
        let events = events::collect(length, looping, &feet);
        Ok(Self {
            length,
            looping,
            feet,
            events,
        })
    }

    /// A looping biped clip with one swing per foot ([`LEFT`] = 0, [`RIGHT`] = 1).
    ///
    /// # Errors
    /// As [`PhaseCurves::new`].
    pub fn biped(length: f32, left: FootSwing, right: FootSwing) -> Result<Self, PhaseError> {
        Self::new(
            length,
            true,
            alloc::vec![alloc::vec![left], alloc::vec![right]],
        )
    }

    /// Clip length, seconds.
    #[must_use]
    pub fn length(&self) -> f32 {
        self.length
    }

    /// Whether the clip loops.
    #[must_use]
    pub fn is_looping(&self) -> bool {
        self.looping
    }

    /// Number of feet.
    #[must_use]
    pub fn foot_count(&self) -> usize {
        self.feet.len()
    }

    /// The swings of `foot`, sorted by lift-off.
    ///
    /// # Panics
    /// If `foot` is not below [`foot_count`](Self::foot_count).
    #[must_use]
    pub fn swings(&self, foot: usize) -> &[FootSwing] {
        &self.feet[foot]
    }

    /// Every lift-off and landing within one pass of the clip, sorted by time.
    #[must_use]
    pub fn all_events(&self) -> &[PhaseEvent] {
        &self.events
    }

    /// `time` as a clip time: wrapped into `[0, length)` for a looping clip, clamped to
    /// `[0, length]` otherwise. Advance a playhead with `wrap_time(t + dt)` so that
    /// [`events`](Self::events) reports every event exactly once.
    #[inline]
    #[must_use]
    pub fn wrap_time(&self, time: f32) -> f32 {
        if self.looping {
            wrap(time, self.length)
        } else {
            time.clamp(0.0, self.length)
        }
    }

    /// The swing `foot` is in at clip time `time`, or `None` in stance.
    ///
    /// # Panics
    /// If `foot` is not below [`foot_count`](Self::foot_count).
    #[inline]
    #[must_use]
    pub fn swing_at(&self, foot: usize, time: f32) -> Option<SwingProgress> {
        let swings = &self.feet[foot];
        if swings.is_empty() || !time.is_finite() {
            return None;
        }
        let t = self.wrap_time(time);
        let check = |i: usize| {
            let s = swings[i];
            let elapsed = if self.looping {
                wrap(t - s.lift_off, self.length)
            } else {
                t - s.lift_off
            };
            (elapsed >= 0.0 && elapsed < s.duration).then_some(SwingProgress {
                swing: i,
                elapsed,
                remaining: s.duration - elapsed,
                duration: s.duration,
            })
        };
        if self.looping && swings.len() == 1 {
            return check(0); // the one swing a looping cycle has, wherever `t` falls
        }
        let after = swings.partition_point(|s| s.lift_off <= t);
        // The latest swing that lifted at or before `t`, else (looping) the last one wrapping.
        let candidate = if after > 0 {
            after - 1
        } else if self.looping {
            swings.len() - 1
        } else {
            return None;
        };
        check(candidate).or_else(|| {
            (self.looping && candidate != swings.len() - 1)
                .then(|| check(swings.len() - 1))
                .flatten()
        })
    }

    /// Whether `foot` lifts off in the clip-time span `(t0, t0 + dt]`, across the loop seam for
    /// a looping clip (`dt` under the clip's length): a lift-off due within the next frame.
    #[inline]
    pub(crate) fn lifts_within(&self, foot: usize, t0: f32, dt: f32) -> bool {
        let Some(swings) = self.feet.get(foot) else {
            return false;
        };
        let t0 = if self.looping && !(0.0..self.length).contains(&t0) {
            wrap(t0, self.length)
        } else {
            t0
        };
        swings.iter().any(|s| {
            let mut d = s.lift_off - t0;
            if self.looping && d <= 0.0 {
                d += self.length;
            }
            d > 0.0 && d <= dt
        })
    }

    /// Seconds until `foot` lands at clip time `time` (the seed's `UptoDown` value): the swing
    /// duration at lift-off, falling linearly to 0 at landing, and 0 through the stance.
    ///
    /// # Panics
    /// If `foot` is not below [`foot_count`](Self::foot_count).
    #[inline]
    #[must_use]
    pub fn remaining_swing(&self, foot: usize, time: f32) -> f32 {
        self.swing_at(foot, time).map_or(0.0, |s| s.remaining)
    }

    /// Lift-offs and landings in the half-open time span `(t0, t0 + dt]`, in time order, across
    /// the loop seam as often as `dt` spans it. Each event's `time` is a clip time.
    ///
    /// A negative or non-finite `dt` gives no events.
    #[must_use]
    pub fn events(&self, t0: f32, dt: f32) -> PhaseEvents<'_> {
        PhaseEvents::new(self, t0, dt)
    }

    /// The seed's `CurrentAnimTime` curve: keys `(0, 0)` and `(T, T)`.
    #[must_use]
    pub fn current_anim_time_curve(&self) -> FloatCurve {
        FloatCurve::new(alloc::vec![
            Key::linear(0.0, 0.0),
            Key::linear(self.length, self.length)
        ])
        .expect("a positive finite length makes a valid curve")
    }

    /// The seed's `UptoDown` curve of `foot` (`L_UptoDown` for [`LEFT`], `R_UptoDown` for
    /// [`RIGHT`]): sampling it with [`FloatCurve::sample_clamped`] equals
    /// [`remaining_swing`](Self::remaining_swing) (a lift-off is a jump, held by a constant key).
    ///
    /// # Panics
    /// If `foot` is not below [`foot_count`](Self::foot_count).
    #[must_use]
    pub fn up_to_down_curve(&self, foot: usize) -> FloatCurve {
        let mut keys = Vec::new();
        // A step key at `time` holding `value`, unless a key is already there.
        let push = |keys: &mut Vec<Key<f32>>, key: Key<f32>| {
            if keys.last().is_none_or(|k: &Key<f32>| k.time < key.time) {
                keys.push(key);
            }
        };
        let start = self.remaining_swing(foot, 0.0);
        if start > 0.0 {
            // A swing wrapped across the seam: falling from the start of the clip.
            keys.push(Key::linear(0.0, start));
            let land = start;
            push(&mut keys, Key::constant(land, 0.0));
        } else {
            keys.push(Key::constant(0.0, 0.0));
        }
        for s in &self.feet[foot] {
            push(&mut keys, Key::linear(s.lift_off, s.duration));
            let land = s.lift_off + s.duration;
            if land <= self.length {
                push(&mut keys, Key::constant(land, 0.0));
            } else {
                // Wraps: the value at the clip end, continued from the clip start by the first key.
                push(&mut keys, Key::constant(self.length, land - self.length));
            }
        }
        if keys.last().is_some_and(|k| k.time < self.length) {
            keys.push(Key::constant(
                self.length,
                self.remaining_swing(foot, self.length),
            ));
        }
        FloatCurve::new(keys).expect("validated swings make sorted finite keys")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    fn seed() -> PhaseCurves {
        PhaseCurves::biped(
            0.77,
            FootSwing::new(0.5, 0.385),
            FootSwing::new(0.115, 0.385),
        )
        .unwrap()
    }

    #[test]
    fn phase_seed_remaining_swing() {
        let p = seed();
        assert_eq!(p.remaining_swing(LEFT, 0.5), 0.385);
        assert!((p.remaining_swing(LEFT, 0.7) - 0.185).abs() < 1e-6);
        // Wrapped part of the left swing: lands at 0.885 − 0.77 = 0.115.
        assert!((p.remaining_swing(LEFT, 0.05) - 0.065).abs() < 1e-6);
        assert_eq!(p.remaining_swing(LEFT, 0.2), 0.0);
        assert_eq!(p.remaining_swing(RIGHT, 0.115), 0.385);
        assert_eq!(p.remaining_swing(RIGHT, 0.5), 0.0);
    }

    #[test]
    fn phase_up_to_down_curve_matches_sampling() {
        let p = seed();
        for foot in [LEFT, RIGHT] {
            let c = p.up_to_down_curve(foot);
            for i in 0..770 {
                let t = i as f32 / 1000.0;
                let (a, b) = (c.sample_clamped(t), p.remaining_swing(foot, t));
                assert!((a - b).abs() < 1e-5, "foot {foot} t {t}: curve {a} vs {b}");
            }
        }
    }

    #[test]
    fn phase_refuses_bad_input() {
        assert_eq!(
            PhaseCurves::new(0.0, true, vec![vec![]]).unwrap_err(),
            PhaseError::BadLength(0.0)
        );
        assert_eq!(
            PhaseCurves::new(1.0, true, vec![]).unwrap_err(),
            PhaseError::NoFeet
        );
        assert_eq!(
            PhaseCurves::new(1.0, true, vec![vec![]; 5]).unwrap_err(),
            PhaseError::TooManyFeet(5)
        );
        let bad = |s: FootSwing| PhaseCurves::new(1.0, true, vec![vec![s]]).unwrap_err();
        assert_eq!(
            bad(FootSwing::new(1.0, 0.5)),
            PhaseError::BadLiftOff { foot: 0, swing: 0 }
        );
        assert_eq!(
            bad(FootSwing::new(f32::NAN, 0.5)),
            PhaseError::BadLiftOff { foot: 0, swing: 0 }
        );
        assert_eq!(
            bad(FootSwing::new(0.1, 1.0)),
            PhaseError::BadDuration { foot: 0, swing: 0 }
        );
        assert_eq!(
            bad(FootSwing::new(0.1, -0.1)),
            PhaseError::BadDuration { foot: 0, swing: 0 }
        );
        let overlap = PhaseCurves::new(
            1.0,
            false,
            vec![vec![FootSwing::new(0.1, 0.3), FootSwing::new(0.3, 0.2)]],
        );
        assert_eq!(
            overlap.unwrap_err(),
            PhaseError::Overlap { foot: 0, swing: 1 }
        );
        let wrap = PhaseCurves::new(
            1.0,
            true,
            vec![vec![FootSwing::new(0.1, 0.3), FootSwing::new(0.8, 0.4)]],
        );
        assert_eq!(wrap.unwrap_err(), PhaseError::Overlap { foot: 0, swing: 1 });
        let late = PhaseCurves::new(1.0, false, vec![vec![FootSwing::new(0.8, 0.3)]]);
        assert_eq!(
            late.unwrap_err(),
            PhaseError::BadDuration { foot: 0, swing: 0 }
        );
    }

    #[test]
    fn phase_non_looping_take_has_every_step() {
        let swings = vec![
            FootSwing::new(0.2, 0.4),
            FootSwing::new(1.0, 0.4),
            FootSwing::new(1.8, 0.4),
        ];
        let p = PhaseCurves::new(3.0, false, vec![swings]).unwrap();
        assert_eq!(p.swing_at(0, 1.1).unwrap().swing, 1);
        assert_eq!(p.remaining_swing(0, 0.1), 0.0);
        assert_eq!(p.remaining_swing(0, 2.9), 0.0);
        assert_eq!(p.events(0.0, 10.0).count(), 6);
    }
}
