//! The generated biped as a skinned glTF 2.0 binary (`.glb`): a skeleton (hips, both legs from
//! upper leg to toes, spine and head), a box mesh skinned to it, and its idle, walk and run clips
//! in the six directions as animations, in place (the root stays at the origin; the stance feet
//! slide back at the clip's speed, as game loops do).
//!
//! The joints move by translation only (each keyed at the clip's 60 Hz samples), so the file
//! holds exactly the positions the clips define; `curve-bake` bakes it back to the clips (the
//! golden test in `tests/tests/character_asset.rs`). The bytes depend only on the rig and the
//! clips: a fresh generation equals the committed `assets/character/generated_biped.glb`.

use std::path::Path;

use predict_core::clip::Clip;
use predict_core::glam::Vec3;
use serde_json::{Value, json};

use crate::gait::{self, CURVE_RATE, GaitParams, Rig};

/// Joint node names, in node order after the scene root (node 0).
pub const JOINTS: [&str; 11] = [
    "Hips",
    "UpperLeg_L",
    "LowerLeg_L",
    "Foot_L",
    "Toes_L",
    "UpperLeg_R",
    "LowerLeg_R",
    "Foot_R",
    "Toes_R",
    "Spine",
    "Head",
];

/// Node index of each joint's parent (node 0 is the scene root "Armature"; joint `j` is node
/// `j + 1`).
pub const PARENTS: [usize; 11] = [0, 1, 2, 3, 4, 1, 6, 7, 8, 1, 10];

/// The clips the file holds: idle, then walk and run in [`predict_core::clip::Direction::ALL`]
/// order.
#[must_use]
pub fn clips(rig: &Rig) -> Vec<Clip> {
    let mut v = vec![gait::make_idle(rig)];
    v.extend(gait::make_gait(rig, &GaitParams::WALK));
    v.extend(gait::make_gait(rig, &GaitParams::RUN));
    v
}

/// World (root-space) positions of every joint at clip time `t`.
fn joint_positions(rig: &Rig, clip: &Clip, t: f32) -> [Vec3; 11] {
    let hips = Vec3::new(0.0, rig.hip_height, 0.0);
    let mut p = [Vec3::ZERO; 11];
    p[0] = hips;
    for side in 0..2 {
        let leg = gait::leg_pose(
            rig,
            side,
            clip.ankle_root_space(side, t),
            clip.toe_root_space(side, t),
        );
        let base = 1 + 4 * side;
        p[base] = leg.hip;
        p[base + 1] = leg.knee;
        p[base + 2] = leg.ankle;
        p[base + 3] = leg.toe;
    }
    p[9] = hips + Vec3::Y * 0.3;
    p[10] = hips + Vec3::Y * 0.62;
    p
}

/// Every joint's translation relative to its parent ([`PARENTS`]; the hips' relative to the
/// root) at clip time `t`: what the file's animation keys. The joints are never rotated.
#[must_use]
pub fn joint_locals(rig: &Rig, clip: &Clip, t: f32) -> [Vec3; 11] {
    locals(&joint_positions(rig, clip, t))
}

/// Local translations (relative to each joint's parent) from world positions.
fn locals(world: &[Vec3; 11]) -> [Vec3; 11] {
    let mut l = [Vec3::ZERO; 11];
    for j in 0..11 {
        let parent = PARENTS[j];
        l[j] = if parent == 0 {
            world[j]
        } else {
            world[j] - world[parent - 1]
        };
    }
    l
}

/// A binary buffer with its views and accessors.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// Floats as an accessor of `kind` (`SCALAR`, `VEC3`, `VEC4`, `MAT4`) with `width` floats
    /// per element; min and max when `bounds`.
    fn floats(
        &mut self,
        data: &[f32],
        kind: &str,
        width: usize,
        bounds: bool,
        target: Option<u32>,
    ) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        let mut a = json!({"bufferView": view, "componentType": 5126, "count": data.len() / width, "type": kind});
        if bounds {
            let (mut lo, mut hi) = (vec![f32::MAX; width], vec![f32::MIN; width]);
            for e in data.chunks_exact(width) {
                for k in 0..width {
                    lo[k] = lo[k].min(e[k]);
                    hi[k] = hi[k].max(e[k]);
                }
            }
            a["min"] = json!(lo);
            a["max"] = json!(hi);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }
}

/// Appends a box around the segment `a → b`, `half` thick, skinned wholly to `joint` (index
/// into the skin's joints).
fn segment_box(
    positions: &mut Vec<f32>,
    joints: &mut Vec<u8>,
    indices: &mut Vec<u16>,
    a: Vec3,
    b: Vec3,
    half: f32,
    joint: u8,
) {
    let axis = (b - a).normalize_or(Vec3::Y);
    let side = if axis.y.abs() > 0.9 { Vec3::X } else { Vec3::Y };
    let u = axis.cross(side).normalize() * half;
    let v = axis.cross(u).normalize() * half;
    let base = (positions.len() / 3) as u16;
    for end in [a, b] {
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = end + u * su + v * sv;
            positions.extend_from_slice(&p.to_array());
            joints.extend_from_slice(&[joint, 0, 0, 0]);
        }
    }
    // Two caps and four sides.
    let quads = [
        [0, 3, 2, 1],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
    ];
    for q in quads {
        for k in [0, 1, 2, 0, 2, 3] {
            indices.push(base + q[k]);
        }
    }
}

/// The generated biped as GLB bytes, with [`clips`].
#[must_use]
pub fn character_glb(rig: &Rig) -> Vec<u8> {
    character_glb_with(rig, &clips(rig))
}

/// A biped of `rig` as GLB bytes with these biped clips as animations; the first clip's first
/// frame is the bind pose.
///
/// # Panics
/// If `clips` is empty or a clip does not have two feet.
#[must_use]
pub fn character_glb_with(rig: &Rig, clips: &[Clip]) -> Vec<u8> {
    assert!(!clips.is_empty(), "a character needs a clip");
    let rest = joint_positions(rig, &clips[0], 0.0);
    let rest_local = locals(&rest);
    let mut b = Builder::default();
    // The mesh, in the bind (rest) pose.
    let (mut positions, mut joint_ids, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    // Flesh around the bones: half-thicknesses of thigh, shin, foot, hips, torso and neck.
    let segments: [(usize, usize, u8, f32); 10] = [
        (1, 2, 1, 0.075),
        (2, 3, 2, 0.06),
        (3, 4, 3, 0.045),
        (5, 6, 5, 0.075),
        (6, 7, 6, 0.06),
        (7, 8, 7, 0.045),
        (1, 5, 0, 0.08),
        (0, 9, 0, 0.12),
        (9, 10, 9, 0.1),
        (10, 10, 10, 0.0),
    ];
    for (from, to, joint, h) in segments {
        if from == to {
            // The head: a cube on top of the neck.
            let c = rest[from] + Vec3::Y * 0.12;
            segment_box(
                &mut positions,
                &mut joint_ids,
                &mut indices,
                c - Vec3::Y * 0.11,
                c + Vec3::Y * 0.11,
                0.1,
                joint,
            );
        } else {
            segment_box(
                &mut positions,
                &mut joint_ids,
                &mut indices,
                rest[from],
                rest[to],
                h,
                joint,
            );
        }
    }
    let weights: Vec<f32> = (0..positions.len() / 3)
        .flat_map(|_| [1.0, 0.0, 0.0, 0.0])
        .collect();
    let pos_acc = b.floats(&positions, "VEC3", 3, true, Some(34962));
    let jview = b.view(&joint_ids, Some(34962));
    b.accessors.push(json!({"bufferView": jview, "componentType": 5121, "count": joint_ids.len() / 4, "type": "VEC4"}));
    let joints_acc = b.accessors.len() - 1;
    let weights_acc = b.floats(&weights, "VEC4", 4, false, Some(34962));
    let ibytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
    let iview = b.view(&ibytes, Some(34963));
    b.accessors.push(json!({"bufferView": iview, "componentType": 5123, "count": indices.len(), "type": "SCALAR"}));
    let indices_acc = b.accessors.len() - 1;
    // Inverse bind matrices: translations by minus each joint's rest position (column-major).
    let ibm: Vec<f32> = rest
        .iter()
        .flat_map(|p| {
            [
                1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -p.x, -p.y, -p.z, 1.0,
            ]
        })
        .collect();
    let ibm_acc = b.floats(&ibm, "MAT4", 16, false, None);
    // Animations: every joint that moves gets a translation channel.
    let mut animations = Vec::new();
    for clip in clips {
        assert_eq!(clip.feet.len(), 2, "{}: a biped clip", clip.name);
        let frames = (clip.length() * CURVE_RATE).round().max(1.0) as usize;
        let times: Vec<f32> = (0..=frames)
            .map(|k| clip.length() * k as f32 / frames as f32)
            .collect();
        let samples: Vec<[Vec3; 11]> = times
            .iter()
            .map(|&t| locals(&joint_positions(rig, clip, t)))
            .collect();
        let input = b.floats(&times, "SCALAR", 1, true, None);
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        for j in 0..11 {
            if samples.iter().all(|s| s[j] == rest_local[j]) {
                continue;
            }
            let values: Vec<f32> = samples.iter().flat_map(|s| s[j].to_array()).collect();
            let output = b.floats(&values, "VEC3", 3, false, None);
            samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": j + 1, "path": "translation"}}));
        }
        animations.push(json!({"name": clip.name, "samplers": samplers, "channels": channels}));
    }
    let mut nodes = vec![json!({"name": "Armature", "children": [1]})];
    for (j, name) in JOINTS.iter().enumerate() {
        let children: Vec<usize> = (0..11)
            .filter(|&k| PARENTS[k] == j + 1)
            .map(|k| k + 1)
            .collect();
        let mut n = json!({"name": name, "translation": rest_local[j].to_array()});
        if !children.is_empty() {
            n["children"] = json!(children);
        }
        nodes.push(n);
    }
    nodes.push(json!({"name": "Body", "mesh": 0, "skin": 0}));
    let doc = json!({
        "asset": {"version": "2.0", "generator": "predict-eval (generated biped)"},
        "scene": 0,
        "scenes": [{"nodes": [0, 12]}],
        "nodes": nodes,
        "skins": [{"joints": (1..=11).collect::<Vec<_>>(), "inverseBindMatrices": ibm_acc, "skeleton": 0}],
        "meshes": [{"name": "Body", "primitives": [{
            "attributes": {"POSITION": pos_acc, "JOINTS_0": joints_acc, "WEIGHTS_0": weights_acc},
            "indices": indices_acc, "mode": 4}]}],
        "animations": animations,
        "buffers": [{"byteLength": 0}],
        "bufferViews": b.views,
        "accessors": b.accessors,
    });
    let mut bin = b.bin;
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let mut doc = doc;
    doc["buffers"][0]["byteLength"] = json!(bin.len());
    crate::export::glb(serde_json::to_vec(&doc).expect("plain JSON"), bin)
}

/// Writes the generated biped to `path` atomically.
///
/// # Errors
/// The I/O error, naming the file.
pub fn write_character(path: &Path) -> Result<(), String> {
    crate::export::write_atomic(path, &character_glb(&Rig::default()))
}
