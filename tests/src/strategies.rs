//! Proptest strategies shared by the workspace's property tests.

use predict_core::curve::{FloatCurve, Key};
use proptest::prelude::*;

/// Strictly increasing key times starting at `0`, with gaps in `[0.01, 1]`.
pub fn key_times(max_keys: usize) -> impl Strategy<Value = Vec<f32>> {
    prop::collection::vec(0.01f32..1.0, 1..max_keys).prop_map(|gaps| {
        let mut t = 0.0;
        let mut times = vec![0.0];
        for g in gaps {
            t += g;
            times.push(t);
        }
        times
    })
}

/// A linear float curve with 2–16 keys and values in `[-10, 10]`.
pub fn linear_float_curve() -> impl Strategy<Value = FloatCurve> {
    key_times(16).prop_flat_map(|times| {
        let n = times.len();
        prop::collection::vec(-10.0f32..10.0, n).prop_map(move |values| {
            let keys = times
                .iter()
                .zip(values)
                .map(|(&t, v)| Key::linear(t, v))
                .collect();
            FloatCurve::new(keys).expect("generated keys are valid")
        })
    })
}

/// Positive normalised weights for `n` clips (each at least 1e-3 before normalising).
pub fn normalised_weights(n: usize) -> impl Strategy<Value = Vec<f32>> {
    prop::collection::vec(1e-3f32..1.0, n).prop_map(|w| {
        let sum: f32 = w.iter().sum();
        w.into_iter().map(|x| x / sum).collect()
    })
}

use predict_core::glam::{Quat, Vec3};

/// Vertices and triangles of a test terrain.
#[derive(Clone, Debug)]
pub struct TestMesh {
    /// World-space vertices.
    pub vertices: Vec<Vec3>,
    /// Counter-clockwise (seen from above, for heightfields) triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// A grid heightfield of `heights` (row-major, `nx` × `nz` vertices, `spacing` apart).
pub fn heightfield(nx: usize, nz: usize, spacing: f32, heights: &[f32]) -> TestMesh {
    let mut vertices = Vec::with_capacity(nx * nz);
    for i in 0..nx {
        for j in 0..nz {
            vertices.push(Vec3::new(
                i as f32 * spacing,
                heights[i * nz + j],
                j as f32 * spacing,
            ));
        }
    }
    let v = |i: usize, j: usize| (i * nz + j) as u32;
    let mut triangles = Vec::new();
    for i in 0..nx - 1 {
        for j in 0..nz - 1 {
            triangles.push([v(i, j), v(i, j + 1), v(i + 1, j)]);
            triangles.push([v(i + 1, j), v(i, j + 1), v(i + 1, j + 1)]);
        }
    }
    TestMesh {
        vertices,
        triangles,
    }
}

/// A random heightfield with gentle noise, a step (a raised band) and a few spikes.
pub fn rough_heightfield() -> impl Strategy<Value = TestMesh> {
    (4usize..14, 4usize..14, 0.1f32..0.5).prop_flat_map(|(nx, nz, spacing)| {
        (
            prop::collection::vec(-0.1f32..0.1, nx * nz),
            0usize..nx,
            0.0f32..0.3,
            prop::collection::vec((0usize..nx * nz, 0.0f32..0.6), 0..4),
        )
            .prop_map(move |(mut h, step_at, step, spikes)| {
                for i in step_at..nx {
                    for j in 0..nz {
                        h[i * nz + j] += step;
                    }
                }
                for (k, s) in spikes {
                    h[k] += s;
                }
                heightfield(nx, nz, spacing, &h)
            })
    })
}

/// A soup of 1–40 random triangles in a 2 m cube.
pub fn triangle_soup() -> impl Strategy<Value = TestMesh> {
    prop::collection::vec(
        prop::array::uniform3(prop::array::uniform3(0.0f32..2.0)),
        1..40,
    )
    .prop_map(|tris| {
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for t in tris {
            let base = vertices.len() as u32;
            vertices.extend(t.iter().map(|p| Vec3::from_array(*p)));
            triangles.push([base, base + 1, base + 2]);
        }
        TestMesh {
            vertices,
            triangles,
        }
    })
}

/// A unit quaternion from a random axis and angle.
pub fn rotation() -> impl Strategy<Value = Quat> {
    (prop::array::uniform3(-1.0f32..1.0), -3.2f32..3.2).prop_map(|(a, angle)| {
        Quat::from_axis_angle(Vec3::from_array(a).normalize_or(Vec3::Y), angle)
    })
}

/// A unit direction.
pub fn direction() -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(-1.0f32..1.0).prop_map(|a| Vec3::from_array(a).normalize_or(Vec3::NEG_Y))
}

/// The property-test configuration every suite uses: `cases` cases with a fixed seed, so CI is
/// deterministic. Set `PROPTEST_RNG_SEED` (or `PROPTEST_CASES`) to explore other cases.
pub fn proptest_config(cases: u32) -> ProptestConfig {
    let mut config = ProptestConfig {
        cases,
        ..ProptestConfig::default()
    };
    if std::env::var_os("PROPTEST_CASES").is_some() {
        config.cases = ProptestConfig::default().cases;
    }
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = proptest::test_runner::RngSeed::Fixed(0x5eed_f007);
    }
    config
}
