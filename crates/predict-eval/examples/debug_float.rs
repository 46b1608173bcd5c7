//! Debug: swing frames whose foot box penetrates.
use predict_core::config::PredictConfig;
use predict_eval::scenes;
use predict_eval::sim::{Character, Mode, Schedule, simulate, ground_height};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("stairs_up_15cm".into());
    let scene = scenes::all().into_iter().find(|s| s.name == name).unwrap();
    let terrain = scene.terrain().unwrap();
    let c = Character::generated();
    let cfg = PredictConfig::default();
    let run = simulate(&terrain, &c, Schedule::Walk, Mode::Predictive, 60, 8.0, &cfg).unwrap();
    for (k, f) in run.frames.iter().enumerate() {
        for s in 0..2 {
            let l = &f.feet[s];
            let front = l.ankle + (l.toe - l.raw_ankle) * 1.5;
            let g = ground_height(&terrain, l.ankle.x, l.ankle.z).unwrap_or(-9.0);
            let gf = ground_height(&terrain, front.x, front.z).unwrap_or(-9.0);
            if l.in_swing && (l.ankle.y - 0.1 < gf - 0.005 || l.ankle.y - 0.1 < g - 0.005) {
                println!("{k:4} foot {s} ank z {:.3} y {:.3} raw y {:.3} | sole {:.3} gnd@ank {:.3} gnd@front {:.3} pred {:?} reach {}", l.ankle.z, l.ankle.y, l.raw_ankle.y, l.ankle.y - 0.1, g, gf, l.predicted_landing, l.over_reach);
            }
        }
    }
}
