//! Terrain query benchmarks: our BVH sweeps against parry3d's `cast_shapes` on the same
//! 131,072-triangle heightfield and the same pregenerated queries.
//!
//! Run: `cargo bench -p predict-core --bench sweep`. Each iteration times one query, cycling
//! through 1,024 pregenerated ones. Results: `target/criterion/<group>/<function>/new/estimates.json`.

use core::f32::consts::PI;
use core::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Quat, Vec3};
use parry3d::math::Pose;
use parry3d::query::{ShapeCastOptions, cast_shapes};
use parry3d::shape::{Cuboid, TriMesh};
use predict_core::terrain::{BoxSweep, ProfileQuery, Ray, Terrain, TriangleTerrain};

/// xorshift64*: deterministic queries without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32) / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
}

/// The heightfield of the predictor benchmarks (hills, steps and bumps, 0.1 m grid), shared.
#[allow(dead_code)] // the walk and its inputs are the predictor benchmarks'
mod workload {
    use predict_core as pc;
    include!("common/workload.rs");
}
use workload::{grid as heightfield, height};

const FOOT: Vec3 = Vec3::new(0.06, 0.05, 0.13);
const QUERIES: usize = 1024;

fn vertical_queries(extent: f32, rng: &mut Rng) -> Vec<BoxSweep> {
    (0..QUERIES)
        .map(|_| {
            let (x, z) = (rng.range(1.0, extent - 1.0), rng.range(1.0, extent - 1.0));
            // Ground under the centre, then 0.01–0.4 m above it (the box bottom), up to 0.8 m down.
            let above = rng.range(0.01, 0.4);
            let c = Vec3::new(x, height(x, z) + FOOT.y + above, z);
            BoxSweep::vertical(c, FOOT, rng.range(-PI, PI), 0.8)
        })
        .collect()
}

fn general_queries(extent: f32, rng: &mut Rng) -> Vec<BoxSweep> {
    (0..QUERIES)
        .map(|_| {
            let (x, z) = (rng.range(1.0, extent - 1.0), rng.range(1.0, extent - 1.0));
            let c = Vec3::new(x, height(x, z) + rng.range(0.2, 0.5), z);
            let axis = Vec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            )
            .normalize_or(Vec3::Y);
            let rotation = Quat::from_axis_angle(axis, rng.range(-PI, PI));
            // Mostly downward, as foot sweeps are, but any direction.
            let direction = Vec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 0.3),
                rng.range(-1.0, 1.0),
            )
            .normalize_or(Vec3::NEG_Y);
            BoxSweep {
                center: c,
                half_extents: FOOT,
                rotation,
                direction,
                max_distance: 0.8,
            }
        })
        .collect()
}

fn parry_cast(mesh: &TriMesh, s: &BoxSweep) -> Option<f32> {
    let cuboid = Cuboid::new(s.half_extents);
    let pose = Pose::from_parts(s.center, s.rotation);
    let options = ShapeCastOptions {
        max_time_of_impact: s.max_distance,
        ..ShapeCastOptions::default()
    };
    cast_shapes(
        &pose,
        s.direction,
        &cuboid,
        &Pose::IDENTITY,
        Vec3::ZERO,
        mesh,
        options,
    )
    .unwrap()
    .map(|h| h.time_of_impact)
}

fn benches(c: &mut Criterion) {
    let n = 257;
    let extent = (n - 1) as f32 * 0.1;
    let (v, t) = heightfield(n);
    let terrain = TriangleTerrain::new(v.clone(), t.clone()).unwrap();
    let trimesh = TriMesh::new(v, t).unwrap();
    eprintln!(
        "terrain: {} triangles, {} BVH nodes, {:.1} bytes/triangle beyond vertices and indices, depth {}",
        terrain.triangles().len(),
        terrain.node_count(),
        terrain.bvh_bytes() as f64 / terrain.triangles().len() as f64,
        terrain.depth()
    );
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let vertical = vertical_queries(extent, &mut rng);
    let general = general_queries(extent, &mut rng);
    let hits = vertical
        .iter()
        .filter(|q| terrain.sweep_box(q).unwrap().is_some())
        .count();
    eprintln!("vertical queries hitting: {hits}/{QUERIES}");

    let mut g = c.benchmark_group("sweep_vertical");
    let mut i = 0;
    g.bench_function("bvh", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            black_box(terrain.sweep_box(black_box(&vertical[i])).unwrap())
        })
    });
    g.bench_function("parry3d", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            black_box(parry_cast(&trimesh, black_box(&vertical[i])))
        })
    });
    g.bench_function("ray_bvh", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            let q = &vertical[i];
            black_box(
                terrain
                    .cast_ray(&Ray::new(q.center, Vec3::NEG_Y, q.max_distance + FOOT.y))
                    .unwrap(),
            )
        })
    });
    g.finish();

    let mut g = c.benchmark_group("sweep_general");
    g.bench_function("bvh", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            black_box(terrain.sweep_box(black_box(&general[i])).unwrap())
        })
    });
    g.bench_function("parry3d", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            black_box(parry_cast(&trimesh, black_box(&general[i])))
        })
    });
    g.finish();

    // Ten transition sweeps along a 0.8 m segment starting at each vertical query.
    let profiles: Vec<ProfileQuery> = vertical
        .iter()
        .map(|q| {
            let yaw = rng.range(-PI, PI);
            let step = Vec3::new(yaw.sin(), 0.0, yaw.cos()) * 0.8;
            ProfileQuery {
                start: q.center + Vec3::Y * 0.2,
                end: q.center + step + Vec3::Y * 0.2,
                count: 10,
                half_extents: FOOT,
                yaw,
                max_distance: 1.2,
                max_distance_last: 1.2,
            }
        })
        .collect();
    let mut g = c.benchmark_group("profile10");
    let mut out = [None; 10];
    g.bench_function("bvh", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            terrain.profile(black_box(&profiles[i]), &mut out).unwrap();
            black_box(&out);
        })
    });
    // What the predictor asks: times of impact alone, no contact points.
    let mut times = [None; 10];
    g.bench_function("bvh_times", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            terrain
                .profile_times(black_box(&profiles[i]), &mut times)
                .unwrap();
            black_box(&times);
        })
    });
    g.bench_function("separate_sweeps", |b| {
        b.iter(|| {
            i = (i + 1) % QUERIES;
            let p = &profiles[i];
            for (k, o) in out.iter_mut().enumerate() {
                *o = terrain.sweep_box(&p.sweep(k)).unwrap();
            }
            black_box(&out);
        })
    });
    g.finish();

    let mut g = c.benchmark_group("build");
    g.sample_size(10);
    let (v131, t131) = heightfield(257);
    g.bench_function("bvh_131k", |b| {
        b.iter(|| black_box(TriangleTerrain::new(v131.clone(), t131.clone()).unwrap()))
    });
    let (v1m, t1m) = heightfield(725);
    let big = TriangleTerrain::new(v1m.clone(), t1m.clone()).unwrap();
    eprintln!(
        "1M terrain: {} triangles, {:.1} bytes/triangle of BVH",
        big.triangles().len(),
        big.bvh_bytes() as f64 / big.triangles().len() as f64
    );
    drop(big);
    g.bench_function("bvh_1m", |b| {
        b.iter(|| black_box(TriangleTerrain::new(v1m.clone(), t1m.clone()).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = sweep;
    config = Criterion::default().warm_up_time(core::time::Duration::from_millis(500)).measurement_time(core::time::Duration::from_secs(3));
    targets = benches
}
criterion_main!(sweep);
