//! Lift-off and landing events between two playhead times.

use alloc::vec::Vec;

use super::{FootSwing, PhaseCurves};
use crate::math::floor;

/// What happened to a foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PhaseEventKind {
    /// The foot left the ground: its `UptoDown` value rose from 0.
    LiftOff,
    /// The foot touched down: its `UptoDown` value reached 0.
    Landing,
}

/// A lift-off or landing of one foot at a clip time.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhaseEvent {
    /// Clip time of the event, seconds, in `[0, length)` (`length` for a landing at the end of a
    /// non-looping take).
    pub time: f32,
    /// Foot index.
    pub foot: usize,
    /// Swing index within the foot.
    pub swing: usize,
    /// Lift-off or landing.
    pub kind: PhaseEventKind,
}

/// Every event of one pass of the clip, sorted by time (landings before lift-offs at equal times,
/// so a foot that lands as another lifts reads in that order).
pub(super) fn collect(length: f32, looping: bool, feet: &[Vec<FootSwing>]) -> Vec<PhaseEvent> {
    let mut events = Vec::new();
    for (foot, swings) in feet.iter().enumerate() {
        for (swing, s) in swings.iter().enumerate() {
            events.push(PhaseEvent {
                time: s.lift_off,
                foot,
                swing,
                kind: PhaseEventKind::LiftOff,
            });
            let mut land = s.lift_off + s.duration;
            if looping && land >= length {
                land -= length;
            }
            events.push(PhaseEvent {
                time: land,
                foot,
                swing,
                kind: PhaseEventKind::Landing,
            });
        }
    }
    events.sort_by(|a, b| {
        a.time.total_cmp(&b.time).then_with(|| {
            (a.kind == PhaseEventKind::LiftOff).cmp(&(b.kind == PhaseEventKind::LiftOff))
        })
    });
    events
}

/// Iterator over the events in `(t0, t0 + dt]`, built by [`PhaseCurves::events`]. Allocation-free.
#[derive(Clone, Debug)]
pub struct PhaseEvents<'a> {
    events: &'a [PhaseEvent],
    /// Events strictly after this clip time count in the first pass.
    after: f32,
    /// Events at or before this clip time count in the last pass.
    until: f32,
    /// Clip passes still to visit after the current one (0: the current pass is the last).
    passes_left: u64,
    index: usize,
    first_pass: bool,
}

impl<'a> PhaseEvents<'a> {
    pub(super) fn new(phases: &'a PhaseCurves, t0: f32, dt: f32) -> Self {
        let empty = Self {
            events: &[],
            after: 0.0,
            until: 0.0,
            passes_left: 0,
            index: 0,
            first_pass: true,
        };
        if !(dt >= 0.0 && dt.is_finite() && t0.is_finite()) {
            return empty;
        }
        let length = phases.length;
        let start = phases.wrap_time(t0);
        let end = start + dt;
        let (passes, until) = if phases.looping {
            // Must agree with `wrap_time(end)`, so the next call's `after` is this call's `until`.
            let until = phases.wrap_time(end);
            let mut wraps = floor(end / length);
            // `wrap` rounds a remainder of exactly `length` down to 0: that is one more wrap.
            if until == 0.0 && end - wraps * length >= length * 0.5 {
                wraps += 1.0;
            }
            (wraps.max(0.0) as u64, until)
        } else {
            (0, end.min(length))
        };
        Self {
            events: &phases.events,
            after: start,
            until,
            passes_left: passes,
            index: 0,
            first_pass: true,
        }
    }
}

impl Iterator for PhaseEvents<'_> {
    type Item = PhaseEvent;

    fn next(&mut self) -> Option<PhaseEvent> {
        loop {
            let Some(&event) = self.events.get(self.index) else {
                if self.passes_left == 0 {
                    return None;
                }
                self.passes_left -= 1;
                self.first_pass = false;
                self.index = 0;
                continue;
            };
            self.index += 1;
            let last_pass = self.passes_left == 0;
            if last_pass && event.time > self.until {
                self.events = &[];
                return None;
            }
            if self.first_pass && event.time <= self.after {
                continue;
            }
            return Some(event);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{FootSwing, LEFT, RIGHT};
    use super::*;

    #[test]
    fn events_long_dt_repeats_each_cycle() {
        let p =
            PhaseCurves::biped(1.0, FootSwing::new(0.1, 0.5), FootSwing::new(0.6, 0.5)).unwrap();
        let lifts = p
            .events(0.0, 3.0)
            .filter(|e| e.kind == PhaseEventKind::LiftOff)
            .count();
        assert_eq!(lifts, 6);
        let left = p
            .events(0.05, 2.0)
            .filter(|e| e.foot == LEFT && e.kind == PhaseEventKind::LiftOff)
            .count();
        assert_eq!(left, 2);
    }

    #[test]
    fn events_half_open_interval() {
        let p =
            PhaseCurves::biped(1.0, FootSwing::new(0.25, 0.5), FootSwing::new(0.75, 0.5)).unwrap();
        // (0.25, 0.75]: the right lifts at 0.75 as the left lands there; the left's own lift and the
        // right's landing at 0.25 are out.
        let ev: Vec<_> = p.events(0.25, 0.5).collect();
        assert_eq!(ev.len(), 2);
        assert_eq!((ev[0].foot, ev[0].kind), (LEFT, PhaseEventKind::Landing));
        assert_eq!((ev[1].foot, ev[1].kind), (RIGHT, PhaseEventKind::LiftOff));
        assert_eq!(p.events(0.3, -1.0).count(), 0);
        assert_eq!(p.events(0.3, f32::NAN).count(), 0);
    }
}
