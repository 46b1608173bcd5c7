//! Proptest strategies shared by the workspace's property tests.

use predict_core::curve::{FloatCurve, Key};
use proptest::prelude::*;

/// Strictly increasing key times starting at `0`, with gaps in `[0.01, 1]`.
pub fn key_times(max_keys: usize) -> impl Strategy<Value = Vec<f32>> {
    prop::collection::vec(0.01f32..1.0, 1..max_keys).prop_map(|gaps| {
        let mut t = 0.0;
        let mut times = vec![0.0];
        for g in gaps {
            t += g;
            times.push(t);
        }
        times
    })
}

/// A linear float curve with 2–16 keys and values in `[-10, 10]`.
pub fn linear_float_curve() -> impl Strategy<Value = FloatCurve> {
    key_times(16).prop_flat_map(|times| {
        let n = times.len();
        prop::collection::vec(-10.0f32..10.0, n).prop_map(move |values| {
            let keys = times.iter().zip(values).map(|(&t, v)| Key::linear(t, v)).collect();
            FloatCurve::new(keys).expect("generated keys are valid")
        })
    })
}

/// Positive normalised weights for `n` clips (each at least 1e-3 before normalising).
pub fn normalised_weights(n: usize) -> impl Strategy<Value = Vec<f32>> {
    prop::collection::vec(1e-3f32..1.0, n).prop_map(|w| {
        let sum: f32 = w.iter().sum();
        w.into_iter().map(|x| x / sum).collect()
    })
}
