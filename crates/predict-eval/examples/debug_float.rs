//! Debug: frames where a foot box penetrates.
use predict_core::config::PredictConfig;
use predict_eval::scenes;
use predict_eval::metrics::foot_gap;
use predict_eval::sim::{Character, Mode, Schedule, simulate};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("bumps_2cm_30cm_seed1".into());
    let scene = scenes::all().into_iter().find(|s| s.name == name).unwrap();
    let terrain = scene.terrain().unwrap();
    let c = Character::generated();
    let cfg = PredictConfig::default();
    let run = simulate(&terrain, &c, Schedule::Walk, Mode::Predictive, 60, 8.0, &cfg).unwrap();
    for (k, f) in run.frames.iter().enumerate() {
        for s in 0..2 {
            let l = &f.feet[s];
            let g = foot_gap(&terrain, l, &cfg).unwrap_or(9.0);
            if g < -0.005 || g > 0.02 && !l.in_swing {
                println!("{k:4} foot {s} sw {} ank {:.3} {:.3} raw {:.3} gap {:+.4} tilt {:?} reach {}", l.in_swing as u8, l.ankle.z, l.ankle.y, l.raw_ankle.y, g, l.tilt * predict_core::glam::Vec3::Y, l.over_reach);
            }
        }
    }
}
