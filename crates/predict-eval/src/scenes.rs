//! Generated terrains for every scenario of BENCHMARK.md. The character walks along +Z from
//! `z = 0`; every terrain spans `x ∈ [−1.5, 1.5]`, `z ∈ [−2, 14]`.

use predict_core::glam::Vec3;

/// A named triangle terrain.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Scenario name, as used on the command line and in reports (`stairs_up_15cm`, …).
    pub name: String,
    /// World-space vertices.
    pub vertices: Vec<Vec3>,
    /// Counter-clockwise (outward-facing) triangles.
    pub triangles: Vec<[u32; 3]>,
}

const HALF_WIDTH: f32 = 1.5;
const Z_START: f32 = -2.0;
const Z_END: f32 = 14.0;

/// Extrudes a height profile `(z, y)` (sorted by `z`; a repeated `z` makes a vertical face)
/// across the path's width. Faces point up for treads and toward the walker's side for risers.
fn extrude(name: &str, profile: &[(f32, f32)]) -> Scene {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for w in profile.windows(2) {
        let ((z0, y0), (z1, y1)) = (w[0], w[1]);
        if z0 == z1 && y0 == y1 {
            continue;
        }
        let base = vertices.len() as u32;
        vertices.extend([
            Vec3::new(-HALF_WIDTH, y0, z0),
            Vec3::new(HALF_WIDTH, y0, z0),
            Vec3::new(HALF_WIDTH, y1, z1),
            Vec3::new(-HALF_WIDTH, y1, z1),
        ]);
        // Outward normal of the segment (dz, dy) is (−dy, dz) in (z, y).
        let want = Vec3::new(0.0, z1 - z0, -(y1 - y0));
        for t in [[base, base + 1, base + 2], [base, base + 2, base + 3]] {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let n = (b - a).cross(c - a);
            triangles.push(if n.dot(want) >= 0.0 {
                t
            } else {
                [t[0], t[2], t[1]]
            });
        }
    }
    Scene {
        name: name.into(),
        vertices,
        triangles,
    }
}

/// A heightfield over the path, `spacing` metres between vertices.
fn heightfield(name: &str, spacing: f32, height: impl Fn(f32, f32) -> f32) -> Scene {
    let nx = (2.0 * HALF_WIDTH / spacing).round() as usize + 1;
    let nz = ((Z_END - Z_START) / spacing).round() as usize + 1;
    let mut vertices = Vec::with_capacity(nx * nz);
    for i in 0..nx {
        for j in 0..nz {
            let (x, z) = (
                -HALF_WIDTH + i as f32 * spacing,
                Z_START + j as f32 * spacing,
            );
            vertices.push(Vec3::new(x, height(x, z), z));
        }
    }
    let id = |i: usize, j: usize| (i * nz + j) as u32;
    let mut triangles = Vec::with_capacity((nx - 1) * (nz - 1) * 2);
    for i in 0..nx - 1 {
        for j in 0..nz - 1 {
            triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            triangles.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    Scene {
        name: name.into(),
        vertices,
        triangles,
    }
}

/// Flat ground at height 0.
#[must_use]
pub fn flat() -> Scene {
    extrude("flat", &[(Z_START, 0.0), (Z_END, 0.0)])
}

/// Flat, then a slope of `degrees` from `z = 2` to `z = 8`, then flat again.
#[must_use]
pub fn slope(degrees: u32, up: bool) -> Scene {
    let rise = 6.0 * (degrees as f32).to_radians().tan();
    let (a, b) = if up { (0.0, rise) } else { (rise, 0.0) };
    let name = format!("slope_{}_{degrees}deg", if up { "up" } else { "down" });
    extrude(&name, &[(Z_START, a), (2.0, a), (8.0, b), (Z_END, b)])
}

/// Flat, then ten steps of `riser_cm` and a 28 cm tread from `z = 2`, then a landing.
#[must_use]
pub fn stairs(riser_cm: u32, up: bool) -> Scene {
    let riser = riser_cm as f32 / 100.0;
    let tread = 0.28;
    let steps = 10;
    let mut profile = Vec::new();
    let total = riser * steps as f32;
    let height = |k: usize| {
        if up {
            riser * k as f32
        } else {
            total - riser * k as f32
        }
    };
    profile.push((Z_START, height(0)));
    for k in 0..steps {
        let z = 2.0 + tread * k as f32;
        profile.push((z, height(k)));
        profile.push((z, height(k + 1)));
    }
    profile.push((Z_END, height(steps)));
    let name = format!("stairs_{}_{riser_cm}cm", if up { "up" } else { "down" });
    extrude(&name, &profile)
}

/// A 20 cm deep box across the path, `height_cm` tall, its near face at `at` metres.
#[must_use]
pub fn single_box(height_cm: u32, at: f32) -> Scene {
    let h = height_cm as f32 / 100.0;
    let name = format!("box_{height_cm}cm_at_{:.0}cm", at * 100.0);
    extrude(
        &name,
        &[
            (Z_START, 0.0),
            (at, 0.0),
            (at, h),
            (at + 0.2, h),
            (at + 0.2, 0.0),
            (Z_END, 0.0),
        ],
    )
}

/// Random bumps: a sum of sines with amplitude `amplitude_cm` and wavelengths around
/// `wavelength`, phases from `seed`.
#[must_use]
pub fn bumps(amplitude_cm: u32, wavelength: f32, seed: u64) -> Scene {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        ((state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32) / (1u64 << 24) as f32
    };
    let waves: Vec<(f32, f32, f32, f32)> = (0..4)
        .map(|_| {
            let angle = next() * core::f32::consts::TAU;
            let k = core::f32::consts::TAU / (wavelength * (0.7 + 0.6 * next()));
            (
                angle.cos() * k,
                angle.sin() * k,
                next() * core::f32::consts::TAU,
                0.25 + 0.25 * next(),
            )
        })
        .collect();
    let total: f32 = waves.iter().map(|w| w.3).sum();
    let amp = amplitude_cm as f32 / 100.0;
    let name = format!(
        "bumps_{amplitude_cm}cm_{:.0}cm_seed{seed}",
        wavelength * 100.0
    );
    heightfield(&name, 0.05, move |x, z| {
        // Flat run-up so every run starts on level ground.
        let fade = ((z - 0.5) / 1.0).clamp(0.0, 1.0);
        let h: f32 = waves
            .iter()
            .map(|&(kx, kz, ph, a)| a * (kx * x + kz * z + ph).sin())
            .sum();
        fade * amp * h / total
    })
}

/// A course: stairs up, a box, a slope down and a curb.
#[must_use]
pub fn mixed() -> Scene {
    let mut p = vec![(Z_START, 0.0), (1.5, 0.0)];
    for k in 0..4 {
        let z = 1.5 + 0.28 * k as f32;
        p.push((z, 0.15 * k as f32));
        p.push((z, 0.15 * (k + 1) as f32));
    }
    p.extend([
        (4.5, 0.6),
        (4.5, 0.8),
        (4.7, 0.8),
        (4.7, 0.6),
        (6.0, 0.6),
        (9.0, 0.0),
        (10.5, 0.0),
        (10.5, 0.12),
        (Z_END, 0.12),
    ]);
    extrude("mixed", &p)
}

/// Every scenario of BENCHMARK.md, in report order.
#[must_use]
pub fn all() -> Vec<Scene> {
    let mut s = vec![flat()];
    for d in [10, 20, 30] {
        s.push(slope(d, true));
        s.push(slope(d, false));
    }
    for r in [15, 18] {
        s.push(stairs(r, true));
        s.push(stairs(r, false));
    }
    for (amp, wl, seed) in [(2, 0.3, 1), (5, 0.6, 2), (8, 1.0, 3), (5, 0.4, 4)] {
        s.push(bumps(amp, wl, seed));
    }
    for h in [10, 20, 30] {
        for at in [3.0, 3.37, 3.73] {
            s.push(single_box(h, at));
        }
    }
    s.push(mixed());
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stairs_faces_point_outward() {
        let s = stairs(18, true);
        for t in &s.triangles {
            let [a, b, c] = t.map(|i| s.vertices[i as usize]);
            let n = (b - a).cross(c - a);
            // Treads face up, risers face the walker (−Z); nothing faces down or away.
            assert!(n.y > 0.0 || n.z < 0.0, "{n}");
        }
    }
}
