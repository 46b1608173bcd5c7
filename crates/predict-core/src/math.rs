//! The one place that picks float functions: `std` when it is there, `libm` otherwise.
//!
//! The rest of the crate calls these, so a `no_std` build never reaches for `std`.

#[cfg(feature = "std")]
mod imp {
    #[inline]
    pub(crate) fn floor(x: f32) -> f32 {
        x.floor()
    }
    #[inline]
    pub(crate) fn sqrt(x: f32) -> f32 {
        x.sqrt()
    }
    #[inline]
    pub(crate) fn ceil(x: f32) -> f32 {
        x.ceil()
    }
    #[inline]
    pub(crate) fn sin(x: f32) -> f32 {
        x.sin()
    }
    #[inline]
    pub(crate) fn cos(x: f32) -> f32 {
        x.cos()
    }
    #[inline]
    pub(crate) fn atan2(y: f32, x: f32) -> f32 {
        y.atan2(x)
    }
    #[inline]
    pub(crate) fn exp(x: f32) -> f32 {
        x.exp()
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    #[inline]
    pub(crate) fn floor(x: f32) -> f32 {
        libm::floorf(x)
    }
    #[inline]
    pub(crate) fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    #[inline]
    pub(crate) fn ceil(x: f32) -> f32 {
        libm::ceilf(x)
    }
    #[inline]
    pub(crate) fn sin(x: f32) -> f32 {
        libm::sinf(x)
    }
    #[inline]
    pub(crate) fn cos(x: f32) -> f32 {
        libm::cosf(x)
    }
    #[inline]
    pub(crate) fn atan2(y: f32, x: f32) -> f32 {
        libm::atan2f(y, x)
    }
    #[inline]
    pub(crate) fn exp(x: f32) -> f32 {
        libm::expf(x)
    }
}

pub(crate) use imp::{atan2, ceil, cos, exp, floor, sin, sqrt};

/// `acos` of `x` clamped to `[-1, 1]`, via `atan2` so both float backends agree.
#[inline]
pub(crate) fn acos_clamped(x: f32) -> f32 {
    let x = x.clamp(-1.0, 1.0);
    atan2(sqrt((1.0 - x * x).max(0.0)), x)
}

/// `x` wrapped into `[0, period)`. For valid results `period` must be positive and finite.
///
/// A time a period or less out (a clip time, or one clip time less another) takes no division:
/// the per-frame phase lookups wrap several such times.
#[inline]
pub(crate) fn wrap(x: f32, period: f32) -> f32 {
    let r = if x >= 0.0 && x < period {
        x
    } else if x < 0.0 && x >= -period {
        x + period
    } else {
        x - period * floor(x / period)
    };
    // Rounding can give exactly `period` for tiny negative `x`.
    if r >= period || r < 0.0 { 0.0 } else { r }
}

/// The smaller of `a` and `b`, for numbers known not to be NaN (a terrain's validated
/// corners, a query's own arithmetic): one instruction where `f32::min`, which must pass over a
/// NaN, takes five. Of equal values (`-0.0` and `0.0`) it returns `b`.
#[inline(always)]
pub(crate) fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// The larger of `a` and `b`, for numbers known not to be NaN (as [`min`]).
#[inline(always)]
pub(crate) fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The division the fast paths skip, for comparison.
    fn wrap_by_floor(x: f32, period: f32) -> f32 {
        let r = x - period * floor(x / period);
        if r >= period || r < 0.0 { 0.0 } else { r }
    }

    #[test]
    fn wrap_lands_in_the_period_and_matches_the_division() {
        let period = 1.1f32;
        let mut x = -3.5f32;
        while x < 3.5 {
            let r = wrap(x, period);
            assert!((0.0..period).contains(&r), "wrap({x}) = {r}");
            assert_eq!(r, wrap_by_floor(x, period), "wrap({x})");
            x += 0.0137;
        }
        // The edges: a whole period back is 0, a period on wraps to 0, a tiny negative time
        // whose sum rounds to the period gives 0.
        assert_eq!(wrap(-period, period), 0.0);
        assert_eq!(wrap(period, period), 0.0);
        assert_eq!(wrap(0.0, period), 0.0);
        assert_eq!(wrap(-1e-9, period), 0.0);
        assert_eq!(wrap(-0.1, period), -0.1 + period);
        assert_eq!(
            wrap(2.0 * period + 0.25, period),
            wrap_by_floor(2.0 * period + 0.25, period)
        );
    }
}
