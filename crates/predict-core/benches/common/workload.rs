// The benchmarks' workload: a forward walk, its heightfield, its leg poses and inputs.
// Included (not a module of its own) by `benches/predict.rs`, `benches/sweep.rs` and
// `scripts/ab/main.rs` (once for each of the two builds of the crate that harness links); all
// name the crate `pc`.

use glam::{Quat, Vec3};
use pc::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait};
use pc::curve::{Key, Vec3Curve};
use pc::phase::PhasePlacement;
use pc::predict::{ClipTimes, FrameInput, LegPose};
use pc::terrain::TriangleTerrain;

/// Walking speed, m/s.
pub(crate) const SPEED: f32 = 1.4;
/// Cycle length, seconds.
pub(crate) const CYCLE: f32 = 1.1;

/// A forward walk in place: feet planted for half the cycle, swinging in an arc for the other.
pub(crate) fn walk() -> Clip {
    let half = SPEED * CYCLE * 0.25;
    let feet = (0..2)
        .map(|side| {
            let x = if side == 0 { 0.1 } else { -0.1 };
            let lift = if side == 0 { 0.0 } else { 0.5 };
            let (mut ankle, mut toe) = (Vec::new(), Vec::new());
            for k in 0..=66 {
                let t = CYCLE * k as f32 / 66.0;
                let s = (t / CYCLE - lift).rem_euclid(1.0);
                let (along, h) = if s < 0.5 {
                    let u = s * 2.0;
                    (
                        -half + 2.0 * half * u,
                        0.1 * (u * core::f32::consts::PI).sin(),
                    )
                } else {
                    (half - 4.0 * half * (s - 0.5), 0.0)
                };
                let p = Vec3::new(x, 0.1 + h, along);
                ankle.push(Key::linear(t, p));
                toe.push(Key::linear(t, p + Vec3::new(0.0, -0.08, 0.13)));
            }
            FootCurves {
                ankle_root_space: Vec3Curve::new(ankle).unwrap(),
                toe_root_space: Vec3Curve::new(toe).unwrap(),
            }
        })
        .collect();
    Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: "Walk_F".into(),
        gait: Gait::Walk,
        direction: Direction::F,
        phases: PhasePlacement::biped(0.0).place(CYCLE, &[]).unwrap(),
        feet,
        sync_markers: vec![],
        root_velocity: Vec3::Z * SPEED,
        root_motion: pc::clip::RootMotion::constant(Vec3::Z * SPEED, CYCLE, 0.9),
    }
}

/// The heightfield's ground: hills, small steps and bumps.
pub(crate) fn height(x: f32, z: f32) -> f32 {
    0.6 * (x * 0.25).sin() * (z * 0.2).cos()
        + ((x + z) * 0.6).floor() * 0.05 % 0.3
        + 0.03 * (x * 7.0).sin() * (z * 5.0).sin()
}

/// `n` × `n` vertices of [`height`] on a 0.1 m grid, two triangles a cell.
pub(crate) fn grid(n: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let s = 0.1;
    let mut v = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let (x, z) = (i as f32 * s, j as f32 * s);
            v.push(Vec3::new(x, height(x, z), z));
        }
    }
    let id = |i: usize, j: usize| (i * n + j) as u32;
    let mut t = Vec::with_capacity((n - 1) * (n - 1) * 2);
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            t.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            t.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    (v, t)
}

/// [`grid`] as a terrain.
pub(crate) fn heightfield(n: usize) -> TriangleTerrain {
    let (v, t) = grid(n);
    TriangleTerrain::new(v, t).unwrap()
}

/// The legs at clip time `t`: the clip's ankle and toe (the rest of a revision's `LegPose`, if
/// it has more, at its defaults: `scripts/ab-bench.sh` builds this against older revisions).
#[allow(clippy::needless_update)]
pub(crate) fn pose(clip: &Clip, t: f32) -> [LegPose; 2] {
    [0, 1].map(|f| LegPose {
        ankle: clip.ankle_root_space(f, t),
        toe: clip.toe_root_space(f, t),
        ..LegPose::default()
    })
}

/// One frame's input for a walker with one clip at `times`, its root at `root` facing +Z.
pub(crate) fn frame_input<'a>(
    clips: &'a [&'a Clip],
    times: &'a [f32; 1],
    legs: &'a [LegPose; 2],
    root: Vec3,
    dt: f32,
) -> FrameInput<'a> {
    FrameInput {
        dt,
        root_position: root,
        root_rotation: Quat::IDENTITY,
        root_velocity: Vec3::Z * SPEED,
        yaw_rate: 0.0,
        clips,
        weights: &[1.0],
        times: ClipTimes::PerClip(times),
        legs,
        run_weight: 0.0,
        moving: true,
        root_prediction: Default::default(),
    }
}

/// Walker `i` of the crowd: its start (100 a row, 0.68 m apart, rows 0.4 m apart) and its
/// phase offset in seconds (staggered).
pub(crate) fn crowd_walker(i: usize) -> (Vec3, f32) {
    let (gx, gz) = ((i % 100) as f32, (i / 100) as f32);
    (
        Vec3::new(2.0 + gx * 0.68, 0.0, 2.0 + gz * 0.4),
        (i as f32 * 0.377) % CYCLE,
    )
}

/// Stairs up from z = 2 m: 15 cm risers, 28 cm treads, 6 m wide; the game-level case of big
/// flat faces (the heightfield is the worst case: every face sloped, small triangles).
pub(crate) fn stairs_height(_x: f32, z: f32) -> f32 {
    if z < 2.0 {
        0.0
    } else {
        (((z - 2.0) / 0.28).floor() + 1.0).min(30.0) * 0.15
    }
}

pub(crate) fn stairs() -> TriangleTerrain {
    let (x0, x1) = (-3.0, 3.0);
    let mut v = Vec::new();
    let mut t = Vec::new();
    let mut quad = |a: Vec3, b: Vec3, c: Vec3, d: Vec3| {
        let i = v.len() as u32;
        v.extend([a, b, c, d]);
        t.push([i, i + 1, i + 2]);
        t.push([i, i + 2, i + 3]);
    };
    let mut z = -2.0f32;
    let mut h = 0.0f32;
    for k in 0..=30 {
        let next = 2.0 + 0.28 * k as f32;
        quad(
            Vec3::new(x0, h, z),
            Vec3::new(x0, h, next),
            Vec3::new(x1, h, next),
            Vec3::new(x1, h, z),
        );
        let up = h + 0.15;
        quad(
            Vec3::new(x0, h, next),
            Vec3::new(x0, up, next),
            Vec3::new(x1, up, next),
            Vec3::new(x1, h, next),
        );
        z = next;
        h = up;
    }
    quad(
        Vec3::new(x0, h, z),
        Vec3::new(x0, h, z + 4.0),
        Vec3::new(x1, h, z + 4.0),
        Vec3::new(x1, h, z),
    );
    TriangleTerrain::new(v, t).unwrap()
}
