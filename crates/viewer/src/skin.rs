//! A glTF character's skinned mesh, posed from the simulation's leg joints: the skeleton starts in
//! its rest pose at the simulated pelvis, each leg bone (upper leg, lower leg, foot) turns so its
//! child joint lies along the solved one, and the mesh follows by linear blend skinning on the
//! CPU. The upper body keeps its rest pose: the clips drive the legs only.

use std::path::Path;

use predict_core::glam::{Mat4, Quat, Vec3};
use predict_eval::sim::Frame;

use crate::render::{Geometry, Vertex};

/// The generated biped's file, embedded so the viewer runs with no files around it.
const GENERATED: &[u8] = include_bytes!("../../../assets/character/generated_biped.glb");

/// A skinned mesh and the skeleton that moves it.
#[derive(Clone, Debug)]
pub struct SkinnedMesh {
    positions: Vec<Vec3>,
    joints: Vec<[u16; 4]>,
    weights: Vec<[f32; 4]>,
    indices: Vec<u32>,
    /// Node index of each skin joint.
    skin: Vec<usize>,
    inverse_bind: Vec<Mat4>,
    children: Vec<Vec<usize>>,
    rest: Vec<Mat4>,
    /// Pelvis node and, per leg, hip, knee, ankle and (if any) toe nodes.
    pelvis: usize,
    legs: [[Option<usize>; 4]; 2],
}

impl SkinnedMesh {
    /// The generated biped's mesh (embedded).
    ///
    /// # Errors
    /// Never for the committed asset; a message if it were damaged.
    pub fn generated() -> Result<Self, String> {
        let gltf =
            gltf::Gltf::from_slice(GENERATED).map_err(|e| format!("generated biped: {e}"))?;
        let blob = gltf
            .blob
            .clone()
            .ok_or("generated biped: no binary chunk")?;
        Self::from_gltf(&gltf, &[blob], Path::new("generated_biped.glb"))
    }

    /// The first skinned mesh of a glTF file.
    ///
    /// # Errors
    /// A message naming the file when it cannot be read, has no skinned mesh, or its legs are
    /// not found.
    pub fn load(path: &Path) -> Result<Self, String> {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let gltf = curve_bake::import::gltf::parse_gltf(&bytes, path).map_err(|e| e.to_string())?;
        let buffers =
            curve_bake::import::gltf::read_buffers(&gltf, path).map_err(|e| e.to_string())?;
        Self::from_gltf(&gltf, &buffers, path)
    }

    fn from_gltf(gltf: &gltf::Gltf, buffers: &[Vec<u8>], path: &Path) -> Result<Self, String> {
        let err = |m: String| format!("{}: {m}", path.display());
        let doc = &gltf.document;
        let n = doc.nodes().len();
        let mut parents = vec![None; n];
        let mut children = vec![Vec::new(); n];
        for node in doc.nodes() {
            for c in node.children() {
                parents[c.index()] = Some(node.index());
                children[node.index()].push(c.index());
            }
        }
        let local: Vec<Mat4> = doc
            .nodes()
            .map(|nd| Mat4::from_cols_array_2d(&nd.transform().matrix()))
            .collect();
        let mut rest = vec![Mat4::IDENTITY; n];
        let mut done = vec![false; n];
        for _ in 0..n {
            for i in 0..n {
                if !done[i] && parents[i].is_none_or(|p| done[p]) {
                    rest[i] = parents[i].map_or(local[i], |p| rest[p] * local[i]);
                    done[i] = true;
                }
            }
        }
        let node = doc
            .nodes()
            .find(|nd| nd.skin().is_some() && nd.mesh().is_some())
            .ok_or_else(|| err("no skinned mesh".into()))?;
        let skin_def = node.skin().expect("checked");
        let skin: Vec<usize> = skin_def.joints().map(|j| j.index()).collect();
        let reader = skin_def.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let inverse_bind: Vec<Mat4> = match reader.read_inverse_bind_matrices() {
            Some(m) => m.map(|c| Mat4::from_cols_array_2d(&c)).collect(),
            None => vec![Mat4::IDENTITY; skin.len()],
        };
        let (mut positions, mut joints, mut weights, mut indices) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for prim in node.mesh().expect("checked").primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let r = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let (Some(p), Some(j), Some(w)) =
                (r.read_positions(), r.read_joints(0), r.read_weights(0))
            else {
                continue;
            };
            let base = positions.len() as u32;
            positions.extend(p.map(Vec3::from));
            joints.extend(j.into_u16());
            weights.extend(w.into_f32());
            let count = positions.len() as u32 - base;
            match r.read_indices() {
                Some(i) => indices.extend(i.into_u32().map(|k| base + k.min(count - 1))),
                None => indices.extend(base..base + count),
            }
        }
        if positions.is_empty()
            || joints.len() != positions.len()
            || weights.len() != positions.len()
        {
            return Err(err("the skinned mesh has no usable triangles".into()));
        }
        if let Some(bad) = joints
            .iter()
            .flatten()
            .find(|&&j| usize::from(j) >= skin.len())
        {
            return Err(err(format!(
                "a vertex names skin joint {bad} of {}",
                skin.len()
            )));
        }
        let names: Vec<String> = skin
            .iter()
            .map(|&k| {
                doc.nodes()
                    .nth(k)
                    .and_then(|nd| nd.name().map(str::to_string))
                    .unwrap_or_default()
            })
            .collect();
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let skin_parents: Vec<Option<usize>> = skin
            .iter()
            .map(|&k| parents[k].and_then(|p| skin.iter().position(|&s| s == p)))
            .collect();
        let bones = curve_bake::BoneMap::detect_with_parents(&name_refs, Some(&skin_parents), path)
            .map_err(|e| e.to_string())?;
        if bones.feet.len() < 2 {
            return Err(err("not a biped".into()));
        }
        let legs = [0, 1].map(|f| {
            let b = bones.feet[f];
            [
                Some(skin[b.hip]),
                Some(skin[b.knee]),
                Some(skin[b.ankle]),
                b.toe.map(|t| skin[t]),
            ]
        });
        Ok(Self {
            positions,
            joints,
            weights,
            indices,
            inverse_bind,
            pelvis: skin[bones.pelvis],
            skin,
            children,
            rest,
            legs,
        })
    }

    /// Applies `m` (world space) to node `i` and everything below it.
    fn transform_subtree(&self, global: &mut [Mat4], i: usize, m: Mat4) {
        let mut stack = vec![i];
        while let Some(k) = stack.pop() {
            global[k] = m * global[k];
            stack.extend_from_slice(&self.children[k]);
        }
    }

    /// Appends the mesh posed for `frame` (both legs as solved) as triangles.
    pub fn draw(&self, g: &mut Geometry, frame: &Frame, color: [f32; 4]) {
        let mut global = self.rest.clone();
        let at = |m: &Mat4| m.w_axis.truncate();
        // Place the pelvis: the rest pelvis keeps its height over the rest hips' midpoint.
        let rest_mid = self
            .legs
            .map(|l| l[0].map_or(Vec3::ZERO, |h| at(&global[h])));
        let rest_mid = (rest_mid[0] + rest_mid[1]) * 0.5;
        let sim_mid = (frame.feet[0].hip + frame.feet[1].hip) * 0.5;
        let shift = sim_mid - rest_mid;
        let root = (0..global.len())
            .find(|&k| {
                !self.children.iter().any(|c| c.contains(&k)) && self.reaches(k, self.pelvis)
            })
            .unwrap_or(self.pelvis);
        self.transform_subtree(&mut global, root, Mat4::from_translation(shift));
        for (side, leg) in self.legs.iter().enumerate() {
            let f = &frame.feet[side];
            let toe = f.ankle + f.tilt * (f.toe - f.raw_ankle);
            let targets = [f.hip, f.knee, f.ankle, toe];
            for k in 0..3 {
                let (Some(a), Some(b)) = (leg[k], leg[k + 1]) else {
                    continue;
                };
                let (pa, pb) = (at(&global[a]), at(&global[b]));
                let (now, want) = (pb - pa, targets[k + 1] - targets[k]);
                let (Some(now), Some(want)) = (now.try_normalize(), want.try_normalize()) else {
                    continue;
                };
                let turn = Quat::from_rotation_arc(now, want);
                let m = Mat4::from_translation(pa)
                    * Mat4::from_quat(turn)
                    * Mat4::from_translation(-pa);
                self.transform_subtree(&mut global, a, m);
            }
        }
        let joint_m: Vec<Mat4> = self
            .skin
            .iter()
            .zip(&self.inverse_bind)
            .map(|(&node, ibm)| global[node] * *ibm)
            .collect();
        let skinned: Vec<Vec3> = self
            .positions
            .iter()
            .zip(self.joints.iter().zip(&self.weights))
            .map(|(&p, (j, w))| {
                let mut out = Vec3::ZERO;
                for k in 0..4 {
                    if w[k] > 0.0 {
                        out += joint_m[usize::from(j[k])].transform_point3(p) * w[k];
                    }
                }
                out
            })
            .collect();
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| skinned[i as usize]);
            let n = (b - a).cross(c - a).normalize_or(Vec3::Y);
            for p in [a, b, c] {
                g.triangles.push(Vertex::new(p, n, color));
            }
        }
    }

    /// Whether `to` is `from` or below it.
    fn reaches(&self, from: usize, to: usize) -> bool {
        let mut stack = vec![from];
        while let Some(k) = stack.pop() {
            if k == to {
                return true;
            }
            stack.extend_from_slice(&self.children[k]);
        }
        false
    }
}
