//! Keyed curves of floats and vectors.
//!
//! A [`Curve`] is a sorted list of [`Key`]s. Each key says how the segment from it to the next key
//! is interpolated ([`Interpolation`]): held constant (glTF `STEP`), linear (glTF `LINEAR`) or
//! cubic Hermite with tangents (glTF `CUBICSPLINE`). Sampling finds the segment by binary search.
//!
//! ```
//! use predict_core::curve::{FloatCurve, Key};
//!
//! let curve = FloatCurve::new(vec![Key::linear(0.0, 0.0), Key::linear(2.0, 4.0)])?;
//! assert_eq!(curve.domain(), (0.0, 2.0));
//! assert_eq!(curve.sample(0.5), Some(1.0));
//! assert_eq!(curve.sample(3.0), None);
//! assert_eq!(curve.sample_clamped(3.0), 4.0);
//! assert_eq!(curve.sample_looping(2.5), 1.0);
//! # Ok::<(), predict_core::curve::CurveError>(())
//! ```

mod error;

use alloc::vec::Vec;
use core::ops::{Add, Mul, Sub};

use glam::Vec3;

pub use error::{CurveError, CurveErrorKind};

/// How the segment from a key to the next one is interpolated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Interpolation {
    /// The key's value holds until the next key (glTF `STEP`).
    Constant,
    /// Straight line to the next key (glTF `LINEAR`).
    #[default]
    Linear,
    /// Cubic Hermite spline using this key's out-tangent and the next key's in-tangent
    /// (glTF `CUBICSPLINE`). Tangents are in value units per second.
    CubicHermite,
}

/// A value a curve can hold: a float or a vector.
pub trait CurveValue:
    Copy + PartialEq + Add<Output = Self> + Sub<Output = Self> + Mul<f32, Output = Self>
{
    /// The additive identity, used for tangents that are not given.
    const ZERO: Self;
    /// Whether every component is finite.
    fn is_finite_value(&self) -> bool;
}

impl CurveValue for f32 {
    const ZERO: Self = 0.0;
    #[inline]
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
}

impl CurveValue for Vec3 {
    const ZERO: Self = Vec3::ZERO;
    #[inline]
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
}

/// One key of a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(serialize = "T: CurveValue + serde::Serialize"))
)]
#[cfg_attr(
    feature = "serde",
    serde(bound(deserialize = "T: CurveValue + serde::Deserialize<'de>"))
)]
pub struct Key<T> {
    /// Time of the key, in seconds.
    pub time: f32,
    /// Value at the key.
    pub value: T,
    /// How the segment from this key to the next is interpolated.
    #[cfg_attr(feature = "serde", serde(default))]
    pub interpolation: Interpolation,
    /// Incoming tangent (value per second), used when the previous key is cubic.
    #[cfg_attr(
        feature = "serde",
        serde(default = "zero", skip_serializing_if = "is_zero")
    )]
    pub in_tangent: T,
    /// Outgoing tangent (value per second), used when this key is cubic.
    #[cfg_attr(
        feature = "serde",
        serde(default = "zero", skip_serializing_if = "is_zero")
    )]
    pub out_tangent: T,
}

#[cfg(feature = "serde")]
fn zero<T: CurveValue>() -> T {
    T::ZERO
}

#[cfg(feature = "serde")]
fn is_zero<T: CurveValue>(v: &T) -> bool {
    *v == T::ZERO
}

impl<T: CurveValue> Key<T> {
    /// A key whose segment to the next key is held constant.
    #[must_use]
    pub fn constant(time: f32, value: T) -> Self {
        Self {
            time,
            value,
            interpolation: Interpolation::Constant,
            in_tangent: T::ZERO,
            out_tangent: T::ZERO,
        }
    }

    /// A key whose segment to the next key is linear.
    #[must_use]
    pub fn linear(time: f32, value: T) -> Self {
        Self {
            time,
            value,
            interpolation: Interpolation::Linear,
            in_tangent: T::ZERO,
            out_tangent: T::ZERO,
        }
    }

    /// A cubic Hermite key with its in- and out-tangents (value per second).
    #[must_use]
    pub fn cubic(time: f32, value: T, in_tangent: T, out_tangent: T) -> Self {
        Self {
            time,
            value,
            interpolation: Interpolation::CubicHermite,
            in_tangent,
            out_tangent,
        }
    }
}

/// A validated, non-empty curve with strictly increasing key times.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "Vec<Key<T>>", into = "Vec<Key<T>>")
)]
#[cfg_attr(
    feature = "serde",
    serde(bound(serialize = "T: CurveValue + serde::Serialize"))
)]
#[cfg_attr(
    feature = "serde",
    serde(bound(deserialize = "T: CurveValue + serde::Deserialize<'de>"))
)]
pub struct Curve<T: CurveValue> {
    keys: Vec<Key<T>>,
}

/// A curve of floats.
pub type FloatCurve = Curve<f32>;
/// A curve of 3D vectors.
pub type Vec3Curve = Curve<Vec3>;

impl<T: CurveValue> TryFrom<Vec<Key<T>>> for Curve<T> {
    type Error = CurveError;
    fn try_from(keys: Vec<Key<T>>) -> Result<Self, CurveError> {
        Self::new(keys)
    }
}

impl<T: CurveValue> From<Curve<T>> for Vec<Key<T>> {
    fn from(curve: Curve<T>) -> Self {
        curve.keys
    }
}

impl<T: CurveValue> Curve<T> {
    /// Builds a curve from keys sorted by time.
    ///
    /// # Errors
    /// [`CurveError`] naming the first bad key: no keys at all, a non-finite time, value or
    /// tangent, a time not after the previous key's (unsorted or duplicate).
    pub fn new(keys: Vec<Key<T>>) -> Result<Self, CurveError> {
        validate_keys(&keys)?;
        Ok(Self { keys })
    }

    /// A curve with one constant key: the same value at every time.
    #[must_use]
    pub fn constant(value: T) -> Self {
        Self {
            keys: alloc::vec![Key::constant(0.0, value)],
        }
    }

    /// The keys, sorted by time.
    #[must_use]
    pub fn keys(&self) -> &[Key<T>] {
        &self.keys
    }

    /// The time span `(first key time, last key time)` the keys cover.
    #[must_use]
    pub fn domain(&self) -> (f32, f32) {
        (self.keys[0].time, self.keys[self.keys.len() - 1].time)
    }

    /// The value at `time`, or `None` outside [`domain`](Self::domain) (or for a NaN time).
    #[must_use]
    pub fn sample(&self, time: f32) -> Option<T> {
        let (start, end) = self.domain();
        if time >= start && time <= end {
            Some(self.sample_clamped(time))
        } else {
            None
        }
    }

    /// The value at `time`, holding the first and last values outside the domain.
    /// A NaN time gives the first value.
    #[must_use]
    pub fn sample_clamped(&self, time: f32) -> T {
        let keys = &self.keys;
        let last = keys.len() - 1;
        // Before the first key (NaN compares false and lands here too) or from the last on.
        if !(time >= keys[0].time) {
            return keys[0].value;
        }
        if time >= keys[last].time {
            return keys[last].value;
        }
        // `last >= 1` from here. Baked curves have evenly spaced keys: guess the segment from
        // the time's place in the domain, and search only when the guess misses.
        let (t0, t1) = (keys[0].time, keys[last].time);
        let guess = ((time - t0) / (t1 - t0) * last as f32) as usize;
        let i = guess.min(last - 1);
        let next = if keys[i].time <= time && time < keys[i + 1].time {
            i + 1
        } else {
            // Index of the first key after `time` (keys are strictly increasing).
            keys.partition_point(|k| k.time <= time)
        };
        segment(&keys[next - 1], &keys[next], time)
    }

    /// The value at `time` for a curve that loops over its domain: `time` is wrapped into
    /// `[start, end)` first. A single-key curve, or one with zero-length domain, is constant.
    ///
    /// For a seamless loop the first and last keys should hold the same value.
    #[must_use]
    pub fn sample_looping(&self, time: f32) -> T {
        let (start, end) = self.domain();
        let period = end - start;
        if !(period > 0.0) || !time.is_finite() {
            return self.keys[0].value;
        }
        self.sample_clamped(start + crate::math::wrap(time - start, period))
    }
}

/// Checks keys for every rule of [`Curve::new`].
fn validate_keys<T: CurveValue>(keys: &[Key<T>]) -> Result<(), CurveError> {
    if keys.is_empty() {
        return Err(CurveError {
            kind: CurveErrorKind::Empty,
            key_index: 0,
        });
    }
    for (i, k) in keys.iter().enumerate() {
        let fail = |kind| Err(CurveError { kind, key_index: i });
        if !k.time.is_finite() {
            return fail(CurveErrorKind::NonFiniteTime);
        }
        if !k.value.is_finite_value() {
            return fail(CurveErrorKind::NonFiniteValue);
        }
        if !k.in_tangent.is_finite_value() || !k.out_tangent.is_finite_value() {
            return fail(CurveErrorKind::NonFiniteTangent);
        }
        if i > 0 {
            let prev = keys[i - 1].time;
            if k.time == prev {
                return fail(CurveErrorKind::DuplicateTime);
            }
            if k.time < prev {
                return fail(CurveErrorKind::Unsorted);
            }
        }
    }
    Ok(())
}

/// Interpolates between two neighbouring keys at `time` in `[a.time, b.time]`.
#[inline]
fn segment<T: CurveValue>(a: &Key<T>, b: &Key<T>, time: f32) -> T {
    let dt = b.time - a.time;
    let s = ((time - a.time) / dt).clamp(0.0, 1.0);
    match a.interpolation {
        Interpolation::Constant => {
            if s >= 1.0 {
                b.value
            } else {
                a.value
            }
        }
        Interpolation::Linear => a.value + (b.value - a.value) * s,
        Interpolation::CubicHermite => {
            // glTF 2.0 appendix C: tangents scaled by the segment length.
            let s2 = s * s;
            let s3 = s2 * s;
            let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
            let h10 = s3 - 2.0 * s2 + s;
            let h01 = -2.0 * s3 + 3.0 * s2;
            let h11 = s3 - s2;
            a.value * h00 + a.out_tangent * (h10 * dt) + b.value * h01 + b.in_tangent * (h11 * dt)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn curve_empty_is_refused() {
        let err = FloatCurve::new(vec![]).unwrap_err();
        assert_eq!(err.kind, CurveErrorKind::Empty);
    }

    #[test]
    fn curve_names_bad_key_index() {
        let keys = vec![
            Key::linear(0.0, 1.0),
            Key::linear(1.0, 2.0),
            Key::linear(0.5, 3.0),
        ];
        let err = FloatCurve::new(keys).unwrap_err();
        assert_eq!((err.kind, err.key_index), (CurveErrorKind::Unsorted, 2));
        let keys = vec![Key::linear(0.0, 1.0), Key::linear(0.0, 2.0)];
        assert_eq!(
            FloatCurve::new(keys).unwrap_err().kind,
            CurveErrorKind::DuplicateTime
        );
        let keys = vec![Key::linear(0.0, 1.0), Key::linear(1.0, f32::NAN)];
        let err = FloatCurve::new(keys).unwrap_err();
        assert_eq!(
            (err.kind, err.key_index),
            (CurveErrorKind::NonFiniteValue, 1)
        );
        let keys = vec![Key::linear(f32::INFINITY, 1.0)];
        assert_eq!(
            FloatCurve::new(keys).unwrap_err().kind,
            CurveErrorKind::NonFiniteTime
        );
        let keys = vec![Key::cubic(
            0.0,
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::new(0.0, f32::NAN, 0.0),
        )];
        assert_eq!(
            Vec3Curve::new(keys).unwrap_err().kind,
            CurveErrorKind::NonFiniteTangent
        );
    }

    #[test]
    fn curve_constant_holds_until_next_key() {
        let c = FloatCurve::new(vec![Key::constant(0.0, 1.0), Key::constant(1.0, 5.0)]).unwrap();
        assert_eq!(c.sample(0.999), Some(1.0));
        assert_eq!(c.sample(1.0), Some(5.0));
    }

    #[test]
    fn curve_cubic_matches_hermite_endpoints_and_tangents() {
        // p(t) = t³ on [0, 1]: p'(0) = 0, p'(1) = 3; Hermite reproduces cubics exactly.
        let c = FloatCurve::new(vec![
            Key::cubic(0.0, 0.0, 0.0, 0.0),
            Key::cubic(1.0, 1.0, 3.0, 0.0),
        ])
        .unwrap();
        for i in 0..=10 {
            let t = i as f32 / 10.0;
            assert!((c.sample_clamped(t) - t * t * t).abs() < 1e-6, "t = {t}");
        }
        // Scaled domain: p(t) = (t/2)³ · 8 on [0, 2], derivative 12·(t/2)²/2 → 6 at t = 2.
        let c = FloatCurve::new(vec![
            Key::cubic(0.0, 0.0, 0.0, 0.0),
            Key::cubic(2.0, 8.0, 12.0, 0.0),
        ])
        .unwrap();
        assert!((c.sample_clamped(1.0) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn curve_clamped_and_nan_time() {
        let c = Vec3Curve::new(vec![Key::linear(1.0, Vec3::X), Key::linear(2.0, Vec3::Y)]).unwrap();
        assert_eq!(c.sample_clamped(-5.0), Vec3::X);
        assert_eq!(c.sample_clamped(50.0), Vec3::Y);
        assert_eq!(c.sample(f32::NAN), None);
        assert_eq!(c.sample_clamped(f32::NAN), Vec3::X);
        assert_eq!(c.sample_looping(f32::NAN), Vec3::X);
    }

    #[test]
    fn curve_looping_wraps_negative_and_large_times() {
        let c = FloatCurve::new(vec![Key::linear(0.0, 0.0), Key::linear(1.0, 1.0)]).unwrap();
        assert!((c.sample_looping(-0.25) - 0.75).abs() < 1e-6);
        assert!((c.sample_looping(10.25) - 0.25).abs() < 1e-5);
        assert_eq!(FloatCurve::constant(3.0).sample_looping(7.0), 3.0);
    }
}
