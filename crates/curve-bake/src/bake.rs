//! Baking a take into a clip.

use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait};
use predict_core::curve::{Key, Vec3Curve};
use predict_core::phase::{FootSwing, PhaseCurves};

use crate::BakeError;
use crate::bones::BoneMap;
use crate::import::bvh::{Bvh, CENTIMETRES};
use crate::phase::{ContactThresholds, PhaseReport, contacts, swings};

/// How to bake.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BakeOptions {
    /// Metres per file unit (BVH: centimetres by default).
    pub unit: f32,
    /// Contact detection thresholds.
    pub thresholds: ContactThresholds,
}

impl Default for BakeOptions {
    fn default() -> Self {
        Self {
            unit: CENTIMETRES,
            thresholds: ContactThresholds::default(),
        }
    }
}

/// A baked clip and what detection found.
#[derive(Clone, Debug)]
pub struct Baked {
    /// The clip, validated.
    pub clip: Clip,
    /// Detected swings per foot (the clip's phases hold the same swings).
    pub report: PhaseReport,
    /// Lowest ankle height of each foot over the take, root space, metres.
    pub lowest_ankle: Vec<f32>,
    /// Lowest toe height of each foot over the take, root space, metres.
    pub lowest_toe: Vec<f32>,
    /// Joint names of the source.
    pub joints: Vec<String>,
    /// The legs as measured over the take.
    pub legs: LegMeasures,
}

/// Leg proportions measured from a take (means over its frames), metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegMeasures {
    /// Height of the upper-leg joints above the floor.
    pub hip_height: f32,
    /// Half the distance between the two upper-leg joints.
    pub hip_half_width: f32,
    /// Upper-leg joint to knee.
    pub thigh: f32,
    /// Knee to ankle.
    pub shin: f32,
}

/// Gait and direction from a file or clip name: `walk`, `run`, `dash`/`sprint`; `back`,
/// `left`, `right` (`walk-left_normal_001` is a walk to the left).
#[must_use]
pub fn classify(name: &str) -> (Gait, Direction) {
    let n = name.to_ascii_lowercase();
    let gait = if n.contains("dash") || n.contains("sprint") {
        Gait::Sprint
    } else if n.contains("run") {
        Gait::Run
    } else if n.contains("idle") {
        Gait::Idle
    } else {
        Gait::Walk
    };
    let direction = if n.contains("back") {
        Direction::B
    } else if n.contains("left") {
        Direction::LF
    } else if n.contains("right") {
        Direction::RF
    } else {
        Direction::F
    };
    (gait, direction)
}

/// Bakes a BVH take: root-relative ankle and toe curves at every frame, foot phases detected
/// from the motion (every step of the take; the clip does not loop), root motion as velocity.
///
/// The root is the hips projected onto the ground (the take's floor, `y = 0`), facing the
/// take's mean hip heading (+Z forward, +X left).
///
/// # Errors
/// [`BakeError`] for an unreadable or malformed file, missing joints, or a take in which no
/// foot completes a swing (a short take may leave one foot without any: its swing started
/// before the take or ends after it).
pub fn bake_bvh(path: &Path, options: &BakeOptions) -> Result<Baked, BakeError> {
    let bvh = Bvh::load(path, options.unit)?;
    let names: Vec<&str> = bvh.joints.iter().map(|j| j.name.as_str()).collect();
    let bones = BoneMap::detect(&names, path)?;
    let poses: Vec<Vec<(Vec3, Quat)>> = (0..bvh.frames.len()).map(|f| bvh.pose(f)).collect();
    let dt = bvh.frame_time;
    // Heading: from the right hip to the left hip is the character's left; forward = left × up.
    // With +X left, +Y up and +Z forward, X × Y = Z: forward is left × up.
    let mut forward = Vec3::ZERO;
    for p in &poses {
        let left = p[bones.feet[0].hip].0 - p[bones.feet[1].hip].0;
        forward += Vec3::new(left.x, 0.0, left.z).cross(Vec3::Y);
    }
    let forward = forward.try_normalize().unwrap_or(Vec3::Z);
    let yaw = forward.x.atan2(forward.z);
    let to_root = Quat::from_rotation_y(-yaw);
    let root_at = |p: &[(Vec3, Quat)]| {
        let h = p[bones.pelvis].0;
        Vec3::new(h.x, 0.0, h.z)
    };
    let (l, r) = (bones.feet[0], bones.feet[1]);
    let legs = LegMeasures {
        hip_height: mean(&poses, |p| (p[l.hip].0.y + p[r.hip].0.y) * 0.5),
        hip_half_width: mean(&poses, |p| p[l.hip].0.distance(p[r.hip].0) * 0.5),
        thigh: mean(&poses, |p| p[l.hip].0.distance(p[l.knee].0)),
        shin: mean(&poses, |p| p[l.knee].0.distance(p[l.ankle].0)),
    };
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("clip")
        .to_string();
    let mut feet = Vec::new();
    let mut report = PhaseReport::default();
    let mut lowest_ankle = Vec::new();
    let mut lowest_toe = Vec::new();
    for (side, leg) in bones.feet.iter().enumerate() {
        let ankle_w: Vec<Vec3> = poses.iter().map(|p| p[leg.ankle].0).collect();
        let toe_w: Vec<Vec3> = poses.iter().map(|p| p[leg.toe].0).collect();
        let c = contacts(&ankle_w, &toe_w, dt, &options.thresholds);
        let s = swings(&c, dt, options.thresholds.min_swing);
        report.swings.push(s);
        let rel = |w: &[Vec3]| -> Vec<Key<Vec3>> {
            poses
                .iter()
                .enumerate()
                .map(|(f, p)| Key::linear(f as f32 * dt, to_root * (w[f] - root_at(p))))
                .collect()
        };
        let ankle = rel(&ankle_w);
        lowest_ankle.push(
            ankle
                .iter()
                .map(|k| k.value.y)
                .fold(f32::INFINITY, f32::min),
        );
        let toe = rel(&toe_w);
        lowest_toe.push(toe.iter().map(|k| k.value.y).fold(f32::INFINITY, f32::min));
        let invalid = |e: predict_core::curve::CurveError| BakeError::Phases {
            path: path.to_path_buf(),
            message: format!("foot {side}: {e}"),
        };
        feet.push(FootCurves {
            ankle_root_space: Vec3Curve::new(ankle).map_err(invalid)?,
            toe_root_space: Vec3Curve::new(toe).map_err(invalid)?,
        });
    }
    if report.swings.iter().all(Vec::is_empty) {
        return Err(BakeError::Phases {
            path: path.to_path_buf(),
            message: "no foot completes a swing inside the take".into(),
        });
    }
    let length = bvh.length();
    let phases = PhaseCurves::new(
        length,
        false,
        report
            .swings
            .iter()
            .map(|s| {
                s.iter()
                    .map(|w| FootSwing::new(w.lift_off, w.landing - w.lift_off))
                    .collect()
            })
            .collect(),
    )
    .map_err(|e| BakeError::Phases {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let travel = root_at(&poses[poses.len() - 1]) - root_at(&poses[0]);
    let (gait, by_words) = classify(&stem);
    let direction = crate::layout::direction_of(&stem).unwrap_or(by_words);
    let clip = Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: stem,
        gait,
        direction,
        phases,
        feet,
        sync_markers: Vec::new(),
        root_velocity: to_root * travel / length.max(1e-6),
    };
    clip.validate().map_err(|e| BakeError::Phases {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(Baked {
        clip,
        report,
        lowest_ankle,
        lowest_toe,
        joints: names.iter().map(|s| (*s).to_string()).collect(),
        legs,
    })
}

/// Joint world transforms of one frame.
type Pose = [(Vec3, Quat)];

/// The mean of `f` over every frame's pose.
fn mean(poses: &[Vec<(Vec3, Quat)>], f: impl Fn(&Pose) -> f32) -> f32 {
    poses.iter().map(|p| f(p)).sum::<f32>() / poses.len().max(1) as f32
}

/// Writes `clip` as pretty JSON to `path` atomically (a temporary file, then a rename), refusing
/// to replace an existing file unless `force`.
///
/// # Errors
/// [`BakeError::Exists`] or [`BakeError::Io`].
pub fn write_clip(clip: &Clip, path: &Path, force: bool) -> Result<(), BakeError> {
    if path.exists() && !force {
        return Err(BakeError::Exists {
            path: path.to_path_buf(),
        });
    }
    let text = serde_json::to_string_pretty(clip).expect("clips serialise");
    let tmp: PathBuf = path.with_extension("json.tmp");
    let io = |source| BakeError::Io {
        path: path.to_path_buf(),
        source,
    };
    std::fs::write(&tmp, text).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// Reads a clip written by [`write_clip`].
///
/// # Errors
/// [`BakeError::Io`] or [`BakeError::Phases`] for JSON that is not a valid clip.
pub fn read_clip(path: &Path) -> Result<Clip, BakeError> {
    let text = std::fs::read_to_string(path).map_err(|source| BakeError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let clip: Clip = serde_json::from_str(&text).map_err(|e| BakeError::Phases {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    clip.validate().map_err(|e| BakeError::Phases {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(clip)
}
