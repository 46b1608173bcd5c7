//! PNG plots of a run pair: a small PNG writer over `miniz_oxide`'s deflate.
//!
//! Two panels over time: the pelvis height (top) and the feet (bottom: each sole's height and the
//! ground under it). Reactive is drawn in warm colours, predictive in cool ones, the ground in
//! grey: left sole reactive orange / predictive blue, right sole reactive magenta / predictive
//! green, pelvis reactive red / predictive navy.

use std::path::Path;

use predict_core::config::PredictConfig;
use predict_core::terrain::Terrain;

use crate::sim::{Run, ground_height};

const W: usize = 960;
const H: usize = 540;
const MARGIN: usize = 24;

struct Canvas {
    px: Vec<[u8; 3]>,
}

impl Canvas {
    fn new() -> Self {
        Self {
            px: vec![[255, 255, 255]; W * H],
        }
    }

    fn dot(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < W && (y as usize) < H {
            self.px[y as usize * W + x as usize] = c;
        }
    }

    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), c: [u8; 3]) {
        let steps = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as i64).max(1);
        for k in 0..=steps {
            let s = k as f64 / steps as f64;
            let (x, y) = (
                (x0 + (x1 - x0) * s).round() as i64,
                (y0 + (y1 - y0) * s).round() as i64,
            );
            self.dot(x, y, c);
            self.dot(x, y + 1, c);
        }
    }

    fn frame(&mut self, top: usize, bottom: usize) {
        let grey = [160, 160, 160];
        for x in MARGIN..W - MARGIN {
            self.dot(x as i64, top as i64, grey);
            self.dot(x as i64, bottom as i64, grey);
        }
        for y in top..=bottom {
            self.dot(MARGIN as i64, y as i64, grey);
            self.dot((W - MARGIN) as i64, y as i64, grey);
        }
    }

    fn png(&self) -> Vec<u8> {
        let mut raw = Vec::with_capacity(H * (W * 3 + 1));
        for row in self.px.chunks(W) {
            raw.push(0); // no filter
            for p in row {
                raw.extend_from_slice(p);
            }
        }
        let mut out = Vec::new();
        out.extend_from_slice(&[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]);
        let mut ihdr = Vec::new();
        ihdr.extend_from_slice(&(W as u32).to_be_bytes());
        ihdr.extend_from_slice(&(H as u32).to_be_bytes());
        ihdr.extend_from_slice(&[8, 2, 0, 0, 0]); // 8-bit RGB
        chunk(&mut out, b"IHDR", &ihdr);
        chunk(
            &mut out,
            b"IDAT",
            &miniz_oxide::deflate::compress_to_vec_zlib(&raw, 6),
        );
        chunk(&mut out, b"IEND", &[]);
        out
    }
}

fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// A curve to draw: `(time, value)` points and a colour.
type Series = (Vec<(f64, f64)>, [u8; 3]);

/// Draws `series` (time, value) into the panel `[top, bottom]`, all panels sharing `t_max`.
fn panel(c: &mut Canvas, top: usize, bottom: usize, t_max: f64, series: &[Series]) {
    c.frame(top, bottom);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (s, _) in series {
        for &(_, v) in s {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return;
    }
    let pad = ((hi - lo) * 0.08).max(0.01);
    let (lo, hi) = (lo - pad, hi + pad);
    let x = |t: f64| MARGIN as f64 + t / t_max * (W - 2 * MARGIN) as f64;
    let y = |v: f64| bottom as f64 - (v - lo) / (hi - lo) * (bottom - top) as f64;
    for (s, colour) in series {
        for w in s.windows(2) {
            c.line((x(w[0].0), y(w[0].1)), (x(w[1].0), y(w[1].1)), *colour);
        }
    }
}

/// Writes the plot of a reactive and a predictive run of one scenario to `path` (PNG).
///
/// # Errors
/// The I/O error, with the file.
pub fn write_plot<T: Terrain + ?Sized>(
    path: &Path,
    terrain: &T,
    reactive: &Run,
    predictive: &Run,
    config: &PredictConfig,
) -> Result<(), String> {
    let mut c = Canvas::new();
    let t_max = f64::from(reactive.frames.last().map_or(1.0, |f| f.time)).max(1e-3);
    let series = |run: &Run, f: &dyn Fn(&crate::sim::Frame) -> f32| -> Vec<(f64, f64)> {
        run.frames
            .iter()
            .map(|fr| (f64::from(fr.time), f64::from(f(fr))))
            .collect()
    };
    let pelvis = [
        (series(reactive, &|f| f.pelvis), [220, 40, 40]),
        (series(predictive, &|f| f.pelvis), [20, 30, 120]),
    ];
    panel(&mut c, MARGIN, H / 3, t_max, &pelvis);
    let fh = config.foot_height_modify;
    let sole = |run: &Run, side: usize| series(run, &|f| f.feet[side].ankle.y - fh);
    let ground = |side: usize| {
        series(predictive, &|f| {
            let a = f.feet[side].raw_ankle;
            ground_height(terrain, a.x, a.z).unwrap_or(f32::NAN)
        })
        .into_iter()
        .filter(|(_, v)| v.is_finite())
        .collect::<Vec<_>>()
    };
    let feet = [
        (ground(0), [170, 170, 170]),
        (ground(1), [200, 200, 200]),
        (sole(reactive, 0), [240, 140, 20]),
        (sole(reactive, 1), [210, 40, 180]),
        (sole(predictive, 0), [30, 90, 230]),
        (sole(predictive, 1), [20, 160, 90]),
    ];
    panel(&mut c, H / 3 + MARGIN, H - MARGIN, t_max, &feet);
    let tmp = path.with_extension("png.tmp");
    std::fs::write(&tmp, c.png())
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("{}: {e}", path.display())
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_matches_the_png_iend_chunk() {
        assert_eq!(crc32(b"IEND"), 0xae42_6082);
    }

    #[test]
    fn png_has_signature_and_chunks() {
        let png = Canvas::new().png();
        assert_eq!(&png[..8], &[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]);
        assert_eq!(&png[12..16], b"IHDR");
        assert_eq!(&png[png.len() - 8..png.len() - 4], b"IEND");
    }
}
