use core::fmt;

/// Why a list of keys does not make a curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum CurveErrorKind {
    /// The curve has no keys.
    Empty,
    /// A key's time is NaN or infinite.
    NonFiniteTime,
    /// A key's value is NaN or infinite.
    NonFiniteValue,
    /// A key's tangent is NaN or infinite.
    NonFiniteTangent,
    /// A key's time is earlier than the previous key's.
    Unsorted,
    /// A key's time equals the previous key's.
    DuplicateTime,
}

/// A curve was refused: what is wrong, and at which key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CurveError {
    /// What is wrong.
    pub kind: CurveErrorKind,
    /// Index of the offending key (0 for [`CurveErrorKind::Empty`]).
    pub key_index: usize,
}

impl fmt::Display for CurveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.kind {
            CurveErrorKind::Empty => return f.write_str("curve has no keys"),
            CurveErrorKind::NonFiniteTime => "time is not finite",
            CurveErrorKind::NonFiniteValue => "value is not finite",
            CurveErrorKind::NonFiniteTangent => "tangent is not finite",
            CurveErrorKind::Unsorted => "time is earlier than the previous key's",
            CurveErrorKind::DuplicateTime => "time equals the previous key's",
        };
        write!(f, "curve key {}: {what}", self.key_index)
    }
}

impl core::error::Error for CurveError {}
