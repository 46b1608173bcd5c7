//! A character walks a baked clip over a glTF terrain; every predicted landing and the pelvis
//! offset planned for it are printed.
//!
//! ```console
//! $ cargo run -p predict-core --example walk [TERRAIN.glb] [CLIP.clip.json]
//! ```
//!
//! By default the repository's 15 cm stairs and the generated biped's forward walk.

// An application, written as one: `std` where the library says `core`.
#![allow(clippy::std_instead_of_core)]

use std::error::Error;
use std::path::PathBuf;
use std::process::ExitCode;

use predict_core::clip::Clip;
use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::{ClipTimes, FootIk, FrameInput, LegPose, RootPrediction};
use predict_core::terrain::{Ray, Terrain, load_gltf_terrain};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn Error>> {
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let assets = assets.canonicalize().unwrap_or(assets);
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let terrain_path = args
        .next()
        .unwrap_or_else(|| assets.join("terrain/stairs_up_15cm.glb"));
    let clip_path = args
        .next()
        .unwrap_or_else(|| assets.join("character/baked/Walk_F.clip.json"));

    let terrain = load_gltf_terrain(&terrain_path)?; // the BVH is built once
    let text =
        std::fs::read_to_string(&clip_path).map_err(|e| format!("{}: {e}", clip_path.display()))?;
    // Deserialising validates the clip.
    let walk: Clip =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", clip_path.display()))?;
    println!(
        "{}: {} triangles; {}: {} feet, {:.2} s, {:.2} m/s",
        terrain_path.display(),
        terrain.triangles().len(),
        clip_path.display(),
        walk.foot_count(),
        walk.length(),
        walk.root_velocity.length(),
    );

    let dt = 1.0 / 60.0;
    let speed = walk.root_velocity.z;
    let root_rotation = Quat::IDENTITY;
    let root_velocity = Vec3::new(0.0, 0.0, speed);
    let mut legs = vec![LegPose::default(); walk.foot_count()];

    // ANCHOR: frame
    let config = PredictConfig::default(); // SPEC §6, metres
    let mut ik = FootIk::new(walk.foot_count())?; // one per character
    for frame in 0..240 {
        let t = frame as f32 * dt; // the clip's own time (it loops)
        let root_position = on_ground(&terrain, Vec3::new(0.0, 0.0, speed * t))?; // the capsule
        for (f, leg) in legs.iter_mut().enumerate() {
            // The animated pose, root space: here the clip's own curves.
            leg.ankle = walk.ankle_root_space(f, t);
            leg.toe = walk.toe_root_space(f, t);
        }
        ik.update(
            &FrameInput {
                dt: if frame == 0 { 0.0 } else { dt },
                root_position,
                root_rotation,
                root_velocity,
                yaw_rate: 0.0,
                clips: &[&walk],
                weights: &[1.0],
                times: ClipTimes::PerClip(&[t]), // or ClipTimes::Blended { .. } (un-mixing)
                legs: &legs,
                run_weight: 0.0,
                moving: true,
                // Where the root will be at landing: by velocity, the clips' root motion or a
                // trajectory the game knows (RootPrediction::RootMotion, ::Trajectory(&points)).
                root_prediction: RootPrediction::Velocity,
            },
            &terrain,
            &config,
        )?;
        let out = ik.output();
        // out.targets.feet()[f]: ankle_world and tilt for your two-bone IK
        // (predict_core::ik); out.targets.pelvis_offset for the pelvis.
        for f in 0..walk.foot_count() {
            if out.lifted_off(f)
                && let Some(plan) = &ik.debug()[f].plan
            {
                let l = plan.landing;
                println!(
                    "{t:5.2} s  foot {f} lifts: lands in {:.2} s at ({:.2}, {:.3}, {:.2}); pelvis {:+.3} m",
                    plan.duration, l.x, l.y, l.z, out.targets.pelvis_offset.y
                );
            }
        }
        // ik.debug()[f] holds every prediction step: raw landing, sweeps, points, hull, plan.
    }
    // ANCHOR_END: frame
    Ok(())
}

/// `at` moved onto the ground under it, as a character capsule stands.
fn on_ground(terrain: &impl Terrain, at: Vec3) -> Result<Vec3, Box<dyn Error>> {
    let down = Ray::new(at + Vec3::Y, Vec3::NEG_Y, 2.0);
    Ok(match terrain.cast_ray(&down)? {
        Some(hit) => Vec3::new(at.x, hit.point.y, at.z),
        None => at,
    })
}
