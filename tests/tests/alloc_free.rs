//! `FootIk::update` allocates nothing per frame, lift-offs and landings included: proven with a
//! counting global allocator over a whole walk across a box and bumps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::{ClipTimes, FootIk, FrameInput, LegPose};
use predict_eval::gait;
use predict_eval::scenes;
use predict_eval::sim::Character;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: defers to the system allocator; only counts calls.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn foot_ik_update_never_allocates() {
    let c = Character::generated();
    let terrain = scenes::mixed().terrain().unwrap();
    let config = PredictConfig::default();
    let clips = [&c.walk, &c.run];
    let mut ik = FootIk::new(2);
    // Precompute every frame's input so only the solver runs while counting.
    let frames: Vec<(Vec3, [f32; 2], [LegPose; 2])> = (0..600)
        .map(|k| {
            let t = k as f32 / 60.0;
            let times = [
                t % c.walk.length(),
                (t / c.walk.length()).fract() * c.run.length(),
            ];
            let legs = [0, 1].map(|s| {
                gait::leg_pose(
                    &c.rig,
                    s,
                    c.walk.ankle_root_space(s, times[0]),
                    c.walk.toe_root_space(s, times[0]),
                )
            });
            (Vec3::new(0.0, 0.0, 1.4 * t), times, legs)
        })
        .collect();
    let mut lifts = 0;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for (k, (root, times, legs)) in frames.iter().enumerate() {
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / 60.0 },
            root_position: *root,
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z * 1.4,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[0.8, 0.2],
            times: ClipTimes::PerClip(times),
            legs,
            run_weight: 0.2,
            moving: true,
        };
        let out = ik.update(&input, &terrain, &config).unwrap();
        lifts += (0..2).filter(|&f| out.lifted_off(f)).count();
    }
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(lifts >= 10, "the walk should lift feet: {lifts}");
    assert!(ik.prediction_queries() > 10);
    assert_eq!(
        after - before,
        0,
        "FootIk::update allocated {} times over 600 frames",
        after - before
    );
}
