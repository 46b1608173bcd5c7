//! The cost of a lift-off on avian3d's physics world (`AvianTerrain`, feature `avian`) against
//! predict-core's own BVH of the same triangles (`TriangleTerrain`), in one process.
//!
//! `cargo bench -p predict-bevy --features avian --bench avian [-- REPEATS]` (default 50).
//! The generated biped walks 10 s over the mixed scene (stairs, bumps, a slope) and over the
//! 15 cm stairs, its legs read from the walk's curves; every frame in which a foot lifts off is
//! timed again `REPEATS` times from the solver's state before it, on each terrain in turn, and
//! the median over the lift-offs is reported, with the largest distance between the two
//! terrains' planned landings.

#![allow(missing_docs, unreachable_pub)]

use std::time::Instant;

use bevy_app::App;
use bevy_ecs::system::SystemState;
use bevy_transform::components::Transform;
use predict_bevy::avian::avian3d::prelude::{
    Collider, PhysicsPlugins, RigidBody, SpatialQuery, SpatialQueryFilter,
};
use predict_bevy::avian::{AvianColliders, AvianTerrain};
use predict_bevy::predict_core::glam::{Quat, Vec3};
use predict_bevy::predict_core::predict::{ClipTimes, FootIk, FrameInput, LegPose};
use predict_bevy::predict_core::terrain::{Terrain, TriangleTerrain};
use predict_eval::scenes::{self, Scene};
use predict_eval::sim::{Character, RootProfile};

const FPS: f32 = 60.0;

/// One frame of the walk: root, velocity and legs at time `t`.
struct Input {
    root: Vec3,
    velocity: Vec3,
    clip_time: f32,
    legs: [LegPose; 2],
}

fn inputs(c: &Character, terrain: &TriangleTerrain, seconds: f32) -> Vec<Input> {
    let speed = c.walk.root_velocity.z;
    let profile = RootProfile::new(terrain, -1.0, 14.0);
    let frames = (seconds * FPS) as usize;
    (0..frames)
        .map(|k| {
            let t = k as f32 / FPS;
            let z = speed * t;
            let (y, slope) = profile.at(z);
            let clip_time = t % c.walk.length();
            Input {
                root: Vec3::new(0.0, y, z),
                velocity: Vec3::new(0.0, slope * speed, speed),
                clip_time,
                legs: [0, 1].map(|f| LegPose {
                    ankle: c.walk.ankle_root_space(f, clip_time),
                    toe: c.walk.toe_root_space(f, clip_time),
                }),
            }
        })
        .collect()
}

/// Per lift-off: the median time of its frame (µs) and each foot's planned landing after it.
struct LiftOffs {
    micros: Vec<f64>,
    landings: Vec<[Option<Vec3>; 2]>,
}

fn lift_offs<T: Terrain + ?Sized>(
    c: &Character,
    inputs: &[Input],
    terrain: &T,
    repeats: usize,
) -> LiftOffs {
    let config = c.config();
    let mut ik = FootIk::new(2).unwrap();
    let clips = [&c.walk];
    let mut out = LiftOffs {
        micros: Vec::new(),
        landings: Vec::new(),
    };
    let mut swinging = [false; 4];
    for (k, f) in inputs.iter().enumerate() {
        let times = [f.clip_time];
        let input = FrameInput {
            dt: if k == 0 { 0.0 } else { 1.0 / FPS },
            root_position: f.root,
            root_rotation: Quat::IDENTITY,
            root_velocity: f.velocity,
            yaw_rate: 0.0,
            clips: &clips,
            weights: &[1.0],
            times: ClipTimes::Unsynced {
                times: &times,
                speeds: &[1.0],
            },
            legs: &f.legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: Default::default(),
        };
        let before = ik.clone();
        let in_swing = ik.update(&input, terrain, &config).unwrap().in_swing;
        let lifted = (0..2).any(|s| in_swing[s] && !swinging[s]);
        swinging = in_swing;
        if !lifted {
            continue;
        }
        let mut samples: Vec<f64> = (0..repeats)
            .map(|_| {
                let mut again = before.clone();
                let clock = Instant::now();
                again.update(&input, terrain, &config).unwrap();
                clock.elapsed().as_secs_f64() * 1e6
            })
            .collect();
        samples.sort_by(f64::total_cmp);
        out.micros.push(samples[samples.len() / 2]);
        out.landings
            .push([0, 1].map(|s| ik.debug()[s].plan.map(|p| p.landing)));
    }
    out
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The scene as a static trimesh collider in an app with avian's plugins, stepped until its
/// collider tree holds it.
fn physics_app(scene: &Scene) -> App {
    let mut app = App::new();
    app.add_plugins((
        bevy_app::TaskPoolPlugin::default(),
        bevy_time::TimePlugin,
        bevy_transform::TransformPlugin,
        PhysicsPlugins::default(),
    ));
    app.world_mut().spawn((
        RigidBody::Static,
        Collider::trimesh(scene.vertices.clone(), scene.triangles.clone()),
        Transform::IDENTITY,
    ));
    app.finish();
    app.cleanup();
    for _ in 0..3 {
        app.update();
    }
    app
}

fn main() {
    let repeats: usize = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .map_or(50, |a| a.parse().expect("REPEATS: a number"));
    let c = Character::generated();
    for scene in [scenes::mixed(), scenes::stairs(15, true)] {
        let terrain = scene.terrain().unwrap();
        let inputs = inputs(&c, &terrain, 10.0);
        let mut app = physics_app(&scene);
        // Every collider: the scene is all there is.
        let filter = SpatialQueryFilter::default();
        // Each terrain twice, in turn (the machine's speed drifts).
        let mut bvh = Vec::new();
        let mut physics = Vec::new();
        let mut mesh_landings = Vec::new();
        let mut avian_landings = Vec::new();
        for _ in 0..2 {
            let mine = lift_offs(&c, &inputs, &terrain, repeats);
            bvh.extend(mine.micros);
            mesh_landings = mine.landings;
            let mut state = SystemState::<(SpatialQuery, AvianColliders)>::new(app.world_mut());
            let (query, colliders) = state.get(app.world()).unwrap();
            let avian = AvianTerrain::new(&query, &colliders, &filter);
            let theirs = lift_offs(&c, &inputs, &avian, repeats);
            physics.extend(theirs.micros);
            avian_landings = theirs.landings;
        }
        let worst = mesh_landings
            .iter()
            .zip(&avian_landings)
            .flat_map(|(a, b)| (0..2).filter_map(move |s| Some(a[s]?.distance(b[s]?))))
            .fold(0.0_f32, f32::max);
        let (b, p) = (median(bvh), median(physics));
        println!(
            "{}: {} lift-offs; a lift-off {b:.2} µs on TriangleTerrain, {p:.2} µs on avian3d \
             ({:.2}×); landings within {:.4} mm",
            scene.name,
            mesh_landings.len(),
            p / b,
            worst * 1e3
        );
    }
}
