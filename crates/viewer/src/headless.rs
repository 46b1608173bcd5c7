//! Rendering without a window: step the simulation, draw every frame offscreen, time it, and save
//! the last one as a PNG.

use std::path::Path;
use std::time::Instant;

use crate::camera::{Orbit, follow_target};
use crate::draw::{self, Layers};
use crate::live::Live;
use crate::render::{Geometry, Gpu, SceneRenderer};

/// The result of a headless run.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The last frame, tightly packed RGBA rows, top row first.
    pub rgba: Vec<u8>,
    /// Wall time of every frame (simulation, geometry, render, GPU finished), milliseconds.
    pub frame_ms: Vec<f64>,
}

impl Rendered {
    /// Median, 95th percentile and maximum frame time, milliseconds.
    #[must_use]
    pub fn stats(&self) -> (f64, f64, f64) {
        let mut v = self.frame_ms.clone();
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            return (0.0, 0.0, 0.0);
        }
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        (at(0.5), at(0.95), v[v.len() - 1])
    }
}

/// Steps `live` `frames` times (at least once), drawing and rendering each frame at
/// `width × height`, and reads the last one back.
///
/// # Errors
/// A message when the GPU readback fails.
pub fn render(
    gpu: &Gpu,
    live: &mut Live,
    frames: u32,
    (width, height): (u32, u32),
    layers: Layers,
    orbit: Orbit,
) -> Result<Rendered, String> {
    let mut renderer = SceneRenderer::new(&gpu.device, width, height);
    let mesh = draw::terrain_mesh(&live.scene.vertices, &live.scene.triangles);
    renderer.set_terrain(&gpu.device, &gpu.queue, &mesh);
    let mut geometry = Geometry::default();
    let mut frame_ms = Vec::with_capacity(frames as usize);
    for k in 0..frames.max(1) {
        let start = Instant::now();
        if k > 0 {
            live.step();
        }
        draw::scene(&mut geometry, live, layers);
        let camera = orbit.view(follow_target(live.frame(live.main_side())));
        let submission = renderer.render(&gpu.device, &gpu.queue, &camera, &geometry);
        gpu.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(submission),
                timeout: None,
            })
            .map_err(|e| format!("GPU frame {k}: {e}"))?;
        frame_ms.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let rgba = renderer.read_rgba(&gpu.device, &gpu.queue)?;
    Ok(Rendered {
        width,
        height,
        rgba,
        frame_ms,
    })
}

/// Writes RGBA pixels as a PNG, atomically (temporary file, then rename).
///
/// # Errors
/// A message naming the file.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), String> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder
            .write_header()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        writer
            .write_image_data(rgba)
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let tmp = path.with_extension("png.tmp");
    std::fs::write(&tmp, &bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("cannot write {}: {e}", path.display())
        })
}

/// Reads a PNG as `(width, height, RGBA)`.
///
/// # Errors
/// A message naming the file when it is missing, not a PNG, or not 8-bit RGB/RGBA.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<u8>), String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut buf = vec![0; reader.output_buffer_size().unwrap_or(0)];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    buf.truncate(info.buffer_size());
    let rgba = match (info.color_type, info.bit_depth) {
        (png::ColorType::Rgba, png::BitDepth::Eight) => buf,
        (png::ColorType::Rgb, png::BitDepth::Eight) => buf
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        (c, d) => {
            return Err(format!(
                "{}: {c:?} at {d:?} bits; expected 8-bit RGB or RGBA",
                path.display()
            ));
        }
    };
    Ok((info.width, info.height, rgba))
}

/// How far two images of the same size are apart: the mean absolute channel difference (0–255)
/// and the fraction of pixels with any channel more than `threshold` apart.
///
/// # Panics
/// If the buffers differ in length.
#[must_use]
pub fn difference(a: &[u8], b: &[u8], threshold: u8) -> (f64, f64) {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    let total: u64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| u64::from(x.abs_diff(*y)))
        .sum();
    let off = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > threshold))
        .count();
    (
        total as f64 / a.len().max(1) as f64,
        off as f64 / (a.len() / 4).max(1) as f64,
    )
}
