use core::fmt;

/// Why a set of foot phases was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum PhaseError {
    /// The clip length is not a positive finite number.
    BadLength(f32),
    /// No feet were given.
    NoFeet,
    /// More feet than [`MAX_FEET`](super::MAX_FEET).
    TooManyFeet(usize),
    /// A swing's lift-off time is non-finite or outside `[0, length)`.
    BadLiftOff {
        /// Foot index.
        foot: usize,
        /// Swing index within the foot.
        swing: usize,
    },
    /// A swing's duration is non-finite, not positive, or leaves no stance in the clip.
    BadDuration {
        /// Foot index.
        foot: usize,
        /// Swing index within the foot.
        swing: usize,
    },
    /// Two swings of one foot overlap or are out of order.
    Overlap {
        /// Foot index.
        foot: usize,
        /// Index of the later of the two swings.
        swing: usize,
    },
    /// A placement fraction or offset is not finite, or the swing fraction is not in `(0, 1)`.
    BadPlacement {
        /// Foot index (0 for the swing fraction).
        foot: usize,
    },
    /// A foot has no sync marker, but the placement rule needs one.
    MissingMarker {
        /// Foot index.
        foot: usize,
    },
    /// Sync markers break rule (a): the feet's markers are not half a clip apart.
    MarkersNotAlternating {
        /// Time between the two markers, as a fraction of the clip.
        spacing_fraction: f32,
    },
}

impl fmt::Display for PhaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::BadLength(l) => write!(
                f,
                "clip length {l} is not a positive finite number of seconds"
            ),
            Self::NoFeet => f.write_str("no feet given"),
            Self::TooManyFeet(n) => write!(
                f,
                "{n} feet given, at most {} are supported",
                super::MAX_FEET
            ),
            Self::BadLiftOff { foot, swing } => {
                write!(
                    f,
                    "foot {foot} swing {swing}: lift-off time is not finite or outside the clip"
                )
            }
            Self::BadDuration { foot, swing } => write!(
                f,
                "foot {foot} swing {swing}: duration is not positive and finite, or leaves the foot no stance"
            ),
            Self::Overlap { foot, swing } => {
                write!(
                    f,
                    "foot {foot} swing {swing}: overlaps the previous swing or is out of order"
                )
            }
            Self::BadPlacement { foot } => {
                write!(
                    f,
                    "foot {foot}: placement fraction or offset is not finite, or swing fraction not in (0, 1)"
                )
            }
            Self::MissingMarker { foot } => write!(f, "foot {foot} has no sync marker"),
            Self::MarkersNotAlternating { spacing_fraction } => write!(
                f,
                "sync markers are {:.1} % of the clip apart; rule (a) needs 50 %",
                spacing_fraction * 100.0
            ),
        }
    }
}

impl core::error::Error for PhaseError {}
