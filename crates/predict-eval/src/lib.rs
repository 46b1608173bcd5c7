//! # predict-eval
//!
//! The proof that prediction is worth having (BENCHMARK.md): generated scenes and a generated
//! biped, a headless simulation that drives the same character over the same terrain with the
//! same frames once with reactive foot IK and once with prediction, and the motion-quality
//! metrics of both.
//!
//! - [`gait`]: the procedural biped and its walk, run and idle clips.
//! - [`scenes`]: terrains for every scenario.
//! - [`sim`]: the simulation.
//! - [`export`]: the scenes as `.glb` files (`predict-eval --write-assets assets/terrain`).
//! - [`character_glb`]: the biped as a skinned `.glb` with its clips
//!   (`predict-eval --write-character assets/character/generated_biped.glb`).
//! - [`plot`]: PNG plots of sole and pelvis heights, reactive against predictive.
//! - [`metrics`]: penetration, swing collisions, float, skating, pelvis jerk, landing error,
//!   reaction lead and over-reach.
//! - [`trace`]: a per-frame CSV of a run (`predict-eval --trace FILE.csv`).

pub mod character_glb;
pub mod export;
pub mod gait;
pub mod metrics;
pub mod plot;
pub mod scenes;
pub mod sim;
pub mod trace;

use predict_core::clip::Direction;
use predict_core::terrain::{TerrainError, TriangleTerrain};

impl scenes::Scene {
    /// The scene as a terrain.
    ///
    /// # Errors
    /// [`TerrainError`] if the triangles are invalid (never for the generated scenes).
    pub fn terrain(&self) -> Result<TriangleTerrain, TerrainError> {
        TriangleTerrain::new(self.vertices.clone(), self.triangles.clone())
    }
}

/// Every scenario the evaluator runs, with its gait schedule: each scene of [`scenes::all`]
/// walked, then runs, walk→run switches and idle→walk→idle on flat ground and stairs, then the
/// directional schedules (strafes and backward walks up stairs; a weaving path and a body
/// spinning as it travels, on flat ground and stairs), which need clips in all six directions.
#[must_use]
pub fn scenarios() -> Vec<(scenes::Scene, sim::Schedule)> {
    let mut v: Vec<(scenes::Scene, sim::Schedule)> = scenes::all()
        .into_iter()
        .map(|s| (s, sim::Schedule::Walk))
        .collect();
    let mut f = scenes::flat();
    f.name = "flat_run".into();
    v.push((f, sim::Schedule::Run));
    let mut s = scenes::stairs(15, true);
    s.name = "stairs_up_15cm_run".into();
    v.push((s, sim::Schedule::Run));
    let mut f = scenes::flat();
    f.name = "flat_walk_to_run".into();
    v.push((f, sim::Schedule::WalkToRun { at: 2.0 }));
    let mut s = scenes::stairs(15, true);
    s.name = "stairs_up_15cm_walk_to_run".into();
    v.push((s, sim::Schedule::WalkToRun { at: 2.0 }));
    let mut i = scenes::flat();
    i.name = "flat_idle_walk_idle".into();
    v.push((
        i,
        sim::Schedule::IdleWalkIdle {
            start: 1.0,
            stop: 5.0,
        },
    ));
    // The other five directions up the stairs, and a body turning round and round as it goes.
    for d in [
        Direction::B,
        Direction::LF,
        Direction::RF,
        Direction::LB,
        Direction::RB,
    ] {
        let schedule = sim::Schedule::Strafe {
            direction: d,
            run: false,
        };
        let mut s = scenes::stairs(15, true);
        s.name = format!("stairs_up_15cm_{}", schedule.name());
        v.push((s, schedule));
    }
    let spin = sim::Schedule::Spin {
        period: 4.0,
        run: false,
    };
    let slalom = sim::Schedule::Slalom {
        amplitude: 25f32.to_radians(),
        period: 4.0,
    };
    for (mut s, schedule) in [
        (scenes::flat(), slalom),
        (scenes::stairs(15, true), slalom),
        (scenes::flat(), spin),
        (scenes::stairs(15, true), spin),
    ] {
        s.name = format!("{}_{}", s.name, schedule.name());
        v.push((s, schedule));
    }
    v
}
