//! The per-frame work: each character's frame input read from its animation player and its
//! animated legs, solved, and the legs and pelvis posed.

use bevy_animation::AnimationPlayer;
use bevy_animation::graph::{AnimationGraph, AnimationGraphHandle, AnimationNodeIndex};
use bevy_asset::Assets;
use bevy_ecs::hierarchy::{ChildOf, Children};
use bevy_ecs::name::Name;
use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;
use bevy_time::Time;
use bevy_transform::components::Transform;
use predict_core::blend::MAX_BLEND_CLIPS;
use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait, RootMotion};
use predict_core::config::PredictConfig;
use predict_core::curve::{Key, Vec3Curve};
use predict_core::glam::{Quat, Vec3};
use predict_core::ik::{TwoBone, solve_two_bone};
use predict_core::phase::{MAX_FEET, PhaseCurves};
use predict_core::predict::{
    ClipTimes, FootIk, FrameInput, LegPose, RootPrediction, SolveError, TrajectoryPoint,
};
use predict_core::terrain::Terrain;

use crate::ground::GroundTerrain;
use crate::rig::{FootIkRig, LegChain};
use crate::{
    BakedClip, CharacterMotion, CharacterTrajectory, FootIkCharacter, ModelForward, RootSource,
};

/// A character's solver and what the plugin knows of its skeleton, added by the plugin to
/// every [`FootIkCharacter`] once its animation player and joints are found. Read it for the
/// solver's output and debug record, or for why the last frame was refused.
#[derive(Component)]
pub struct FootIkSolver {
    ik: FootIk,
    config: PredictConfig,
    rig: FootIkRig,
    player: Entity,
    /// Standing still on the pose the character was first seen in: played when no baked clip
    /// is (an idle that was not baked).
    stand: Clip,
    /// A leg without a toe joint: the ball of the foot in the ankle's frame.
    toe_offsets: [Vec3; MAX_FEET],
    /// Whether each leg's hip is under the pelvis (moved by the pelvis offset).
    under_pelvis: [bool; MAX_FEET],
    /// The root's position and yaw last frame (for a velocity the game did not give).
    last: Option<(Vec3, f32)>,
    /// The root's position this frame, world space.
    root: Vec3,
    legs: [LegPose; MAX_FEET],
    edits: Edits,
    /// Whether [`pose_joints`] undoes `edits` this frame instead of writing them.
    restoring: bool,
    error: Option<SolveError>,
    solved: bool,
    /// The character's trajectory in the model's yaw, this frame (kept: it grows once).
    trajectory: Vec<TrajectoryPoint>,
}

/// The joints' new local transforms, written by [`pose_joints`], each with the animated value
/// it replaced: a joint the animation does not key keeps what was written, and is read as the
/// animated value it replaced the next frame (so the IK never compounds).
#[derive(Clone, Copy, Default)]
struct Edits {
    pelvis: Option<(Entity, Vec3, Vec3)>,
    rotations: [Option<(Entity, Quat, Quat)>; 3 * MAX_FEET],
}

impl Edits {
    /// `local`, read for `joint`, as animated: what this frame's animation left, or, where
    /// the animation did not write it, what the last edit replaced.
    fn animated(&self, joint: Entity, mut local: Transform) -> Transform {
        if let Some((e, written, was)) = self.pelvis
            && e == joint
            && local.translation == written
        {
            local.translation = was;
        }
        for (e, written, was) in self.rotations.iter().flatten() {
            if *e == joint && local.rotation == *written {
                local.rotation = *was;
            }
        }
        local
    }
}

impl FootIkSolver {
    /// The solver (its [`output`](FootIk::output) and [`debug`](FootIk::debug) record).
    #[must_use]
    pub fn ik(&self) -> &FootIk {
        &self.ik
    }

    /// The configuration it solves with.
    #[must_use]
    pub fn config(&self) -> &PredictConfig {
        &self.config
    }

    /// The joints it reads and poses.
    #[must_use]
    pub fn rig(&self) -> &FootIkRig {
        &self.rig
    }

    /// The character's root (its entity's translation) this frame, world space.
    #[must_use]
    pub fn root_position(&self) -> Vec3 {
        self.root
    }

    /// Each leg's animated ankle and toe this frame, root space (before IK).
    #[must_use]
    pub fn animated_legs(&self) -> &[LegPose] {
        &self.legs[..self.rig.legs.len()]
    }

    /// Why the last frame was not solved (the solver refused its input: a clip whose feet
    /// are not the rig's, a non-finite transform, …); the legs were left as animated then.
    #[must_use]
    pub fn last_error(&self) -> Option<SolveError> {
        self.error
    }

    /// Whether the last frame was solved (false also while there is no ground).
    #[must_use]
    pub fn solved(&self) -> bool {
        self.solved
    }
}

/// Why a [`FootIkCharacter`] has no solver yet: no animation player under it, a joint not
/// found, or a leg chain that is not under the character. Tried again every frame (a scene
/// may still be spawning); removed once the solver is made.
#[derive(Component, Clone, Debug, PartialEq, Eq)]
pub struct FootIkSetupError(pub String);

/// A joint's transform relative to `character` (model space) and its local transform, from
/// the local transforms up its parents: what the animation wrote this frame, before
/// propagation. `None` when `joint` is not under `character` (or is 256 deep).
fn model_space(
    get: &impl Fn(Entity) -> Option<(Transform, Option<Entity>)>,
    joint: Entity,
    character: Entity,
) -> Option<(Transform, Transform)> {
    let (local, mut parent) = get(joint)?;
    let mut acc = local;
    for _ in 0..256 {
        match parent {
            Some(p) if p == character => return Some((acc, local)),
            Some(p) => {
                let (t, up) = get(p)?;
                acc = t.mul_transform(acc);
                parent = up;
            }
            None => return None,
        }
    }
    None
}

/// A leg as animated this frame, model space; the toe from `toe_offset` without a toe joint.
fn leg_chain(
    get: &impl Fn(Entity) -> Option<(Transform, Option<Entity>)>,
    leg: &crate::LegJoints,
    character: Entity,
    toe_offset: Vec3,
) -> Option<(LegChain, [Transform; 3])> {
    let (hip, hip_l) = model_space(get, leg.hip, character)?;
    let (knee, knee_l) = model_space(get, leg.knee, character)?;
    let (ankle, ankle_l) = model_space(get, leg.ankle, character)?;
    let toe = match leg.toe {
        Some(t) => model_space(get, t, character)?.0.translation,
        None => ankle.translation + ankle.rotation * toe_offset,
    };
    // A joint's model rotation is its parent's times its own local one.
    let parent = |m: &Transform, l: &Transform| m.rotation * l.rotation.inverse();
    Some((
        LegChain {
            hip: hip.translation,
            knee: knee.translation,
            ankle: ankle.translation,
            toe,
            hip_parent: parent(&hip, &hip_l),
            knee_parent: parent(&knee, &knee_l),
            ankle_parent: parent(&ankle, &ankle_l),
            ankle_rotation: ankle.rotation,
        },
        [hip_l, knee_l, ankle_l],
    ))
}

fn forward_fix(forward: ModelForward) -> Quat {
    match forward {
        ModelForward::PlusZ => Quat::IDENTITY,
        ModelForward::MinusZ => Quat::from_rotation_y(core::f32::consts::PI),
    }
}

/// A clip standing still on these feet (ankle and toe, root space): no swings.
fn stand_clip(feet: &[(Vec3, Vec3)]) -> Result<Clip, String> {
    let length = 1.0;
    let hold = |p: Vec3| {
        Vec3Curve::new(vec![Key::linear(0.0, p), Key::linear(length, p)]).map_err(|e| e.to_string())
    };
    let mut curves = Vec::new();
    for &(ankle, toe) in feet {
        curves.push(FootCurves {
            ankle_root_space: hold(ankle)?,
            toe_root_space: hold(toe)?,
        });
    }
    Ok(Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: "Stand".into(),
        gait: Gait::Idle,
        direction: Direction::F,
        phases: PhaseCurves::new(length, true, vec![vec![]; feet.len()])
            .map_err(|e| e.to_string())?,
        feet: curves,
        sync_markers: Vec::new(),
        root_velocity: Vec3::ZERO,
        root_motion: RootMotion::constant(Vec3::ZERO, length, 0.0),
    })
}

/// The first of `root` and its descendants (breadth first) that `has`.
fn find_under(
    root: Entity,
    children: &Query<&Children>,
    has: impl Fn(Entity) -> bool,
) -> Option<Entity> {
    let mut queue = std::collections::VecDeque::from([root]);
    let mut seen = 0usize;
    while let Some(e) = queue.pop_front() {
        if has(e) {
            return Some(e);
        }
        seen += 1;
        if seen > 100_000 {
            return None;
        }
        if let Ok(kids) = children.get(e) {
            queue.extend(kids.iter());
        }
    }
    None
}

/// Makes the solver of every new character: its animation player found, its joints found (or
/// taken from [`FootIkCharacter::rig`]), its legs measured in the pose it is first seen in.
#[allow(clippy::needless_pass_by_value, clippy::type_complexity)] // a Bevy system's parameters
pub(crate) fn prepare_characters(
    mut commands: Commands,
    new: Query<(Entity, &FootIkCharacter, Option<&FootIkSetupError>), Without<FootIkSolver>>,
    children: Query<&Children>,
    names: Query<&Name>,
    players: Query<(), With<AnimationPlayer>>,
    transforms: Query<(&Transform, Option<&ChildOf>)>,
) {
    for (entity, character, problem) in &new {
        match make_solver(entity, character, &children, &names, &players, &transforms) {
            Ok(solver) => {
                commands
                    .entity(entity)
                    .insert(solver)
                    .remove::<FootIkSetupError>();
            }
            Err(message) => {
                if problem.is_none_or(|p| p.0 != message) {
                    commands.entity(entity).insert(FootIkSetupError(message));
                }
            }
        }
    }
}

fn make_solver(
    entity: Entity,
    character: &FootIkCharacter,
    children: &Query<&Children>,
    names: &Query<&Name>,
    players: &Query<(), With<AnimationPlayer>>,
    transforms: &Query<(&Transform, Option<&ChildOf>)>,
) -> Result<FootIkSolver, String> {
    let player = match character.player {
        Some(p) => p,
        None => find_under(entity, children, |e| players.contains(e))
            .ok_or("no AnimationPlayer on the character or under it")?,
    };
    let rig = match &character.rig {
        Some(r) => r.clone(),
        None => FootIkRig::detect(entity, children, names)?,
    };
    let n = rig.legs.len();
    if n == 0 || n > MAX_FEET {
        return Err(format!("{n} legs: a character has 1 to {MAX_FEET}"));
    }
    let get = |e: Entity| {
        transforms
            .get(e)
            .ok()
            .map(|(t, c)| (*t, c.map(ChildOf::parent)))
    };
    let (root, _) = get(entity).ok_or("the character has no Transform")?;
    let fix = forward_fix(character.forward);
    let to_root = |p: Vec3| fix.inverse() * (root.scale * p);
    let forward_model = fix * Vec3::Z;
    let mut feet = Vec::with_capacity(n);
    let mut toe_offsets = [Vec3::ZERO; MAX_FEET];
    let mut under_pelvis = [false; MAX_FEET];
    for (f, leg) in rig.legs.iter().enumerate() {
        let (chain, _) = leg_chain(&get, leg, entity, Vec3::ZERO)
            .ok_or_else(|| format!("leg {f}: a joint is not under the character"))?;
        if leg.toe.is_none() {
            let shin = chain.knee.distance(chain.ankle);
            toe_offsets[f] = chain.ankle_rotation.inverse() * (forward_model * (0.35 * shin));
        }
        let toe = match leg.toe {
            Some(_) => chain.toe,
            None => chain.ankle + chain.ankle_rotation * toe_offsets[f],
        };
        feet.push((to_root(chain.ankle), to_root(toe)));
        // Whether the pelvis is among the hip's ancestors.
        let mut at = get(leg.hip).and_then(|(_, p)| p);
        for _ in 0..256 {
            match at {
                Some(p) if p == rig.pelvis => {
                    under_pelvis[f] = true;
                    break;
                }
                Some(p) if p != entity => at = get(p).and_then(|(_, up)| up),
                _ => break,
            }
        }
    }
    if !feet.iter().all(|(a, t)| a.is_finite() && t.is_finite()) {
        return Err("the legs' pose is not finite".into());
    }
    let stand = stand_clip(&feet)?;
    let heights: Vec<f32> = feet.iter().map(|(a, _)| a.y.clamp(0.0, 1.0)).collect();
    let (config, ik) = match character.config {
        Some(c) => (c, FootIk::new(n).map_err(|e| e.to_string())?),
        None => {
            let mut c = PredictConfig::default();
            let lowest = heights.iter().copied().fold(f32::INFINITY, f32::min);
            let ankle = lowest.clamp(0.02, 0.5);
            c.foot_height_modify = ankle;
            c.foot_box_trace_half_size.x = ankle * 0.5;
            let ik = FootIk::new(n)
                .and_then(|ik| ik.with_foot_heights(&heights))
                .map_err(|e| e.to_string())?;
            (c, ik)
        }
    };
    config
        .validate()
        .map_err(|e| format!("its configuration: {e}"))?;
    Ok(FootIkSolver {
        ik,
        config,
        rig,
        player,
        stand,
        toe_offsets,
        under_pelvis,
        last: None,
        root: Vec3::ZERO,
        legs: [LegPose::default(); MAX_FEET],
        edits: Edits::default(),
        restoring: false,
        error: None,
        solved: false,
        trajectory: Vec::new(),
    })
}

pub(crate) type Joints<'w, 's> =
    Query<'w, 's, (&'static Transform, Option<&'static ChildOf>), Without<FootIkSolver>>;

pub(crate) type Characters<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static FootIkCharacter,
        &'static mut FootIkSolver,
        &'static Transform,
        Option<&'static CharacterMotion>,
        Option<&'static CharacterTrajectory>,
    ),
>;

pub(crate) type Players<'w, 's> = Query<
    'w,
    's,
    (
        &'static AnimationPlayer,
        Option<&'static AnimationGraphHandle>,
    ),
>;

/// What every character's solve reads besides its terrain.
pub(crate) struct Shared<'a, 'w, 's> {
    pub(crate) time: &'a Time,
    pub(crate) clips: &'a Assets<BakedClip>,
    pub(crate) graphs: &'a Assets<AnimationGraph>,
    pub(crate) players: &'a Players<'w, 's>,
    pub(crate) joints: &'a Joints<'w, 's>,
}

/// The solve systems' parameters but the terrain: the characters and what they read.
#[derive(SystemParam)]
pub(crate) struct Solving<'w, 's> {
    time: Res<'w, Time>,
    clips: Res<'w, Assets<BakedClip>>,
    graphs: Res<'w, Assets<AnimationGraph>>,
    characters: Characters<'w, 's>,
    players: Players<'w, 's>,
    joints: Joints<'w, 's>,
}

impl Solving<'_, '_> {
    /// Every character solved on `terrain`, in parallel (none yet: each gives its joints back
    /// the animation): its animation player and animated legs read, its solver updated, its
    /// joints' new local transforms worked out.
    pub(crate) fn solve_all<T: Terrain + Sync + ?Sized>(&mut self, terrain: Option<&T>) {
        let shared = Shared {
            time: &self.time,
            clips: &self.clips,
            graphs: &self.graphs,
            players: &self.players,
            joints: &self.joints,
        };
        let shared = &shared;
        let dt = shared.time.delta_secs();
        self.characters.par_iter_mut().for_each(
            |(entity, character, mut solver, root, motion, trajectory)| {
                let solver = &mut *solver;
                solver.solved = false;
                let Some(terrain) = terrain else {
                    solver.restore();
                    return;
                };
                let frame = Frame {
                    entity,
                    character,
                    root,
                    motion,
                    trajectory,
                    dt,
                };
                solver.solve(&frame, shared, terrain);
            },
        );
    }
}

/// Solves every character on the meshes of [`GroundTerrain`].
#[allow(clippy::needless_pass_by_value)] // a Bevy system's parameters
pub(crate) fn solve_characters(mut solving: Solving, ground: Res<GroundTerrain>) {
    solving.solve_all(ground.terrain());
}

struct Frame<'a> {
    entity: Entity,
    character: &'a FootIkCharacter,
    root: &'a Transform,
    motion: Option<&'a CharacterMotion>,
    trajectory: Option<&'a CharacterTrajectory>,
    dt: f32,
}

fn yaw_of(rotation: Quat) -> f32 {
    let f = rotation * Vec3::Z;
    f.x.atan2(f.z)
}

impl FootIkSolver {
    /// An unsolved frame: [`pose_joints`] gives the joints the last edit wrote back what it
    /// replaced (where the animation did not write them again), and forgets the edit.
    fn restore(&mut self) {
        self.restoring = true;
    }

    #[allow(clippy::too_many_lines)] // one frame, step by step
    fn solve<T: Terrain + ?Sized>(&mut self, frame: &Frame<'_>, shared: &Shared, terrain: &T) {
        let Shared {
            clips,
            graphs,
            players,
            joints,
            ..
        } = *shared;
        let Frame {
            entity,
            character,
            root,
            motion,
            trajectory,
            dt,
        } = *frame;
        let n = self.rig.legs.len();
        let fix = forward_fix(character.forward);
        let root_rotation = root.rotation * fix;
        let yaw = yaw_of(root_rotation);
        let (velocity, yaw_rate) = match (motion, self.last) {
            (Some(m), _) => (m.velocity, m.yaw_rate),
            (None, Some((p, y))) if dt > 0.0 => {
                let turn = (yaw - y + core::f32::consts::PI).rem_euclid(core::f32::consts::TAU)
                    - core::f32::consts::PI;
                ((root.translation - p) / dt, turn / dt)
            }
            _ => (Vec3::ZERO, 0.0),
        };
        self.last = Some((root.translation, yaw));
        self.root = root.translation;

        // The baked clips that are playing, by graph node, with their weights, times and speeds.
        let mut found: [(AnimationNodeIndex, &Clip, f32, f32, f32); MAX_BLEND_CLIPS] =
            [(AnimationNodeIndex::new(0), &self.stand, 0.0, 0.0, 0.0); MAX_BLEND_CLIPS];
        let mut count = 0;
        if let Ok((player, graph)) = players.get(self.player) {
            let graph = graph.and_then(|g| graphs.get(&g.0));
            for (node, active) in player.playing_animations() {
                let Some((_, handle)) = character.clips.iter().find(|(k, _)| k == node) else {
                    continue;
                };
                let Some(clip) = clips.get(handle) else {
                    continue;
                };
                let node_weight = graph.and_then(|g| g.get(*node)).map_or(1.0, |g| g.weight);
                let weight = active.weight() * node_weight;
                if !(weight > 0.0) || count == MAX_BLEND_CLIPS {
                    continue;
                }
                let speed = if active.is_paused() || active.is_finished() {
                    0.0
                } else {
                    active.speed().max(0.0)
                };
                found[count] = (*node, &clip.0, weight, active.seek_time(), speed);
                count += 1;
            }
        }
        // In graph order (the player's map has none), so a blend's clips keep their places.
        found[..count].sort_unstable_by_key(|c| c.0);
        let mut refs: [&Clip; MAX_BLEND_CLIPS] = [&self.stand; MAX_BLEND_CLIPS];
        let (mut weights, mut times, mut speeds) = (
            [0.0f32; MAX_BLEND_CLIPS],
            [0.0; MAX_BLEND_CLIPS],
            [0.0; MAX_BLEND_CLIPS],
        );
        let (mut total, mut running, mut moving) = (0.0, 0.0, false);
        for (k, &(_, clip, w, t, s)) in found[..count].iter().enumerate() {
            refs[k] = clip;
            (weights[k], times[k], speeds[k]) = (w, t, s);
            total += w;
            if matches!(clip.gait, Gait::Run | Gait::Sprint) {
                running += w;
            }
            moving |= clip.gait != Gait::Idle;
        }
        if count == 0 {
            // No baked clip plays: the character stands on its feet.
            weights[0] = 1.0;
            count = 1;
        }

        // The legs as animated, model space, and the solver's root space.
        let last = self.edits;
        let get = |e: Entity| {
            joints
                .get(e)
                .ok()
                .map(|(t, c)| (last.animated(e, *t), c.map(ChildOf::parent)))
        };
        let to_root = |p: Vec3| fix.inverse() * (root.scale * p);
        let mut chains = [(LegChain::default(), [Transform::IDENTITY; 3]); MAX_FEET];
        for (f, leg) in self.rig.legs.iter().enumerate() {
            let Some(chain) = leg_chain(&get, leg, entity, self.toe_offsets[f]) else {
                self.error = Some(SolveError::BadInput("legs"));
                self.restore();
                return;
            };
            chains[f] = chain;
            self.legs[f] = LegPose {
                ankle: to_root(chain.0.ankle),
                toe: to_root(chain.0.toe),
            };
        }
        let input = FrameInput {
            dt,
            root_position: root.translation,
            root_rotation,
            root_velocity: velocity,
            yaw_rate,
            clips: &refs[..count],
            weights: &weights[..count],
            times: ClipTimes::Unsynced {
                times: &times[..count],
                speeds: &speeds[..count],
            },
            legs: &self.legs[..n],
            run_weight: if total > 0.0 { running / total } else { 0.0 },
            moving,
            root_prediction: match character.root_source {
                RootSource::Velocity => RootPrediction::Velocity,
                RootSource::RootMotion => RootPrediction::RootMotion,
                RootSource::Trajectory => match trajectory {
                    Some(t) if !t.points.is_empty() => {
                        // The entity's yaw to the model's (which way it faces).
                        let turn = yaw_of(fix);
                        self.trajectory.clear();
                        self.trajectory
                            .extend(t.points.iter().map(|p| TrajectoryPoint {
                                yaw: p.yaw + turn,
                                ..*p
                            }));
                        RootPrediction::Trajectory(&self.trajectory)
                    }
                    _ => RootPrediction::Velocity,
                },
            },
        };
        let targets = match self.ik.update(&input, terrain, &self.config) {
            Ok(out) => out.targets,
            Err(e) => {
                self.error = Some(e);
                self.restore();
                return;
            }
        };
        self.error = None;
        self.solved = true;

        // World to model space: world = translation + rotation · (scale ⊙ model).
        let w = character.weight.clamp(0.0, 1.0);
        let inv = root.rotation.inverse();
        let point = |p: Vec3| (inv * (p - root.translation)) / root.scale;
        let vector = |v: Vec3| (inv * v) / root.scale;
        let offset = vector(targets.pelvis_offset) * w;
        let mut edits = Edits::default();
        if let Some((pelvis_local, up)) = get(self.rig.pelvis) {
            // The offset in the pelvis's parent's frame.
            let parent = match up {
                Some(p) if p != entity => model_space(&get, p, entity).map(|m| m.0),
                _ => Some(Transform::IDENTITY),
            };
            if let Some(parent) = parent {
                let local = parent.rotation.inverse() * offset / parent.scale;
                edits.pelvis = Some((
                    self.rig.pelvis,
                    pelvis_local.translation + local,
                    pelvis_local.translation,
                ));
            }
        }
        for (f, leg) in self.rig.legs.iter().enumerate() {
            let (c, [hip_l, knee_l, ankle_l]) = chains[f];
            let shift = if self.under_pelvis[f] {
                offset
            } else {
                Vec3::ZERO
            };
            let bone = TwoBone {
                hip: c.hip + shift,
                knee: c.knee + shift,
                ankle: c.ankle + shift,
            };
            let goal = &targets.feet()[f];
            let target = bone.ankle + (point(goal.ankle_world) - bone.ankle) * w;
            let pole = c.knee - (c.hip + c.ankle) * 0.5;
            let solved = solve_two_bone(&bone, target, pole, 0.999);
            let arc = |from: Vec3, to: Vec3| match (from.try_normalize(), to.try_normalize()) {
                (Some(a), Some(b)) => Quat::from_rotation_arc(a, b),
                _ => Quat::IDENTITY,
            };
            let d1 = arc(bone.knee - bone.hip, solved.knee - bone.hip);
            let d2 = arc(d1 * (bone.ankle - bone.knee), solved.ankle - solved.knee);
            let tilt = Quat::IDENTITY.slerp(inv * goal.tilt * root.rotation, w);
            let d21 = d2 * d1;
            let hip = c.hip_parent.inverse() * d1 * c.hip_parent * hip_l.rotation;
            let knee =
                c.knee_parent.inverse() * d1.inverse() * d2 * d1 * c.knee_parent * knee_l.rotation;
            // The foot keeps its animated rotation, tilted: T·M where the legs' turn moved it.
            let ankle =
                c.ankle_parent.inverse() * d21.inverse() * tilt * c.ankle_parent * ankle_l.rotation;
            edits.rotations[3 * f] = Some((leg.hip, hip.normalize(), hip_l.rotation));
            edits.rotations[3 * f + 1] = Some((leg.knee, knee.normalize(), knee_l.rotation));
            edits.rotations[3 * f + 2] = Some((leg.ankle, ankle.normalize(), ankle_l.rotation));
        }
        self.edits = edits;
    }
}

/// Writes every solved character's joints (the pelvis's translation, the legs' rotations), or
/// undoes the last edit of a character not solved this frame.
pub(crate) fn pose_joints(
    mut solvers: Query<&mut FootIkSolver>,
    mut joints: Query<&mut Transform, Without<FootIkSolver>>,
) {
    for mut solver in &mut solvers {
        let edits = solver.edits;
        if solver.restoring {
            if let Some((e, written, was)) = edits.pelvis
                && let Ok(mut tf) = joints.get_mut(e)
                && tf.translation == written
            {
                tf.translation = was;
            }
            for (e, written, was) in edits.rotations.iter().flatten() {
                if let Ok(mut tf) = joints.get_mut(*e)
                    && tf.rotation == *written
                {
                    tf.rotation = *was;
                }
            }
            solver.edits = Edits::default();
            solver.restoring = false;
            continue;
        }
        if let Some((e, t, _)) = edits.pelvis
            && let Ok(mut tf) = joints.get_mut(e)
        {
            tf.translation = t;
        }
        for (e, r, _) in edits.rotations.iter().flatten() {
            if let Ok(mut tf) = joints.get_mut(*e) {
                tf.rotation = *r;
            }
        }
    }
}
