//! Baking a take into a clip.

use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait, RootMotion};
use predict_core::curve::{FloatCurve, Key, Vec3Curve};
use predict_core::phase::{FootSwing, PhaseCurves, PhasePlacement};

use crate::BakeError;
use crate::bones::{BoneMap, MappingFile};
use crate::import::bvh::{Bvh, CENTIMETRES};
use crate::phase::{ContactThresholds, PhaseReport, contacts, loop_contacts, swings, take_swings};

/// How to bake.
#[derive(Clone, Debug, PartialEq)]
pub struct BakeOptions {
    /// Metres per file unit; `None` takes the format's own: centimetres for BVH, metres for
    /// glTF.
    pub unit: Option<f32>,
    /// Contact detection thresholds.
    pub thresholds: ContactThresholds,
    /// Samples per second for glTF animations (BVH takes keep their own frames).
    pub sample_rate: f32,
    /// Joint names overriding bone detection.
    pub mapping: Option<MappingFile>,
    /// Explicit foot phases per clip name (`"*"`: every clip), SPEC §2.1's parameters with
    /// placement rules (a) and (c): they replace the detected phases of a looping clip, and
    /// where detection disagrees by more than `phase_tolerance` the bake warns.
    pub phases: std::collections::BTreeMap<String, PhasePlacement>,
    /// Seconds by which detected and given lift-offs or landings may differ without a warning.
    pub phase_tolerance: f32,
}

impl Default for BakeOptions {
    fn default() -> Self {
        Self {
            unit: None,
            thresholds: ContactThresholds::default(),
            sample_rate: 60.0,
            mapping: None,
            phases: std::collections::BTreeMap::new(),
            phase_tolerance: 0.08,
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
    /// Each foot's leg as measured over the take, in the clip's foot order.
    pub limbs: Vec<Limb>,
    /// Where detection disagrees with explicitly given phases, one line each.
    pub warnings: Vec<String>,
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

/// One leg measured from a take (means over its frames): where its upper joint sits in root
/// space and which way its middle joint bends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limb {
    /// Upper joint (hip or shoulder), root space (+X left, +Y up from the floor, +Z forward).
    pub hip: Vec3,
    /// Upper joint to middle joint (knee or elbow).
    pub thigh: f32,
    /// Middle joint to ankle (or wrist).
    pub shin: f32,
    /// Whether the middle joint bends forward (a knee) rather than backward (a quadruped's elbow
    /// or hock): the sign of the knee's offset from the hip–ankle line along the heading.
    pub bends_forward: bool,
}

/// The longest glTF animation baked, seconds: an hour of locomotion (a key time past it is
/// sooner a broken file than a clip).
pub const MAX_ANIMATION_SECONDS: f32 = 3600.0;

/// Reads a `--phases` file (JSON): explicit foot phases per clip name (`"*"` for every clip),
/// each a [`PhasePlacement`].
///
/// # Errors
/// [`BakeError::Io`] or [`BakeError::Parse`] naming the file and line.
pub fn read_phases(
    path: &Path,
) -> Result<std::collections::BTreeMap<String, PhasePlacement>, BakeError> {
    let text = std::fs::read_to_string(path).map_err(|source| BakeError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| BakeError::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        message: e.to_string(),
    })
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
/// from the motion (every step of the take; the clip does not loop), and the root's motion.
///
/// The root is the hips projected onto the ground (the take's floor, `y = 0`), heading the way
/// the hips face, averaged over about a stride (+Z forward, +X left); its motion relative to
/// the take's start is the clip's [`RootMotion`], and the foot curves are relative to it at
/// each frame, so a root played by that motion puts the feet where the take has them.
///
/// # Errors
/// [`BakeError`] for an unreadable or malformed file, missing joints, or a take in which no
/// foot completes a swing (a short take may leave one foot without any: its swing started
/// before the take or ends after it).
pub fn bake_bvh(path: &Path, options: &BakeOptions) -> Result<Baked, BakeError> {
    let bvh = Bvh::load(path, options.unit.unwrap_or(CENTIMETRES))?;
    bake_bvh_take(&bvh, path, options)
}

/// [`bake_bvh`] of BVH text already in memory; `path` names it in errors and gives the clip its
/// name.
///
/// # Errors
/// As [`bake_bvh`].
pub fn bake_bvh_text(text: &str, path: &Path, options: &BakeOptions) -> Result<Baked, BakeError> {
    let bvh =
        Bvh::parse(text, options.unit.unwrap_or(CENTIMETRES)).map_err(|(line, message)| {
            BakeError::Parse {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
    bake_bvh_take(&bvh, path, options)
}

fn bake_bvh_take(bvh: &Bvh, path: &Path, options: &BakeOptions) -> Result<Baked, BakeError> {
    let names: Vec<String> = bvh.joints.iter().map(|j| j.name.clone()).collect();
    let parents: Vec<Option<usize>> = bvh.joints.iter().map(|j| j.parent).collect();
    let poses: Vec<Vec<(Vec3, Quat)>> = (0..bvh.frames.len()).map(|f| bvh.pose(f)).collect();
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("clip")
        .to_string();
    bake_sampled(
        &Sampled {
            path,
            name: stem,
            names,
            parents,
            poses,
            dt: bvh.frame_time,
            length: bvh.length(),
        },
        options,
    )
}

/// One glTF animation's name and its bake.
pub type AnimationBake = (String, Result<Baked, BakeError>);

/// Bakes every animation of a glTF file (`.glb` / `.gltf`) that has a gait, each into one clip
/// named after the animation, sampled at `options.sample_rate`. Clips whose root barely travels
/// (game loops: the feet slide back under a root that stays put) are baked as looping, with
/// the root velocity the stance feet imply; others as takes with their own root motion.
///
/// Returns one result per animation, in file order, so one bad animation (an idle, a dance)
/// does not lose the others.
///
/// # Errors
/// The outer error for an unreadable or malformed file or one without animations; inner errors
/// name the animation (missing joints, no complete swing).
pub fn bake_gltf(path: &Path, options: &BakeOptions) -> Result<Vec<AnimationBake>, BakeError> {
    bake_gltf_clips(&crate::import::gltf::GltfClips::load(path)?, path, options)
}

/// [`bake_gltf`] of a `.glb` (or a `.gltf` with embedded buffers) already in memory; `path`
/// names it in errors.
///
/// # Errors
/// As [`bake_gltf`]; a buffer in a separate file is refused.
pub fn bake_gltf_slice(
    bytes: &[u8],
    path: &Path,
    options: &BakeOptions,
) -> Result<Vec<AnimationBake>, BakeError> {
    bake_gltf_clips(
        &crate::import::gltf::GltfClips::from_slice(bytes, path)?,
        path,
        options,
    )
}

fn bake_gltf_clips(
    file: &crate::import::gltf::GltfClips,
    path: &Path,
    options: &BakeOptions,
) -> Result<Vec<AnimationBake>, BakeError> {
    let names: Vec<String> = file
        .joint_names()
        .iter()
        .map(|s| (*s).to_string())
        .collect();
    let mut out = Vec::new();
    for (a, anim) in file.animations.iter().enumerate() {
        let result = (|| {
            if !(anim.length > 0.0) {
                return Err(BakeError::Phases {
                    path: path.to_path_buf(),
                    message: format!("animation {}: zero length", anim.name),
                });
            }
            if anim.length > MAX_ANIMATION_SECONDS {
                return Err(BakeError::Phases {
                    path: path.to_path_buf(),
                    message: format!(
                        "animation {}: {} s long; at most {MAX_ANIMATION_SECONDS} s are baked",
                        anim.name, anim.length
                    ),
                });
            }
            let rate = options.sample_rate.max(1.0);
            let frames = (anim.length * rate).round().max(2.0) as usize;
            let dt = anim.length / frames as f32;
            let unit = options.unit.unwrap_or(1.0);
            let poses: Vec<Vec<(Vec3, Quat)>> = (0..=frames)
                .map(|f| {
                    let all = file.pose(a, f as f32 * dt);
                    file.joints
                        .iter()
                        .map(|&j| (all[j].0 * unit, all[j].1))
                        .collect()
                })
                .collect();
            let parents = file
                .joints
                .iter()
                .map(|&j| {
                    file.parent(j)
                        .and_then(|p| file.joints.iter().position(|&k| k == p))
                })
                .collect();
            bake_sampled(
                &Sampled {
                    path,
                    name: anim.name.clone(),
                    names: names.clone(),
                    parents,
                    poses,
                    dt,
                    length: anim.length,
                },
                options,
            )
            .map_err(|e| match e {
                BakeError::Phases { path, message } => BakeError::Phases {
                    path,
                    message: format!("animation {}: {message}", anim.name),
                },
                other => other,
            })
        })();
        out.push((anim.name.clone(), result));
    }
    Ok(out)
}

/// What baking one file gave: its clips, and the animations left out with the reason.
#[derive(Debug)]
pub struct FileBake {
    /// Baked clips, in file order.
    pub baked: Vec<Baked>,
    /// Animations that could not be baked and were not asked for by name (an idle, a dance).
    pub skipped: Vec<(String, BakeError)>,
}

/// Bakes a BVH take or the animations of a glTF file, chosen by extension. `only` names the
/// glTF animations to bake (all when empty); a named one that fails is an error, as is a file
/// none of whose animations bakes.
///
/// # Errors
/// [`BakeError`] naming the file (and the animation).
pub fn bake_file(
    path: &Path,
    options: &BakeOptions,
    only: &[String],
) -> Result<FileBake, BakeError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("bvh") => Ok(FileBake {
            baked: vec![bake_bvh(path, options)?],
            skipped: Vec::new(),
        }),
        Some("glb" | "gltf") => {
            let all = bake_gltf(path, options)?;
            if let Some(name) = only.iter().find(|n| !all.iter().any(|(a, _)| a == *n)) {
                return Err(BakeError::Phases {
                    path: path.to_path_buf(),
                    message: format!(
                        "no animation named `{name}`; the file has: {}",
                        all.iter()
                            .map(|(a, _)| a.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                });
            }
            let mut out = FileBake {
                baked: Vec::new(),
                skipped: Vec::new(),
            };
            for (name, result) in all {
                let chosen = only.is_empty() || only.contains(&name);
                match result {
                    Ok(b) if chosen => out.baked.push(b),
                    Err(e) if !only.is_empty() && chosen => return Err(e),
                    Err(e) if only.is_empty() => out.skipped.push((name, e)),
                    _ => {}
                }
            }
            if out.baked.is_empty() {
                return Err(BakeError::Phases {
                    path: path.to_path_buf(),
                    message: format!(
                        "no animation could be baked: {}",
                        out.skipped
                            .iter()
                            .map(|(n, e)| format!("{n} ({e})"))
                            .collect::<Vec<_>>()
                            .join("; ")
                    ),
                });
            }
            Ok(out)
        }
        _ => Err(BakeError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: "not a .bvh, .glb or .gltf file".into(),
        }),
    }
}

/// Joint world transforms sampled every `dt` from time 0 to `length` (the last sample at
/// `length`).
struct Sampled<'a> {
    path: &'a Path,
    name: String,
    names: Vec<String>,
    parents: Vec<Option<usize>>,
    poses: Vec<Vec<(Vec3, Quat)>>,
    dt: f32,
    length: f32,
}

/// Component-wise median of horizontal vectors (`Vec3::ZERO` for none).
fn median_xz(v: &mut [Vec3]) -> Vec3 {
    if v.is_empty() {
        return Vec3::ZERO;
    }
    let mid = v.len() / 2;
    v.sort_by(|a, b| a.x.total_cmp(&b.x));
    let x = v[mid].x;
    v.sort_by(|a, b| a.z.total_cmp(&b.z));
    Vec3::new(x, 0.0, v[mid].z)
}

/// Lift-offs and landings in a looping clip of `n` samples: contacts are read cyclically, so a
/// swing across the loop seam is one swing.
fn looping_swings(contact: &[bool], dt: f32, min_swing: f32) -> Vec<crate::phase::DetectedSwing> {
    let n = contact.len();
    let Some(start) = contact.iter().position(|&c| c) else {
        return Vec::new();
    };
    // Rotate so the sequence starts in contact, and close it with that contact again.
    let mut rotated: Vec<bool> = (0..n).map(|i| contact[(start + i) % n]).collect();
    rotated.push(true);
    let length = n as f32 * dt;
    let shift = start as f32 * dt;
    let mut out: Vec<_> = swings(&rotated, dt, min_swing)
        .into_iter()
        .map(|s| {
            // Back to clip time; a swing lifting past the end wraps to the start.
            let wrap = if s.lift_off + shift >= length {
                length
            } else {
                0.0
            };
            crate::phase::DetectedSwing {
                lift_off: s.lift_off + shift - wrap,
                landing: s.landing + shift - wrap,
            }
        })
        .collect();
    out.sort_by(|a, b| a.lift_off.total_cmp(&b.lift_off));
    out
}

fn bake_sampled(s: &Sampled<'_>, options: &BakeOptions) -> Result<Baked, BakeError> {
    let path = s.path;
    let names: Vec<&str> = s.names.iter().map(String::as_str).collect();
    let poses = &s.poses;
    let dt = s.dt;
    let mut bones = match &options.mapping {
        Some(m) => BoneMap::from_mapping(m, &names, path)?,
        None => BoneMap::detect_with_parents(&names, Some(&s.parents), path)?,
    };
    let low = |j: usize| poses.iter().map(|p| p[j].0.y).fold(f32::INFINITY, f32::min);
    if options.mapping.is_none()
        && let Some(front) = BoneMap::front_legs(&names)
    {
        // A quadruped's hands reach the ground as its feet do; a biped's hang far above them.
        let feet_low = low(bones.feet[0].ankle).min(low(bones.feet[1].ankle));
        let hip = mean(poses, |p| p[bones.feet[0].hip].0.y);
        let reach = (hip - feet_low).max(1e-3);
        if front.iter().all(|f| low(f.ankle) < feet_low + 0.25 * reach) {
            bones.feet.extend(front);
        }
    }
    // Heading: from the right hip to the left hip is the character's left; forward = left × up.
    // With +X left, +Y up and +Z forward, X × Y = Z: forward is left × up.
    let mut forward = Vec3::ZERO;
    for p in poses {
        let left = p[bones.feet[0].hip].0 - p[bones.feet[1].hip].0;
        forward += Vec3::new(left.x, 0.0, left.z).cross(Vec3::Y);
    }
    let forward = forward.try_normalize().unwrap_or(Vec3::Z);
    let yaw = forward.x.atan2(forward.z);
    let root_at = |p: &[(Vec3, Quat)]| {
        let h = p[bones.pelvis].0;
        Vec3::new(h.x, 0.0, h.z)
    };
    let (l, r) = (bones.feet[0], bones.feet[1]);
    let legs = LegMeasures {
        hip_height: mean(poses, |p| (p[l.hip].0.y + p[r.hip].0.y) * 0.5),
        hip_half_width: mean(poses, |p| p[l.hip].0.distance(p[r.hip].0) * 0.5),
        thigh: mean(poses, |p| p[l.hip].0.distance(p[l.knee].0)),
        shin: mean(poses, |p| p[l.knee].0.distance(p[l.ankle].0)),
    };
    // Thresholds are for a human leg (hip to ankle about 0.85 m) and scale with the leg.
    let scale = ((legs.thigh + legs.shin) / 0.85).clamp(0.1, 10.0);
    let travel = root_at(&poses[poses.len() - 1]) - root_at(&poses[0]);
    let looping = travel.length() < 0.1 * scale;
    // The root's heading at each sample: an in-place loop keeps its mean (the sway of its steps
    // is not a turn); a take turns as its hips do, smoothed over about a stride.
    let headings: Vec<f32> = if looping {
        vec![yaw; poses.len()]
    } else {
        smoothed_headings(poses, l.hip, r.hip, dt, HEADING_WINDOW)
    };
    let to_root_at = |f: usize| Quat::from_rotation_y(-headings[f]);
    // The root on the ground at each sample, under the hips (the legs hang from them; a root
    // off their path would leave the clip's legs a reach they do not have).
    let roots: Vec<Vec3> = poses.iter().map(|p| root_at(p)).collect();
    let limbs: Vec<Limb> = bones
        .feet
        .iter()
        .map(|leg| {
            let mut hip = Vec3::ZERO;
            let mut bend = 0.0;
            for (f, p) in poses.iter().enumerate() {
                hip += to_root_at(f) * (p[leg.hip].0 - roots[f]);
                let mid = (p[leg.hip].0 + p[leg.ankle].0) * 0.5;
                bend += (p[leg.knee].0 - mid).dot(forward);
            }
            Limb {
                hip: hip / poses.len().max(1) as f32,
                thigh: mean(poses, |p| p[leg.hip].0.distance(p[leg.knee].0)),
                shin: mean(poses, |p| p[leg.knee].0.distance(p[leg.ankle].0)),
                bends_forward: bend >= 0.0,
            }
        })
        .collect();
    // World ankle and toe tracks; a missing toe is a point ahead of the ankle, fixed in the
    // ankle's frame as it is when that foot is lowest (flat on the ground), 0.35 shin ahead.
    let tracks: Vec<(Vec<Vec3>, Vec<Vec3>)> = bones
        .feet
        .iter()
        .map(|leg| {
            let ankle: Vec<Vec3> = poses.iter().map(|p| p[leg.ankle].0).collect();
            let toe = match leg.toe {
                Some(t) => poses.iter().map(|p| p[t].0).collect(),
                None => {
                    let flat = (0..poses.len())
                        .min_by(|&a, &b| ankle[a].y.total_cmp(&ankle[b].y))
                        .unwrap_or(0);
                    let p = &poses[flat];
                    let shin = p[leg.knee].0.distance(p[leg.ankle].0);
                    let local = p[leg.ankle].1.inverse() * (forward * (0.35 * shin));
                    poses
                        .iter()
                        .map(|p| p[leg.ankle].0 + p[leg.ankle].1 * local)
                        .collect()
                }
            };
            (ankle, toe)
        })
        .collect();
    // The ground under planted feet: zero for a take with root motion, the backward slide of
    // the stance feet for an in-place loop.
    let mut planted = Vec::new();
    for (ankle, _) in &tracks {
        let floor = ankle.iter().map(|v| v.y).fold(f32::INFINITY, f32::min);
        for i in 1..ankle.len() {
            if ankle[i].y - floor < options.thresholds.height * scale {
                let v = (ankle[i] - ankle[i - 1]) / dt;
                planted.push(Vec3::new(v.x, 0.0, v.z));
            }
        }
    }
    // A take carries its travel in its root motion: its planted feet stand still on the
    // ground (a median of their slips would read the slow frames of a heel strike as a
    // moving floor).
    let ground = if looping {
        median_xz(&mut planted)
    } else {
        Vec3::ZERO
    };
    // An in-place loop's stance feet often slide unevenly, so there contact is by height alone.
    let thresholds = ContactThresholds {
        height: options.thresholds.height * scale,
        speed: if looping {
            f32::INFINITY
        } else {
            options.thresholds.speed * scale
        },
        ..options.thresholds
    };
    let mut feet = Vec::new();
    let mut report = PhaseReport::default();
    let mut lowest_ankle = Vec::new();
    let mut lowest_toe = Vec::new();
    for (side, (ankle_w, toe_w)) in tracks.iter().enumerate() {
        let c = if looping {
            // Touch down within 2 cm (for a human leg) of the lowest height; stay planted while
            // sliding back up to 0.4 leg high: a stylised loop's heel (CesiumMan's whole foot)
            // may rise well before it swings forward.
            let leg = legs.thigh + legs.shin;
            loop_contacts(ankle_w, toe_w, dt, ground, 0.02 * scale, 0.4 * leg)
        } else {
            contacts(ankle_w, toe_w, dt, ground, &thresholds)
        };
        let found = if looping {
            // The last sample repeats the first.
            looping_swings(&c[..c.len() - 1], dt, options.thresholds.min_swing)
        } else {
            take_swings(&c, ankle_w, dt, options.thresholds.min_swing, 0.1 * scale)
        };
        report.swings.push(found);
        let rel = |w: &[Vec3]| -> Vec<Key<Vec3>> {
            poses
                .iter()
                .enumerate()
                .map(|(f, _)| Key::linear(f as f32 * dt, to_root_at(f) * (w[f] - roots[f])))
                .collect()
        };
        let ankle = rel(ankle_w);
        lowest_ankle.push(
            ankle
                .iter()
                .map(|k| k.value.y)
                .fold(f32::INFINITY, f32::min),
        );
        let toe = rel(toe_w);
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
    if let Some(foot) = report.swings.iter().position(Vec::is_empty)
        && (looping || report.swings.iter().all(Vec::is_empty))
    {
        return Err(BakeError::Phases {
            path: path.to_path_buf(),
            message: format!(
                "foot {foot} never completes a swing (detected swings per foot: {:?})",
                report.swings.iter().map(Vec::len).collect::<Vec<_>>()
            ),
        });
    }
    let length = s.length;
    let given = options
        .phases
        .get(&s.name)
        .or_else(|| options.phases.get("*"));
    let mut warnings = Vec::new();
    if let Some(placement) = given {
        if !looping {
            return Err(BakeError::Phases {
                path: path.to_path_buf(),
                message: format!(
                    "clip {}: explicit phases apply to looping clips; this one travels (a take)",
                    s.name
                ),
            });
        }
        let placed = placement
            .place(length, &[])
            .map_err(|e| BakeError::Phases {
                path: path.to_path_buf(),
                message: format!("clip {}: explicit phases: {e}", s.name),
            })?;
        if placed.foot_count() != report.swings.len() {
            return Err(BakeError::Phases {
                path: path.to_path_buf(),
                message: format!(
                    "clip {}: explicit phases give {} feet, the skeleton has {}",
                    s.name,
                    placed.foot_count(),
                    report.swings.len()
                ),
            });
        }
        // Cyclic distance between two clip times.
        let apart = |a: f32, b: f32| {
            let d = (a - b).rem_euclid(length);
            d.min(length - d)
        };
        for (f, found) in report.swings.iter().enumerate() {
            for g in placed.swings(f) {
                let land = g.lift_off + g.duration;
                let nearest = found.iter().min_by(|a, b| {
                    apart(a.lift_off, g.lift_off).total_cmp(&apart(b.lift_off, g.lift_off))
                });
                match nearest {
                    None => warnings.push(format!(
                        "clip {} foot {f}: given a swing at {:.3} s, detection found none",
                        s.name, g.lift_off
                    )),
                    Some(d) => {
                        let (dl, dd) = (apart(d.lift_off, g.lift_off), apart(d.landing, land));
                        if dl > options.phase_tolerance || dd > options.phase_tolerance {
                            warnings.push(format!(
                                "clip {} foot {f}: given swing {:.3}–{:.3} s, detected {:.3}–{:.3} s",
                                s.name,
                                g.lift_off,
                                land.rem_euclid(length),
                                d.lift_off,
                                d.landing.rem_euclid(length)
                            ));
                        }
                    }
                }
            }
        }
        report.swings = (0..placed.foot_count())
            .map(|f| {
                placed
                    .swings(f)
                    .iter()
                    .map(|w| crate::phase::DetectedSwing {
                        lift_off: w.lift_off,
                        landing: w.lift_off + w.duration,
                    })
                    .collect()
            })
            .collect();
    }
    let phases = PhaseCurves::new(
        length,
        looping,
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
    let (gait, by_words) = classify(&s.name);
    let direction = crate::layout::direction_of(&s.name).unwrap_or(by_words);
    let clip = Clip {
        schema_version: CLIP_SCHEMA_VERSION,
        name: s.name.clone(),
        gait,
        direction,
        phases,
        feet,
        sync_markers: Vec::new(),
        root_velocity: to_root_at(0) * (travel / length.max(1e-6) - ground),
        root_motion: root_motion(
            poses,
            &headings,
            dt,
            &roots,
            |p| p[bones.pelvis].0.y,
            looping.then(|| to_root_at(0) * (travel / length.max(1e-6) - ground)),
            length,
        )
        .map_err(|message| BakeError::Phases {
            path: path.to_path_buf(),
            message,
        })?,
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
        joints: s.names.clone(),
        legs,
        limbs,
        warnings,
    })
}

/// Joint world transforms of one frame.
type Pose = [(Vec3, Quat)];

/// Seconds either side of a sample over which a take's heading is averaged: about half a
/// walking stride, so a step's sway of the hips is not taken for a turn.
const HEADING_WINDOW: f32 = 0.5;

/// Each sample's heading (yaw of the hips' forward, left hip minus right hip crossed with up),
/// unwrapped, then averaged over `window` seconds either side.
fn smoothed_headings(
    poses: &[Vec<(Vec3, Quat)>],
    left_hip: usize,
    right_hip: usize,
    dt: f32,
    window: f32,
) -> Vec<f32> {
    let mut raw: Vec<f32> = Vec::with_capacity(poses.len());
    for p in poses {
        let left = p[left_hip].0 - p[right_hip].0;
        let forward = Vec3::new(left.x, 0.0, left.z).cross(Vec3::Y);
        let mut yaw = forward.x.atan2(forward.z);
        if let Some(&prev) = raw.last() {
            // Unwrapped: the nearest turn of this angle to the last.
            yaw += (prev - yaw + core::f32::consts::PI).div_euclid(core::f32::consts::TAU)
                * core::f32::consts::TAU;
        }
        raw.push(yaw);
    }
    let half = (window / dt.max(1e-6)).round() as usize;
    // Running sums make the average of each window one subtraction.
    let mut sums = Vec::with_capacity(raw.len() + 1);
    sums.push(0.0f64);
    for &y in &raw {
        sums.push(sums[sums.len() - 1] + f64::from(y));
    }
    (0..raw.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(raw.len()));
            ((sums[b] - sums[a]) / (b - a) as f64) as f32
        })
        .collect()
}

/// The root motion of a clip sampled every `dt`: the root (`roots`, on the ground) relative
/// to its place and `headings[0]` at the start, its yaw relative to that, and `height` above
/// its ground. A looping clip's translation is the constant `loop_velocity` (root space), the
/// speed its stance feet slide back.
fn root_motion(
    poses: &[Vec<(Vec3, Quat)>],
    headings: &[f32],
    dt: f32,
    roots: &[Vec3],
    height: impl Fn(&Pose) -> f32,
    loop_velocity: Option<Vec3>,
    length: f32,
) -> Result<RootMotion, String> {
    let start = roots[0];
    let to_start = Quat::from_rotation_y(-headings[0]);
    let time = |f: usize| f as f32 * dt;
    let heights = FloatCurve::new(
        poses
            .iter()
            .enumerate()
            .map(|(f, p)| Key::linear(time(f), height(p)))
            .collect(),
    )
    .map_err(|e| format!("root height: {e}"))?;
    if let Some(v) = loop_velocity {
        return Ok(RootMotion {
            height: heights,
            ..RootMotion::constant(v, length, 0.0)
        });
    }
    let translation = Vec3Curve::new(
        roots
            .iter()
            .enumerate()
            .map(|(f, &r)| {
                let d = to_start * (r - start);
                Key::linear(time(f), Vec3::new(d.x, 0.0, d.z))
            })
            .collect(),
    )
    .map_err(|e| format!("root translation: {e}"))?;
    let yaw = FloatCurve::new(
        headings
            .iter()
            .enumerate()
            .map(|(f, &h)| Key::linear(time(f), h - headings[0]))
            .collect(),
    )
    .map_err(|e| format!("root yaw: {e}"))?;
    Ok(RootMotion {
        translation,
        yaw,
        height: heights,
    })
}

/// The mean of `f` over every frame's pose.
fn mean(poses: &[Vec<(Vec3, Quat)>], f: impl Fn(&Pose) -> f32) -> f32 {
    poses.iter().map(|p| f(p)).sum::<f32>() / poses.len().max(1) as f32
}

/// Writes `clip` to `path` atomically (a temporary file, then a rename), refusing to replace an
/// existing file unless `force`: the compact binary format when the name ends in `.bin`
/// ([`Clip::to_binary`]), pretty JSON otherwise.
///
/// # Errors
/// [`BakeError::Exists`] or [`BakeError::Io`].
pub fn write_clip(clip: &Clip, path: &Path, force: bool) -> Result<(), BakeError> {
    if path.exists() && !force {
        return Err(BakeError::Exists {
            path: path.to_path_buf(),
        });
    }
    let bytes = if path.extension().is_some_and(|e| e == "bin") {
        clip.to_binary()
    } else {
        serde_json::to_vec_pretty(clip).expect("clips serialise")
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let io = |source| BakeError::Io {
        path: path.to_path_buf(),
        source,
    };
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// Reads a clip written by [`write_clip`], in either format (the binary one by its magic).
///
/// # Errors
/// [`BakeError::Io`] or [`BakeError::Phases`] for a file that is not a valid clip.
pub fn read_clip(path: &Path) -> Result<Clip, BakeError> {
    let bytes = std::fs::read(path).map_err(|source| BakeError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if predict_core::clip::binary::is_binary(&bytes) {
        return Clip::from_binary(&bytes).map_err(|e| BakeError::Phases {
            path: path.to_path_buf(),
            message: e.to_string(),
        });
    }
    let text = String::from_utf8(bytes).map_err(|_| BakeError::Phases {
        path: path.to_path_buf(),
        message: "neither a binary clip nor UTF-8 JSON".into(),
    })?;
    // Deserialising validates the clip.
    serde_json::from_str(&text).map_err(|e| BakeError::Phases {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
