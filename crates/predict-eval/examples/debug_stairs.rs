//! Debug.
use predict_core::config::PredictConfig;
use predict_core::glam::{Quat, Vec3};
use predict_core::predict::{ClipTimes, FootIk, FrameInput};
use predict_eval::gait;
use predict_eval::scenes;
use predict_eval::sim::{Character, RootProfile, ground_height};
fn main() {
    let scene = scenes::stairs(std::env::args().nth(1).map_or(15, |a| a.parse().unwrap()), true);
    let terrain = scene.terrain().unwrap();
    let c = Character::generated();
    let cfg = PredictConfig::default();
    let mut ik = FootIk::new(2);
    let prof = RootProfile::new(&terrain, -1.0, 14.0);
    let clips = [&c.walk];
    for k in 0..300 {
        let t = k as f32 / 60.0;
        let z = 1.4 * t;
        let (ry, sl) = prof.at(z); let root = Vec3::new(0.0, ry, z);
        let times = [t % c.walk.length()];
        let legs = [0, 1].map(|s| gait::leg_pose(&c.rig, s, c.walk.ankle_root_space(s, times[0]), c.walk.toe_root_space(s, times[0])));
        let input = FrameInput { dt: if k == 0 { 0.0 } else { 1.0 / 60.0 }, root_position: root, root_rotation: Quat::IDENTITY, root_velocity: Vec3::new(0.0, sl * 1.4, 1.4), yaw_rate: 0.0, clips: &clips, weights: &[1.0], times: ClipTimes::PerClip(&times), legs: &legs, run_weight: 0.0, moving: true };
        let out = ik.update(&input, &terrain, &cfg).unwrap();
        let tg = out.targets;
        if k % 3 == 0 && k > 60 && k < 200 {
            let a = tg.feet()[0].ankle_world;
            let g = ground_height(&terrain, a.x, a.z).unwrap_or(-9.0);
            println!("{k:4} z {:.2} root {:.3} L sw {} p {:.2} ank ({:.2},{:.3}) sole-gnd {:+.3} alpha {:.2} pelvis {:.3}", z, root.y, out.debug[0].in_swing as u8, out.debug[0].swing_progress, a.z, a.y, a.y-0.1-g, out.predict_alpha[0], tg.pelvis_offset.y);
        }
        for f in 0..2 {
            let d = &out.debug[f];
            if d.in_swing && d.swing_progress == 0.0 {
                println!("{k} foot {f} lift: raw {:?} rejection {:?} hit {:?} plan {:?}", d.raw_landing, d.rejection, d.landing.hit.map(|h| (h.time_of_impact, h.status)), d.plan.map(|p| (p.start_sole, p.end_sole, p.landing)));
            }
        }
    }
}
