//! The compact binary clip format (`.clip.bin`, written by `curve-bake bake --binary`): the same data as the JSON asset, little-endian,
//! about a tenth of the pretty JSON (the Fox walk: 6 KB against 69 KB), for shipping. Versioned
//! like the JSON (the clip's `schema_version`), validated on load like it.
//!
//! Layout: the magic `PFIKCLIP`, then `u32` format version (1), `u32` schema version, the name
//! (`u32` length + UTF-8), gait and direction (each `u8` length + their JSON name), the phases
//! (`f32` length, `u8` looping, `u8` feet, per foot `u32` swings of `f32` lift-off and `f32`
//! duration), per foot the ankle then the toe curve (`u32` keys, each `f32` time, `3×f32` value,
//! `u8` interpolation 0 constant / 1 linear / 2 cubic Hermite, and for cubic keys `3×f32` in- and
//! out-tangents), `u32` sync markers of `u8` foot and `f32` time, `3×f32` root velocity, then the
//! root motion: its translation curve as the foot curves, its yaw and height curves the same
//! with `f32` values and tangents.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;

use glam::Vec3;

use super::{Clip, ClipError, Direction, FootCurves, Gait, RootMotion};
use crate::curve::{CurveError, CurveValue, FloatCurve, Interpolation, Key, Vec3Curve};
use crate::phase::{FootSwing, PhaseCurves, PhaseError, SyncMarker};

const MAGIC: &[u8; 8] = b"PFIKCLIP";
/// Format 2 added the root motion (clip schema 2).
const FORMAT: u32 = 2;

/// Why bytes are not a binary clip. Each error but the last names the byte offset where
/// reading stopped.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum BinaryClipError {
    /// The bytes do not start with the `PFIKCLIP` magic.
    NotBinary,
    /// A format version this build does not read.
    Format {
        /// Version found.
        found: u32,
    },
    /// The bytes end inside a field.
    Truncated {
        /// Offset of the field.
        at: usize,
        /// Bytes the field still needed.
        wanted: usize,
    },
    /// A count larger than the bytes that are left could hold.
    Count {
        /// Offset of the count.
        at: usize,
        /// The count.
        count: u32,
    },
    /// A float is NaN or infinite.
    NonFinite {
        /// Offset of the float.
        at: usize,
    },
    /// A name is not UTF-8.
    NotUtf8 {
        /// Offset of the text.
        at: usize,
    },
    /// A gait, direction or interpolation this build does not know.
    Unknown {
        /// Offset of the field.
        at: usize,
        /// Which field.
        field: &'static str,
    },
    /// A curve's keys are refused (not finite or not in time order).
    Curve {
        /// Offset of the curve.
        at: usize,
        /// Why.
        error: CurveError,
    },
    /// The foot phases are refused.
    Phases(PhaseError),
    /// Bytes follow the clip's end.
    Trailing {
        /// How many.
        count: usize,
    },
    /// The clip read is not valid ([`Clip::validate`]).
    Clip(ClipError),
}

impl fmt::Display for BinaryClipError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotBinary => f.write_str("not a binary clip (no PFIKCLIP magic)"),
            Self::Format { found } => write!(
                f,
                "binary clip format {found}; this build reads {FORMAT}: bake the clip again \
                 with this version of curve-bake"
            ),
            Self::Truncated { at, wanted } => {
                write!(f, "truncated at byte {at} (wanted {wanted} more)")
            }
            Self::Count { at, count } => {
                write!(f, "byte {at}: a count of {count} runs past the end")
            }
            Self::NonFinite { at } => write!(f, "byte {at}: a value is not finite"),
            Self::NotUtf8 { at } => write!(f, "byte {at}: not UTF-8"),
            Self::Unknown { at, field } => write!(f, "byte {at}: unknown {field}"),
            Self::Curve { at, error } => write!(f, "byte {at}: curve: {error}"),
            Self::Phases(e) => write!(f, "phases: {e}"),
            Self::Trailing { count } => write!(f, "{count} bytes after the clip's end"),
            Self::Clip(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for BinaryClipError {}

/// Whether `bytes` start like a binary clip.
#[must_use]
pub fn is_binary(bytes: &[u8]) -> bool {
    bytes.starts_with(MAGIC)
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f32(&mut self, v: f32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn vec3(&mut self, v: Vec3) {
        for c in v.to_array() {
            self.f32(c);
        }
    }
    fn short(&mut self, s: &str) {
        self.u8(s.len() as u8);
        self.0.extend_from_slice(s.as_bytes());
    }
    fn curve<T: Value>(&mut self, c: &crate::curve::Curve<T>) {
        self.u32(c.keys().len() as u32);
        for k in c.keys() {
            self.f32(k.time);
            k.value.write(self);
            match k.interpolation {
                Interpolation::Constant => self.u8(0),
                Interpolation::Linear => self.u8(1),
                Interpolation::CubicHermite => {
                    self.u8(2);
                    k.in_tangent.write(self);
                    k.out_tangent.write(self);
                }
            }
        }
    }
}

/// A curve value as the format stores it: its floats in order.
trait Value: CurveValue {
    /// Bytes of one value.
    const SIZE: usize;
    fn write(self, w: &mut Writer);
    fn read(r: &mut Reader<'_>) -> Result<Self, BinaryClipError>;
}

impl Value for f32 {
    const SIZE: usize = 4;
    fn write(self, w: &mut Writer) {
        w.f32(self);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, BinaryClipError> {
        r.f32()
    }
}

impl Value for Vec3 {
    const SIZE: usize = 12;
    fn write(self, w: &mut Writer) {
        w.vec3(self);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, BinaryClipError> {
        r.vec3()
    }
}

/// The gait's name in the JSON and binary formats.
const fn gait_name(gait: Gait) -> &'static str {
    match gait {
        Gait::Idle => "idle",
        Gait::Walk => "walk",
        Gait::Run => "run",
        Gait::Sprint => "sprint",
    }
}

/// The clip as binary bytes.
#[must_use]
pub fn encode(clip: &Clip) -> Vec<u8> {
    let mut w = Writer(Vec::new());
    w.0.extend_from_slice(MAGIC);
    w.u32(FORMAT);
    w.u32(clip.schema_version);
    w.u32(clip.name.len() as u32);
    w.0.extend_from_slice(clip.name.as_bytes());
    w.short(gait_name(clip.gait));
    w.short(clip.direction.suffix());
    let p = &clip.phases;
    w.f32(p.length());
    w.u8(u8::from(p.is_looping()));
    w.u8(p.foot_count() as u8);
    for f in 0..p.foot_count() {
        w.u32(p.swings(f).len() as u32);
        for s in p.swings(f) {
            w.f32(s.lift_off);
            w.f32(s.duration);
        }
    }
    for foot in &clip.feet {
        w.curve(&foot.ankle_root_space);
        w.curve(&foot.toe_root_space);
    }
    w.u32(clip.sync_markers.len() as u32);
    for m in &clip.sync_markers {
        w.u8(m.foot as u8);
        w.f32(m.time);
    }
    w.vec3(clip.root_velocity);
    let m = &clip.root_motion;
    w.curve(&m.translation);
    w.curve(&m.yaw);
    w.curve(&m.height);
    w.0
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], BinaryClipError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(BinaryClipError::Truncated {
                at: self.at,
                wanted: n,
            });
        };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, BinaryClipError> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, BinaryClipError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f32(&mut self) -> Result<f32, BinaryClipError> {
        let at = self.at;
        let b = self.take(4)?;
        let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(BinaryClipError::NonFinite { at })
        }
    }
    fn vec3(&mut self) -> Result<Vec3, BinaryClipError> {
        Ok(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }
    /// A count, refused when it could not fit in what is left (at `size` bytes per element).
    fn count(&mut self, size: usize) -> Result<usize, BinaryClipError> {
        let at = self.at;
        let count = self.u32()?;
        let n = count as usize;
        if n.saturating_mul(size) > self.bytes.len() - self.at {
            return Err(BinaryClipError::Count { at, count });
        }
        Ok(n)
    }
    fn text(&mut self, n: usize) -> Result<String, BinaryClipError> {
        let at = self.at;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| BinaryClipError::NotUtf8 { at })
    }
    fn short(&mut self) -> Result<(usize, String), BinaryClipError> {
        let n = usize::from(self.u8()?);
        let at = self.at;
        Ok((at, self.text(n)?))
    }
    fn curve<T: Value>(&mut self) -> Result<crate::curve::Curve<T>, BinaryClipError> {
        let start = self.at;
        // A key is at least its time, value and interpolation byte.
        let n = self.count(4 + T::SIZE + 1)?;
        let mut keys = Vec::with_capacity(n);
        for _ in 0..n {
            let (time, value) = (self.f32()?, T::read(self)?);
            let at = self.at;
            let key = match self.u8()? {
                0 => Key::constant(time, value),
                1 => Key::linear(time, value),
                2 => {
                    let (i, o) = (T::read(self)?, T::read(self)?);
                    Key {
                        time,
                        value,
                        interpolation: Interpolation::CubicHermite,
                        in_tangent: i,
                        out_tangent: o,
                    }
                }
                _ => {
                    return Err(BinaryClipError::Unknown {
                        at,
                        field: "interpolation",
                    });
                }
            };
            keys.push(key);
        }
        crate::curve::Curve::new(keys).map_err(|error| BinaryClipError::Curve { at: start, error })
    }
}

/// Decodes and validates a binary clip ([`Clip::from_binary`]).
///
/// # Errors
/// [`BinaryClipError`]: the byte offset of a truncated, malformed or non-finite field, or what
/// validation refused.
pub fn decode(bytes: &[u8]) -> Result<Clip, BinaryClipError> {
    if !is_binary(bytes) {
        return Err(BinaryClipError::NotBinary);
    }
    let mut r = Reader { bytes, at: 8 };
    let format = r.u32()?;
    if format != FORMAT {
        return Err(BinaryClipError::Format { found: format });
    }
    let schema_version = r.u32()?;
    if schema_version != super::CLIP_SCHEMA_VERSION {
        return Err(BinaryClipError::Clip(ClipError::SchemaVersion {
            found: schema_version,
        }));
    }
    let n = r.count(1)?;
    let name = r.text(n)?;
    let (at, text) = r.short()?;
    let gait = [Gait::Idle, Gait::Walk, Gait::Run, Gait::Sprint]
        .into_iter()
        .find(|&g| gait_name(g) == text)
        .ok_or(BinaryClipError::Unknown { at, field: "gait" })?;
    let (at, text) = r.short()?;
    let direction = Direction::ALL
        .into_iter()
        .find(|d| d.suffix() == text)
        .ok_or(BinaryClipError::Unknown {
            at,
            field: "direction",
        })?;
    let length = r.f32()?;
    let looping = r.u8()? != 0;
    let foot_count = usize::from(r.u8()?);
    let mut swings = Vec::with_capacity(foot_count);
    for _ in 0..foot_count {
        let n = r.count(8)?;
        let mut s = Vec::with_capacity(n);
        for _ in 0..n {
            s.push(FootSwing::new(r.f32()?, r.f32()?));
        }
        swings.push(s);
    }
    let phases = PhaseCurves::new(length, looping, swings).map_err(BinaryClipError::Phases)?;
    let mut feet = Vec::with_capacity(foot_count);
    for _ in 0..foot_count {
        feet.push(FootCurves {
            ankle_root_space: r.curve()?,
            toe_root_space: r.curve()?,
        });
    }
    let n = r.count(5)?;
    let mut sync_markers = Vec::with_capacity(n);
    for _ in 0..n {
        sync_markers.push(SyncMarker {
            foot: usize::from(r.u8()?),
            time: r.f32()?,
        });
    }
    let root_velocity = r.vec3()?;
    let translation: Vec3Curve = r.curve()?;
    let yaw: FloatCurve = r.curve()?;
    let height: FloatCurve = r.curve()?;
    if r.at != bytes.len() {
        return Err(BinaryClipError::Trailing {
            count: bytes.len() - r.at,
        });
    }
    let clip = Clip {
        schema_version,
        name,
        gait,
        direction,
        phases,
        feet,
        sync_markers,
        root_velocity,
        root_motion: RootMotion {
            translation,
            yaw,
            height,
        },
    };
    clip.validate().map_err(BinaryClipError::Clip)?;
    Ok(clip)
}
