//! PNG plots of a run pair: a small PNG writer over `miniz_oxide`'s deflate.
//!
//! Two panels over time, with titles and labelled height and time axes: the pelvis height (top)
//! and the feet (bottom: each sole's height and the ground under it). Reactive is drawn in warm colours, predictive in cool ones, the ground in
//! grey: left sole reactive orange / predictive blue, right sole reactive magenta / predictive
//! green, pelvis reactive red / predictive navy.

use std::path::Path;

use predict_core::terrain::Terrain;

use crate::sim::{Run, ground_height};

const W: usize = 960;
const H: usize = 540;
const MARGIN: usize = 24;
/// Room left of the panels for the height labels.
const LEFT: usize = 64;
/// Room below the lower panel for the time labels.
const BOTTOM: usize = 40;

/// A 5×7 pixel font for the labels: digits, `.`, `-`, `,`, space and the lowercase letters the
/// axis titles use. Each glyph is seven rows, the high five bits of each byte, left to right.
const FONT: &[(char, [u8; 7])] = &[
    ('0', [0x70, 0x88, 0x98, 0xA8, 0xC8, 0x88, 0x70]),
    ('1', [0x20, 0x60, 0x20, 0x20, 0x20, 0x20, 0x70]),
    ('2', [0x70, 0x88, 0x08, 0x10, 0x20, 0x40, 0xF8]),
    ('3', [0xF8, 0x10, 0x20, 0x10, 0x08, 0x88, 0x70]),
    ('4', [0x10, 0x30, 0x50, 0x90, 0xF8, 0x10, 0x10]),
    ('5', [0xF8, 0x80, 0xF0, 0x08, 0x08, 0x88, 0x70]),
    ('6', [0x30, 0x40, 0x80, 0xF0, 0x88, 0x88, 0x70]),
    ('7', [0xF8, 0x08, 0x10, 0x20, 0x40, 0x40, 0x40]),
    ('8', [0x70, 0x88, 0x88, 0x70, 0x88, 0x88, 0x70]),
    ('9', [0x70, 0x88, 0x88, 0x78, 0x08, 0x10, 0x60]),
    ('.', [0x00, 0x00, 0x00, 0x00, 0x00, 0x60, 0x60]),
    ('-', [0x00, 0x00, 0x00, 0xF8, 0x00, 0x00, 0x00]),
    (',', [0x00, 0x00, 0x00, 0x00, 0x60, 0x20, 0x40]),
    (' ', [0x00; 7]),
    ('a', [0x00, 0x00, 0x70, 0x08, 0x78, 0x88, 0x78]),
    ('c', [0x00, 0x00, 0x70, 0x80, 0x80, 0x88, 0x70]),
    ('d', [0x08, 0x08, 0x68, 0x98, 0x88, 0x88, 0x78]),
    ('e', [0x00, 0x00, 0x70, 0x88, 0xF8, 0x80, 0x70]),
    ('g', [0x00, 0x78, 0x88, 0x88, 0x78, 0x08, 0x70]),
    ('h', [0x80, 0x80, 0xB0, 0xC8, 0x88, 0x88, 0x88]),
    ('i', [0x20, 0x00, 0x60, 0x20, 0x20, 0x20, 0x70]),
    ('l', [0x60, 0x20, 0x20, 0x20, 0x20, 0x20, 0x70]),
    ('m', [0x00, 0x00, 0xD0, 0xA8, 0xA8, 0x88, 0x88]),
    ('n', [0x00, 0x00, 0xB0, 0xC8, 0x88, 0x88, 0x88]),
    ('o', [0x00, 0x00, 0x70, 0x88, 0x88, 0x88, 0x70]),
    ('p', [0x00, 0x00, 0xF0, 0x88, 0xF0, 0x80, 0x80]),
    ('r', [0x00, 0x00, 0xB0, 0xC8, 0x80, 0x80, 0x80]),
    ('s', [0x00, 0x00, 0x70, 0x80, 0x70, 0x08, 0xF0]),
    ('t', [0x40, 0x40, 0xE0, 0x40, 0x40, 0x48, 0x30]),
    ('u', [0x00, 0x00, 0x88, 0x88, 0x88, 0x98, 0x68]),
    ('v', [0x00, 0x00, 0x88, 0x88, 0x88, 0x50, 0x20]),
];

/// A tick step of 1, 2 or 5 × 10ⁿ that gives about `count` ticks over `range`.
fn nice_step(range: f64, count: f64) -> f64 {
    let raw = (range / count).max(1e-9);
    let p = 10f64.powf(raw.log10().floor());
    let f = raw / p;
    p * if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    }
}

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
        for x in LEFT..W - MARGIN {
            self.dot(x as i64, top as i64, grey);
            self.dot(x as i64, bottom as i64, grey);
        }
        for y in top..=bottom {
            self.dot(LEFT as i64, y as i64, grey);
            self.dot((W - MARGIN) as i64, y as i64, grey);
        }
    }

    /// Writes `text` with its top-left corner at `(x, y)`, each font pixel 2×2 (characters
    /// without a glyph are skipped); returns the width drawn.
    fn text(&mut self, x: i64, y: i64, text: &str, c: [u8; 3]) -> i64 {
        let mut cx = x;
        for ch in text.chars() {
            if let Some((_, rows)) = FONT.iter().find(|(g, _)| *g == ch) {
                for (ry, row) in rows.iter().enumerate() {
                    for rx in 0..5 {
                        if row & (0x80 >> rx) != 0 {
                            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                                self.dot(cx + 2 * rx + dx, y + 2 * ry as i64 + dy, c);
                            }
                        }
                    }
                }
            }
            cx += 12;
        }
        cx - x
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

/// Draws `series` (time, value) into the panel `[top, bottom]`, all panels sharing `t_max`, with
/// its title, height ticks on the left and, when `time_axis`, time ticks below it.
fn panel(
    c: &mut Canvas,
    (top, bottom): (usize, usize),
    t_max: f64,
    series: &[Series],
    title: &str,
    time_axis: bool,
) {
    let ink = [70, 70, 70];
    c.frame(top, bottom);
    c.text(LEFT as i64 + 8, top as i64 + 6, title, ink);
    let x = |t: f64| LEFT as f64 + t / t_max * (W - LEFT - MARGIN) as f64;
    if time_axis {
        let step = nice_step(t_max, 8.0);
        let mut t = 0.0;
        while t <= t_max + 1e-9 {
            let px = x(t).round() as i64;
            for d in 0..5 {
                c.dot(px, bottom as i64 + d, ink);
            }
            let label = format!("{t}");
            c.text(px - 6 * label.len() as i64, bottom as i64 + 8, &label, ink);
            t += step;
        }
        c.text((W - MARGIN) as i64 - 84, bottom as i64 + 24, "time, s", ink);
    }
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
    let y = |v: f64| bottom as f64 - (v - lo) / (hi - lo) * (bottom - top) as f64;
    let step = nice_step(hi - lo, 4.0);
    let decimals = if step >= 1.0 {
        0
    } else if step >= 0.1 {
        1
    } else {
        2
    };
    let mut v = (lo / step).ceil() * step;
    while v <= hi {
        let py = y(v).round() as i64;
        for d in 0..5 {
            c.dot(LEFT as i64 - d, py, ink);
        }
        let label = format!("{:.*}", decimals, if v.abs() < 1e-9 { 0.0 } else { v });
        c.text(
            LEFT as i64 - 8 - 12 * label.len() as i64,
            py - 7,
            &label,
            ink,
        );
        v += step;
    }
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
    panel(
        &mut c,
        (MARGIN, H / 3),
        t_max,
        &pelvis,
        "pelvis height, m",
        false,
    );
    let sole =
        |run: &Run, side: usize| series(run, &|f| f.feet[side].ankle.y - f.feet[side].foot_height);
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
    panel(
        &mut c,
        (H / 3 + MARGIN, H - BOTTOM),
        t_max,
        &feet,
        "sole and ground height, m",
        true,
    );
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
    fn every_label_character_has_a_glyph_and_ticks_are_round() {
        for text in [
            "pelvis height, m",
            "sole and ground height, m",
            "time, s",
            "-0.25 1.5",
        ] {
            for ch in text.chars() {
                assert!(FONT.iter().any(|(g, _)| *g == ch), "no glyph for {ch:?}");
            }
        }
        let mut c = Canvas::new();
        assert_eq!(c.text(0, 0, "12", [0, 0, 0]), 24);
        assert!(c.px.contains(&[0, 0, 0]));
        assert_eq!(nice_step(1.7, 4.0), 0.5);
        assert_eq!(nice_step(8.0, 8.0), 1.0);
        assert_eq!(nice_step(0.3, 4.0), 0.1);
    }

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
