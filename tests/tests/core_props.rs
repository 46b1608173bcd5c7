//! Property invariants of predict-core's foundations: curves, foot phases, un-mixing.

use predict_core::blend::SyncGroup;
use predict_core::curve::{CurveErrorKind, FloatCurve, Key};
use predict_core::phase::{FootSwing, PhaseCurves, PhaseEventKind, PhasePlacement};
use predict_tests::strategies::{key_times, linear_float_curve, normalised_weights};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    predict_tests::strategies::proptest_config(256)
}

/// A looping biped with swings of any length up to just under the clip, lifts anywhere.
fn biped_phases() -> impl Strategy<Value = PhaseCurves> {
    (
        0.3f32..3.0,
        0.0f32..1.0,
        0.05f32..0.95,
        0.0f32..1.0,
        0.05f32..0.95,
    )
        .prop_map(|(len, l0, d0, l1, d1)| {
            PhaseCurves::biped(
                len,
                FootSwing::new((l0 * len).min(len * 0.999), d0 * len),
                FootSwing::new((l1 * len).min(len * 0.999), d1 * len),
            )
            .expect("generated swings are valid")
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn unmix_recovers_every_clip_time(
        (lengths, weights) in (1usize..=12).prop_flat_map(|n| (prop::collection::vec(0.3f32..3.0, n), normalised_weights(n))),
        progress in 0.0f32..1.0,
    ) {
        let group = SyncGroup::new(&lengths, &weights).unwrap();
        let times: Vec<f32> = lengths.iter().map(|t| t * progress).collect();
        let blended = group.mix(&times);
        let recovered = group.unmix(blended);
        for (i, (&want, &got)) in times.iter().zip(recovered.iter()).enumerate() {
            prop_assert!((want - got).abs() <= 1e-5, "clip {i}: {want} vs {got}");
        }
        let leader = group.leader();
        prop_assert!(weights.iter().all(|&w| w <= weights[leader]));
        let from_leader = group.times_from_leader(recovered[leader]);
        for (&want, &got) in times.iter().zip(from_leader.iter()) {
            prop_assert!((want - got).abs() <= 1e-5);
        }
    }

    #[test]
    fn remaining_swing_bounded_decreasing_and_zero_in_stance(phases in biped_phases(), samples in 50usize..400) {
        let len = phases.length();
        for foot in 0..2 {
            let swing = phases.swings(foot)[0];
            let mut prev: Option<f32> = None;
            // Walk one whole swing from its lift-off: strictly falling, within [0, duration].
            for i in 0..samples {
                let elapsed = swing.duration * i as f32 / samples as f32;
                let r = phases.remaining_swing(foot, phases.wrap_time(swing.lift_off + elapsed));
                prop_assert!(r >= 0.0 && r <= swing.duration, "r = {r}");
                prop_assert!(r > 0.0, "in swing at {elapsed}");
                if let Some(p) = prev { prop_assert!(r < p, "not decreasing: {p} then {r}"); }
                prev = Some(r);
            }
            // Stance: strictly inside the rest of the cycle, the value is 0.
            let stance = len - swing.duration;
            for i in 1..20 {
                let t = phases.wrap_time(swing.lift_off + swing.duration + stance * i as f32 / 20.0);
                prop_assert_eq!(phases.remaining_swing(foot, t), 0.0);
            }
        }
    }

    #[test]
    fn rule_c_keeps_lift_fraction_for_any_length(fraction in 0.0f32..1.0, a in 0.3f32..3.0, b in 0.3f32..3.0) {
        let placement = PhasePlacement::biped(fraction);
        let pa = placement.place(a, &[]).unwrap();
        let pb = placement.place(b, &[]).unwrap();
        // Matching clip B to clip A's own phases gives the same fractions too.
        let pc = PhasePlacement::matching(&pa).place(b, &[]).unwrap();
        for foot in 0..2 {
            let fa = pa.swings(foot)[0].lift_off / a;
            let fb = pb.swings(foot)[0].lift_off / b;
            let fc = pc.swings(foot)[0].lift_off / b;
            // Fractions compare on the circle: 0.9999 and 0 are neighbours.
            let close = |x: f32, y: f32| { let d = (x - y).abs(); d.min(1.0 - d) < 1e-5 };
            prop_assert!(close(fa, fb) && close(fa, fc), "{fa} {fb} {fc}");
            prop_assert!((pa.swings(foot)[0].duration / a - 0.5).abs() < 1e-6);
        }
    }

    #[test]
    fn lift_off_reported_once_per_cycle_exact_grid(
        len_64ths in 20u32..192,
        lift_1024ths in 0u32..1024,
        dts in prop::collection::vec(0u32..4096, 1..200),
    ) {
        // Every value a multiple of 1/1024 s: f32 arithmetic is exact, so the count is known.
        let len = len_64ths as f32 / 64.0;
        let lift = (lift_1024ths as f32 / 1024.0 * len_64ths as f32 / 64.0 * 1024.0).floor() / 1024.0;
        let phases = PhaseCurves::biped(len, FootSwing::new(lift, len / 2.0), FootSwing::new(phases_right(lift, len), len / 2.0)).unwrap();
        let (mut t, mut total, mut lifts) = (0.0f32, 0u64, 0u64);
        for dt in dts {
            let dt = dt as f32 / 1024.0;
            lifts += phases.events(t, dt).filter(|e| e.foot == 0 && e.kind == PhaseEventKind::LiftOff).count() as u64;
            t = phases.wrap_time(t + dt);
            total += (dt * 1024.0) as u64;
        }
        // Lift-offs at lift + k·len in (0, total].
        let (lift_u, len_u) = ((lift * 1024.0) as u64, (len * 1024.0) as u64);
        let expected = if total < lift_u || (lift_u == 0 && total == 0) { 0 } else if lift_u == 0 { total / len_u } else { (total - lift_u) / len_u + 1 };
        prop_assert_eq!(lifts, expected);
    }

    #[test]
    fn lift_off_and_landing_alternate_for_any_dt(phases in biped_phases(), dts in prop::collection::vec(0.0f32..2.0, 1..300)) {
        let mut t = 0.0f32;
        let mut last = [None::<PhaseEventKind>; 2];
        let mut elapsed = 0.0f64;
        let mut lifts = [0u64; 2];
        for dt in dts {
            for e in phases.events(t, dt) {
                prop_assert_ne!(last[e.foot], Some(e.kind), "foot {} had two {:?} in a row", e.foot, e.kind);
                last[e.foot] = Some(e.kind);
                if e.kind == PhaseEventKind::LiftOff { lifts[e.foot] += 1; }
            }
            t = phases.wrap_time(t + dt);
            elapsed += dt as f64;
        }
        let cycles = elapsed / phases.length() as f64;
        for count in lifts {
            prop_assert!((count as f64 - cycles).abs() <= 1.0 + 1e-3 * cycles, "{count} lifts in {cycles} cycles");
        }
    }

    #[test]
    fn linear_sampling_stays_within_key_range(curve in linear_float_curve(), t in -2.0f32..20.0) {
        let lo = curve.keys().iter().map(|k| k.value).fold(f32::INFINITY, f32::min);
        let hi = curve.keys().iter().map(|k| k.value).fold(f32::NEG_INFINITY, f32::max);
        for v in [curve.sample_clamped(t), curve.sample_looping(t)] {
            prop_assert!(v >= lo - 1e-5 && v <= hi + 1e-5, "{v} outside [{lo}, {hi}]");
        }
        let (start, end) = curve.domain();
        prop_assert_eq!(curve.sample(t).is_some(), t >= start && t <= end);
    }

    #[test]
    fn sampling_finds_the_segment_the_time_falls_in(
        curve in linear_float_curve(),
        even in any::<bool>(),
        t in -2.0f32..20.0,
    ) {
        // Evenly spaced keys (the guess hits) or the generator's uneven ones (it may miss).
        let keys: Vec<Key<f32>> = if even {
            curve.keys().iter().enumerate().map(|(i, k)| Key::linear(i as f32 * 0.25, k.value)).collect()
        } else {
            curve.keys().to_vec()
        };
        let curve = FloatCurve::new(keys.clone()).unwrap();
        // The segment by a plain search, sampled as a two-key curve.
        let next = keys.partition_point(|k| k.time <= t);
        let expected = if next == 0 {
            keys[0].value
        } else if next == keys.len() {
            keys[keys.len() - 1].value
        } else {
            FloatCurve::new(keys[next - 1..=next].to_vec()).unwrap().sample_clamped(t)
        };
        prop_assert_eq!(curve.sample_clamped(t).to_bits(), expected.to_bits());
    }

    #[test]
    fn looping_is_continuous_across_the_seam(curve in linear_float_curve(), eps in 1e-4f32..1e-2) {
        // Make it seamless: the last key repeats the first value.
        let mut keys = curve.keys().to_vec();
        prop_assume!(keys.len() >= 2);
        let first = keys[0].value;
        keys.last_mut().unwrap().value = first;
        let curve = FloatCurve::new(keys.clone()).unwrap();
        let slope = keys.windows(2).map(|w| ((w[1].value - w[0].value) / (w[1].time - w[0].time)).abs()).fold(0.0, f32::max);
        let (_, end) = curve.domain();
        let before = curve.sample_looping(end - eps);
        let after = curve.sample_looping(end + eps);
        prop_assert!((before - after).abs() <= 2.0 * eps * slope + 1e-4, "{before} vs {after}");
    }

    #[test]
    fn validation_refuses_every_invalid_class(times in key_times(10), class in 0usize..5, pick in any::<prop::sample::Index>()) {
        prop_assume!(times.len() >= 2);
        let mut keys: Vec<Key<f32>> = times.iter().map(|&t| Key::linear(t, 1.0)).collect();
        let i = 1 + pick.index(keys.len() - 1);
        let want = match class {
            0 => { keys[i].value = f32::NAN; CurveErrorKind::NonFiniteValue }
            1 => { keys[i].time = f32::INFINITY; CurveErrorKind::NonFiniteTime }
            2 => { keys[i].time = keys[i - 1].time; CurveErrorKind::DuplicateTime }
            3 => { keys[i].time = keys[i - 1].time - 0.5; CurveErrorKind::Unsorted }
            _ => { keys[i].out_tangent = f32::NEG_INFINITY; CurveErrorKind::NonFiniteTangent }
        };
        let err = FloatCurve::new(keys).unwrap_err();
        prop_assert_eq!((err.kind, err.key_index), (want, i));
    }
}

fn phases_right(lift: f32, len: f32) -> f32 {
    let r = lift + len / 2.0;
    if r >= len { r - len } else { r }
}
