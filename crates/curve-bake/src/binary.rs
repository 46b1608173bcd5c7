//! The compact binary clip format (`.clip.bin`): the same data as the JSON asset, little-endian,
//! about a tenth of the pretty JSON (the Fox walk: 6 KB against 69 KB), for shipping. Versioned
//! like the JSON (the clip's `schema_version`), validated on load like it.
//!
//! Layout: the magic `PFIKCLIP`, then `u32` format version (1), `u32` schema version, the name
//! (`u32` length + UTF-8), gait and direction (each `u8` length + their JSON name), the phases
//! (`f32` length, `u8` looping, `u8` feet, per foot `u32` swings of `f32` lift-off and `f32`
//! duration), per foot the ankle then the toe curve (`u32` keys, each `f32` time, `3×f32` value,
//! `u8` interpolation 0 constant / 1 linear / 2 cubic Hermite, and for cubic keys `3×f32` in- and
//! out-tangents), `u32` sync markers of `u8` foot and `f32` time, and `3×f32` root velocity.

use predict_core::clip::{Clip, Direction, FootCurves, Gait};
use predict_core::curve::{Interpolation, Key, Vec3Curve};
use predict_core::glam::Vec3;
use predict_core::phase::{FootSwing, PhaseCurves, SyncMarker};

const MAGIC: &[u8; 8] = b"PFIKCLIP";
const FORMAT: u32 = 1;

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
    fn curve(&mut self, c: &Vec3Curve) {
        self.u32(c.keys().len() as u32);
        for k in c.keys() {
            self.f32(k.time);
            self.vec3(k.value);
            match k.interpolation {
                Interpolation::Constant => self.u8(0),
                Interpolation::Linear => self.u8(1),
                Interpolation::CubicHermite => {
                    self.u8(2);
                    self.vec3(k.in_tangent);
                    self.vec3(k.out_tangent);
                }
            }
        }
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
    let name = |v: serde_json::Value| v.as_str().unwrap_or_default().to_string();
    w.short(&name(serde_json::to_value(clip.gait).expect("gait")));
    w.short(&name(
        serde_json::to_value(clip.direction).expect("direction"),
    ));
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
    w.0
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(format!("truncated at byte {} (wanted {n} more)", self.at));
        };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f32(&mut self) -> Result<f32, String> {
        let at = self.at;
        let b = self.take(4)?;
        let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("byte {at}: a value is not finite"))
        }
    }
    fn vec3(&mut self) -> Result<Vec3, String> {
        Ok(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }
    /// A count, refused when it could not fit in what is left (at `size` bytes per element).
    fn count(&mut self, size: usize) -> Result<usize, String> {
        let at = self.at;
        let n = self.u32()? as usize;
        if n.saturating_mul(size) > self.bytes.len() - self.at {
            return Err(format!("byte {at}: a count of {n} runs past the end"));
        }
        Ok(n)
    }
    fn text(&mut self, n: usize) -> Result<String, String> {
        let at = self.at;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| format!("byte {at}: not UTF-8"))
    }
    fn curve(&mut self) -> Result<Vec3Curve, String> {
        let n = self.count(17)?;
        let mut keys = Vec::with_capacity(n);
        for _ in 0..n {
            let (time, value) = (self.f32()?, self.vec3()?);
            let at = self.at;
            let key = match self.u8()? {
                0 => Key::constant(time, value),
                1 => Key::linear(time, value),
                2 => {
                    let (i, o) = (self.vec3()?, self.vec3()?);
                    Key {
                        time,
                        value,
                        interpolation: Interpolation::CubicHermite,
                        in_tangent: i,
                        out_tangent: o,
                    }
                }
                other => return Err(format!("byte {at}: unknown interpolation {other}")),
            };
            keys.push(key);
        }
        Vec3Curve::new(keys).map_err(|e| e.to_string())
    }
}

/// Decodes and validates a binary clip.
///
/// # Errors
/// A message naming the byte offset of a truncated, malformed or non-finite field, or what
/// validation refused.
pub fn decode(bytes: &[u8]) -> Result<Clip, String> {
    if !is_binary(bytes) {
        return Err("not a binary clip (no PFIKCLIP magic)".into());
    }
    let mut r = Reader { bytes, at: 8 };
    let format = r.u32()?;
    if format != FORMAT {
        return Err(format!("binary format {format}; this build reads {FORMAT}"));
    }
    let schema_version = r.u32()?;
    let n = r.count(1)?;
    let name = r.text(n)?;
    let mut short = |what: &str| -> Result<serde_json::Value, String> {
        let n = usize::from(r.u8()?);
        r.text(n)
            .map(serde_json::Value::String)
            .map_err(|e| format!("{what}: {e}"))
    };
    let gait: Gait = serde_json::from_value(short("gait")?).map_err(|e| format!("gait: {e}"))?;
    let direction: Direction =
        serde_json::from_value(short("direction")?).map_err(|e| format!("direction: {e}"))?;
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
    let phases = PhaseCurves::new(length, looping, swings).map_err(|e| e.to_string())?;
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
    if r.at != bytes.len() {
        return Err(format!("{} bytes after the clip's end", bytes.len() - r.at));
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
    };
    clip.validate().map_err(|e| e.to_string())?;
    Ok(clip)
}
