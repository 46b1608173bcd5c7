//! The live simulation the viewer shows: a scene (terrain and gait schedule), a character, and two
//! [`Walker`]s on identical input, one predictive and one reactive, stepped at a fixed rate.

use std::path::Path;

use predict_core::config::PredictConfig;
use predict_core::glam::Vec3;
use predict_core::terrain::TriangleTerrain;
use predict_eval::metrics::{Metrics, measure};
use predict_eval::scenes::Scene;
use predict_eval::sim::{Character, Driver, Frame, Heading, Mode, Run, Schedule, Take, Walker};

/// Length of the path every scene provides, metres (the scenes span `z ∈ [−2, 14]`).
const PATH_END: f32 = 12.0;

/// A terrain with its name, triangles (for drawing) and the gait schedule it is walked with.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// Scenario name or file name.
    pub name: String,
    /// Vertices, world space.
    pub vertices: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
    /// The collision terrain.
    pub terrain: TriangleTerrain,
    /// The evaluator's schedule for this scenario.
    pub schedule: Schedule,
}

impl LoadedScene {
    /// A scenario of the evaluator by name (`predict-eval --list`).
    ///
    /// # Errors
    /// A message listing the known names when `name` is not one.
    pub fn scenario(name: &str) -> Result<Self, String> {
        let all = predict_eval::scenarios();
        let Some((scene, schedule)) = all.iter().find(|(s, _)| s.name == name) else {
            let names: Vec<_> = all.iter().map(|(s, _)| s.name.as_str()).collect();
            return Err(format!(
                "unknown scenario `{name}`; known: {}",
                names.join(", ")
            ));
        };
        Self::from_scene(scene.clone(), *schedule)
    }

    /// A glTF terrain file, walked.
    ///
    /// # Errors
    /// The loader's message, naming the file.
    pub fn gltf(path: &Path) -> Result<Self, String> {
        let (vertices, triangles) =
            predict_core::terrain::gltf_triangles(path).map_err(|e| e.to_string())?;
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into(),
        );
        Self::from_scene(
            Scene {
                name,
                vertices,
                triangles,
            },
            Schedule::Walk,
        )
        .map_err(|e| format!("{}: {e}", path.display()))
    }

    fn from_scene(scene: Scene, schedule: Schedule) -> Result<Self, String> {
        let terrain = scene.terrain().map_err(|e| e.to_string())?;
        Ok(Self {
            name: scene.name,
            vertices: scene.vertices,
            triangles: scene.triangles,
            terrain,
            schedule,
        })
    }
}

/// Who walks: the generated biped (blended idle/walk/run) or a motion-capture take.
#[derive(Clone, Debug)]
pub enum Body {
    /// A biped driven by its walk and run clips: the generated one, or a glTF character.
    Biped(Box<Character>),
    /// A BVH take baked on the fly.
    Take(Box<Take>),
}

impl Body {
    /// Whether the character has walks and runs in all six directions (the keyboard's strafes
    /// and backward walk need them; a take plays as recorded).
    #[must_use]
    pub fn has_all_directions(&self) -> bool {
        match self {
            Self::Biped(c) => c
                .supports(Schedule::Spin {
                    period: 1.0,
                    run: false,
                })
                .is_ok(),
            Self::Take(_) => false,
        }
    }

    /// The generated biped.
    #[must_use]
    pub fn generated() -> Self {
        Self::Biped(Box::new(Character::generated()))
    }

    /// Loads a character file: a `.bvh` take, or a `.glb`/`.gltf` biped or quadruped whose walk
    /// and run animations are baked on the fly (curve-bake), in metres.
    ///
    /// # Errors
    /// A message naming the file and what is wrong with it.
    pub fn load(path: &Path) -> Result<Self, String> {
        Self::load_with_unit(path, None)
    }

    /// As [`Body::load`], with `unit` metres per unit of a glTF file (the Fox is in
    /// centimetres: `Some(0.01)`); `None` is metres. BVH takes carry their own unit.
    ///
    /// # Errors
    /// A message naming the file and what is wrong with it.
    pub fn load_with_unit(path: &Path, unit: Option<f32>) -> Result<Self, String> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("bvh") => Take::from_bvh(path)
                .map(|t| Self::Take(Box::new(t)))
                .map_err(|e| e.to_string()),
            Some("glb" | "gltf") => {
                Character::from_gltf(path, unit).map(|c| Self::Biped(Box::new(c)))
            }
            _ => Err(format!(
                "{}: not a character the viewer can load (a .bvh take, or a .glb/.gltf biped)",
                path.display()
            )),
        }
    }

    /// The predictor's configuration sized for this character's feet.
    #[must_use]
    pub fn config(&self) -> PredictConfig {
        match self {
            Self::Biped(c) => c.config(),
            Self::Take(_) => PredictConfig::default(),
        }
    }

    /// Name shown in the UI.
    #[must_use]
    pub fn name(&self) -> &str {
        match self {
            Self::Biped(c) => &c.name,
            Self::Take(t) => &t.name,
        }
    }

    /// Leg proportions.
    #[must_use]
    pub fn rig(&self) -> predict_eval::gait::Rig {
        match self {
            Self::Biped(c) => c.rig,
            Self::Take(t) => t.rig,
        }
    }
}

/// How the gait is chosen each frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// The scenario's schedule (as the evaluator runs it).
    Scripted,
    /// The keyboard: hold W to walk, Shift to run, S backward, A and D to strafe.
    Keyboard,
}

/// One side's recorded run so far.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Every frame since the last restart.
    pub frames: Vec<Frame>,
    /// Metrics over `frames`, refreshed every few frames.
    pub metrics: Option<Metrics>,
}

/// The keys that drive the character under keyboard control.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Steer {
    /// Forward (W).
    pub forward: bool,
    /// Backward (S).
    pub back: bool,
    /// Strafe left (A).
    pub left: bool,
    /// Strafe right (D).
    pub right: bool,
    /// Run (Shift).
    pub run: bool,
}

/// The simulation state shown by the viewer.
#[derive(Clone, Debug)]
pub struct Live {
    /// The scene.
    pub scene: LoadedScene,
    /// The character.
    pub body: Body,
    /// The configuration every step uses (edited live in the panel).
    pub config: PredictConfig,
    /// Gait control.
    pub control: Control,
    /// Keyboard gait state: movement and run weights, eased toward the keys held.
    pub keys: (f32, f32),
    /// Keyboard travel direction relative to the body, eased toward the keys held.
    pub key_heading: Heading,
    /// Simulation rate, frames per second.
    pub fps: u32,
    walkers: [Walker; 2],
    histories: [History; 2],
    last: [Frame; 2],
    weights: (f32, f32),
    lifts: [u32; 2],
    planned: [Vec<Vec3>; 2],
    planned_pelvis: Option<Vec3>,
    phases: Vec<(f32, [f32; 2])>,
    /// The last configuration error, if a step was refused (shown in the UI).
    pub error: Option<String>,
    /// The character's skinned mesh, when it has one.
    pub mesh: Option<crate::skin::SkinnedMesh>,
}

/// Index of the predictive side in [`Live::frame`] and friends.
pub const PREDICTIVE: usize = 0;
/// Index of the reactive side.
pub const REACTIVE: usize = 1;

impl Live {
    /// A simulation at its first frame.
    #[must_use]
    pub fn new(scene: LoadedScene, body: Body, config: PredictConfig, fps: u32) -> Self {
        let walkers = Self::walkers(&scene, &body);
        let mut live = Self {
            scene,
            body,
            config,
            control: Control::Scripted,
            keys: (0.0, 0.0),
            key_heading: Heading::default(),
            fps: fps.max(1),
            walkers,
            histories: [History::default(), History::default()],
            last: [Frame::default(); 2],
            weights: (0.0, 0.0),
            lifts: [0; 2],
            planned: [Vec::new(), Vec::new()],
            planned_pelvis: None,
            phases: Vec::new(),
            error: None,
            mesh: None,
        };
        live.step();
        live
    }

    fn walkers(scene: &LoadedScene, body: &Body) -> [Walker; 2] {
        [Mode::Predictive, Mode::Reactive].map(|m| match body {
            Body::Biped(c) => Walker::for_character(&scene.terrain, m, -1.0, PATH_END + 2.0, c),
            // A take plays by its own root motion, placed so that it crosses the obstacle.
            Body::Take(t) => Walker::for_take(&scene.terrain, m, t),
        })
    }

    /// The scripted schedule when its path ahead is known (a turning one), for the solver's
    /// trajectory; none under keyboard control.
    fn ahead(&self) -> Option<Schedule> {
        let schedule = self.scene.schedule;
        (self.control == Control::Scripted && schedule.turns()).then_some(schedule)
    }

    /// Back to the first frame (keeps scene, character and configuration).
    pub fn restart(&mut self) {
        self.keys = (0.0, 0.0);
        self.key_heading = Heading::default();
        self.reset();
        self.step();
    }

    fn reset(&mut self) {
        self.walkers = Self::walkers(&self.scene, &self.body);
        self.histories = [History::default(), History::default()];
        self.lifts = [0; 2];
        self.planned = [Vec::new(), Vec::new()];
        self.planned_pelvis = None;
        self.phases.clear();
    }

    /// The predictive side's phase curves so far: remaining swing time of each foot (0 in
    /// stance), seconds, against simulated time.
    #[must_use]
    pub fn phases(&self) -> &[(f32, [f32; 2])] {
        &self.phases
    }

    /// Replaces the scene and restarts.
    pub fn set_scene(&mut self, scene: LoadedScene) {
        self.scene = scene;
        self.restart();
    }

    /// Replaces the character and restarts, with the configuration sized for its feet (the
    /// prediction toggle kept).
    pub fn set_body(&mut self, body: Body) {
        let predict = self.config.is_apply_predict_ik;
        self.config = PredictConfig {
            is_apply_predict_ik: predict,
            ..body.config()
        };
        self.body = body;
        self.restart();
    }

    /// Simulated seconds since the restart.
    #[must_use]
    pub fn time(&self) -> f32 {
        self.walkers[PREDICTIVE].time()
    }

    /// The side `is_apply_predict_ik` selects.
    #[must_use]
    pub fn main_side(&self) -> usize {
        if self.config.is_apply_predict_ik {
            PREDICTIVE
        } else {
            REACTIVE
        }
    }

    /// The last frame of a side.
    #[must_use]
    pub fn frame(&self, side: usize) -> &Frame {
        &self.last[side]
    }

    /// The walker of a side (its solver holds the debug record).
    #[must_use]
    pub fn walker(&self, side: usize) -> &Walker {
        &self.walkers[side]
    }

    /// The recorded frames and metrics of a side.
    #[must_use]
    pub fn history(&self, side: usize) -> &History {
        &self.histories[side]
    }

    /// Movement and run weights of the last step.
    #[must_use]
    pub fn weights(&self) -> (f32, f32) {
        self.weights
    }

    /// Whether the run reached its end (the path or the take is used up).
    #[must_use]
    pub fn finished(&self) -> bool {
        match &self.body {
            Body::Biped(_) => match self.control {
                Control::Scripted => self.time() >= self.scene.schedule.duration(),
                Control::Keyboard => self.walkers[PREDICTIVE].travelled().z >= PATH_END,
            },
            Body::Take(t) => self.time() + 1.0 / self.fps as f32 >= t.clip.length(),
        }
    }

    /// The predictive side's planned path of a foot's current swing (ankle positions, one per
    /// frame from lift-off to landing), empty outside swings.
    #[must_use]
    pub fn planned(&self, foot: usize) -> &[Vec3] {
        &self.planned[foot]
    }

    /// Where the predictive side's pelvis is planned to be when the driving swing lands.
    #[must_use]
    pub fn planned_pelvis(&self) -> Option<Vec3> {
        self.planned_pelvis
    }

    /// Movement and run weights at simulated time `t`.
    fn weights_at(&self, t: f32) -> (f32, f32) {
        match self.control {
            Control::Scripted => self.scene.schedule.weights(t),
            Control::Keyboard => self.keys,
        }
    }

    /// Travel direction relative to the body at simulated time `t`: the scenario's (strafes,
    /// turns), forward under keyboard control.
    fn heading_at(&self, t: f32) -> Heading {
        match self.control {
            Control::Scripted => self.scene.schedule.heading(t),
            Control::Keyboard if self.body.has_all_directions() => self.key_heading,
            Control::Keyboard => Heading::default(),
        }
    }

    fn driver(&self, (move_weight, run_weight): (f32, f32), t: f32) -> Driver<'_> {
        match &self.body {
            Body::Biped(character) => Driver::Gait {
                character,
                move_weight,
                run_weight,
                heading: self.heading_at(t),
                ahead: self.ahead(),
            },
            Body::Take(take) => Driver::Take(take),
        }
    }

    /// Runs a copy of the predictive walker ahead over a new swing of `foot` to record the path
    /// the solver will give it and where the pelvis will be at its landing.
    fn forecast(&mut self, foot: usize, duration: f32) {
        let dt = 1.0 / self.fps as f32;
        let mut ahead = self.walkers[PREDICTIVE].clone();
        let mut path = vec![self.last[PREDICTIVE].feet[foot].ankle];
        let mut pelvis = None;
        let steps = (duration * self.fps as f32).ceil() as usize + 2;
        for _ in 0..steps {
            let t = ahead.time() + dt;
            let driver = self.driver(self.weights_at(t), t);
            let Ok(frame) = ahead.step(&self.scene.terrain, driver, &self.config, dt) else {
                break;
            };
            path.push(frame.feet[foot].ankle);
            pelvis = Some(Vec3::new(frame.root.x, frame.pelvis, frame.root.z));
            if !frame.feet[foot].in_swing {
                break;
            }
        }
        self.planned[foot] = path;
        self.planned_pelvis = pelvis;
    }

    /// Advances both sides one frame (`1 / fps`), restarting first when the run has finished.
    pub fn step(&mut self) {
        if self.finished() {
            self.reset();
        }
        let dt = 1.0 / self.fps as f32;
        let time = if self.histories[PREDICTIVE].frames.is_empty() {
            0.0
        } else {
            self.time() + dt
        };
        self.weights = self.weights_at(time);
        let heading = self.heading_at(time);
        let ahead = self.ahead();
        for side in [PREDICTIVE, REACTIVE] {
            let (move_weight, run_weight) = self.weights;
            let driver = match &self.body {
                Body::Biped(character) => Driver::Gait {
                    character,
                    move_weight,
                    run_weight,
                    heading,
                    ahead,
                },
                Body::Take(take) => Driver::Take(take),
            };
            match self.walkers[side].step(&self.scene.terrain, driver, &self.config, dt) {
                Ok(frame) => {
                    self.error = None;
                    self.last[side] = frame;
                    self.histories[side].frames.push(frame);
                    if self.histories[side].frames.len().is_multiple_of(15) {
                        self.histories[side].metrics = Some(self.measure(side));
                    }
                }
                Err(e) => self.error = Some(format!("frame refused: {e}")),
            }
        }
        let ik = self.walkers[PREDICTIVE].ik();
        let output = ik.output();
        let debug: [_; 2] = [ik.debug()[0], ik.debug()[1]];
        let in_swing = [output.in_swing[0], output.in_swing[1]];
        let remaining = [0, 1].map(|f| {
            if in_swing[f] {
                debug[f].predicted_duration * (1.0 - output.swing_progress[f])
            } else {
                0.0
            }
        });
        self.phases.push((self.time(), remaining));
        for (foot, d) in debug.iter().enumerate() {
            if !in_swing[foot] {
                self.planned[foot].clear();
            } else if d.lifts != self.lifts[foot] {
                self.lifts[foot] = d.lifts;
                if let Some(plan) = d.plan {
                    self.forecast(foot, plan.duration);
                }
            }
        }
        if self.walkers[PREDICTIVE].ik().pelvis_plan().is_none() {
            self.planned_pelvis = None;
        }
    }

    /// Eases the keyboard gait toward the keys held over `dt`: W forward, S backward, A and D
    /// strafing left and right (diagonals combine them), Shift to run. The character always
    /// travels along the path; the keys turn the body (at up to 3 rad/s), so the clips of that
    /// direction carry it there.
    pub fn steer(&mut self, keys: Steer, dt: f32) {
        use core::f32::consts::{PI, TAU};
        let toward = |v: f32, on: bool, rate: f32| {
            let target = if on { 1.0 } else { 0.0 };
            v + (target - v).clamp(-rate * dt, rate * dt)
        };
        let (fwd, left) = (
            f32::from(u8::from(keys.forward)) - f32::from(u8::from(keys.back)),
            f32::from(u8::from(keys.left)) - f32::from(u8::from(keys.right)),
        );
        let moving = fwd != 0.0 || left != 0.0;
        self.keys = (
            toward(self.keys.0, moving, 2.0),
            toward(self.keys.1, moving && keys.run, 2.5),
        );
        let h = &mut self.key_heading;
        // Keep the last direction while stopping, so the body does not swing round.
        let target = if moving { left.atan2(fwd) } else { h.angle };
        let gap = (target - h.angle + PI).rem_euclid(TAU) - PI;
        let rate = 3.0;
        let turn = gap.clamp(-rate * dt, rate * dt);
        h.angle = (h.angle + turn + PI).rem_euclid(TAU) - PI;
        h.yaw = 0.0 - h.angle;
        h.yaw_rate = if dt > 0.0 { -turn / dt } else { 0.0 };
        h.hips_back = 0.0;
    }

    /// The evaluator's metrics over a side's frames so far.
    #[must_use]
    pub fn measure(&self, side: usize) -> Metrics {
        let walker = &self.walkers[side];
        let run = Run {
            fps: self.fps,
            frames: self.histories[side].frames.clone(),
            prediction_queries: walker.ik().prediction_queries(),
            reactive_traces: walker.ik().reactive_traces(),
        };
        measure(&run, &self.scene.terrain, &self.config)
    }
}
