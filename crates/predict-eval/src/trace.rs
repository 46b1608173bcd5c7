//! A per-frame dump of a run (`predict-eval --trace FILE.csv`): each foot's animated and solved
//! ankle, its swing state, its foot box's gap to the terrain, the landing predicted for its
//! swing, and the root and pelvis, one CSV row per foot per frame: where in a swing or a stance
//! a penetration or a float happens.

use core::fmt::Write as _;

use predict_core::config::PredictConfig;
use predict_core::terrain::Terrain;

use crate::metrics::foot_gap;
use crate::sim::Run;

/// The CSV header line (with its newline) of [`rows`].
pub const HEADER: &str = "run,character,mode,fps,frame,time,foot,in_swing,raw_ankle_x,raw_ankle_y,raw_ankle_z,ankle_x,ankle_y,ankle_z,gap_mm,predicted_x,predicted_y,predicted_z,root_y,pelvis,over_reach\n";

/// `run`'s frames as CSV rows under [`HEADER`], labelled `scenario`, `character` and `mode`;
/// `gap_mm` is the foot box's gap to `terrain` (negative: penetration; empty: no ground).
#[must_use]
pub fn rows<T: Terrain + ?Sized>(
    scenario: &str,
    character: &str,
    mode: &str,
    run: &Run,
    terrain: &T,
    config: &PredictConfig,
) -> String {
    let mut out = String::new();
    for (k, frame) in run.frames.iter().enumerate() {
        for (f, foot) in frame.feet().iter().enumerate() {
            let gap = foot_gap(terrain, foot, config)
                .map_or(String::new(), |g| format!("{:.1}", g * 1000.0));
            let (px, py, pz) =
                foot.predicted_landing
                    .map_or((String::new(), String::new(), String::new()), |p| {
                        (
                            format!("{:.4}", p.x),
                            format!("{:.4}", p.y),
                            format!("{:.4}", p.z),
                        )
                    });
            let (r, a) = (foot.raw_ankle, foot.ankle);
            let _ = writeln!(
                out,
                "{scenario},{character},{mode},{},{k},{:.4},{f},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{gap},{px},{py},{pz},{:.4},{:.4},{}",
                run.fps,
                frame.time,
                u8::from(foot.in_swing),
                r.x,
                r.y,
                r.z,
                a.x,
                a.y,
                a.z,
                frame.root.y,
                frame.pelvis,
                u8::from(foot.over_reach),
            );
        }
    }
    out
}
