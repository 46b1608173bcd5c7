//! Debug: frames where a foot box penetrates or floats.
use predict_core::config::PredictConfig;
use predict_core::glam::Vec3;
use predict_eval::scenes;
use predict_eval::sim::{Character, Mode, Schedule, ground_height, simulate};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("slope_up_10deg".into());
    let mode = if std::env::args().nth(2).as_deref() == Some("r") { Mode::Reactive } else { Mode::Predictive };
    let scene = scenes::all().into_iter().find(|s| s.name == name).unwrap();
    let terrain = scene.terrain().unwrap();
    let c = Character::generated();
    let cfg = PredictConfig::default();
    let run = simulate(&terrain, &c, Schedule::Walk, mode, 60, 8.0, &cfg).unwrap();
    let m = predict_eval::metrics::measure(&run, &terrain, &cfg);
    println!("{m:?}");
    for (k, f) in run.frames.iter().enumerate() {
        for s in 0..2 {
            let l = &f.feet[s];
            let g = ground_height(&terrain, l.ankle.x, l.ankle.z).unwrap_or(-9.0);
            let n = l.tilt * Vec3::Y;
            let gap = l.ankle.y - 0.1 * n.y - g;
            if gap < -0.005 || (gap > 0.03 && !l.in_swing) {
                println!("{k:4} foot {s} sw {} z {:.2} root {:.3} pelvis {:+.3} raw {:.3} ank ({:.3},{:.3}) n ({:.2},{:.2}) gap {:+.3} reach {}", l.in_swing as u8, f.root.z, f.root.y, f.pelvis - f.root.y - c.rig.hip_height, l.raw_ankle.y, l.ankle.z, l.ankle.y, n.z, n.y, gap, l.over_reach);
            }
        }
    }
}
