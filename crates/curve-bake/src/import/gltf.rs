//! glTF 2.0 (`.glb` / `.gltf`) skeletons and animations: node hierarchy, rest transforms, and
//! every animation's translation, rotation and scale channels with STEP, LINEAR and CUBICSPLINE
//! interpolation, sampled into joint world transforms.

use std::path::{Path, PathBuf};

use glam::{Mat4, Quat, Vec3};
use gltf::animation::{Interpolation, Property, util::ReadOutputs};

use crate::BakeError;

/// A node's local transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

impl Trs {
    fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// Keyed values of one channel.
#[derive(Clone, Debug, PartialEq)]
enum Values {
    /// Vectors (translation or scale).
    Vec3(Vec<Vec3>),
    /// Rotations.
    Quat(Vec<Quat>),
}

/// One animated property of one node.
#[derive(Clone, Debug, PartialEq)]
struct Channel {
    node: usize,
    property: Property,
    interpolation: Interpolation,
    times: Vec<f32>,
    /// One value per key, or three (in-tangent, value, out-tangent) for CUBICSPLINE.
    values: Values,
}

/// One animation.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Its name (`animation N` when it has none).
    pub name: String,
    /// Its length: the last key time, seconds.
    pub length: f32,
    channels: Vec<Channel>,
}

/// A glTF file's nodes and animations.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfClips {
    /// The file.
    pub path: PathBuf,
    /// Node names (`node N` when one has none).
    pub names: Vec<String>,
    /// Indices of the skin's joints (every node when the file has no skin): the joints bone
    /// detection chooses from.
    pub joints: Vec<usize>,
    parents: Vec<Option<usize>>,
    rest: Vec<Trs>,
    /// Nodes ordered parents first.
    order: Vec<usize>,
    /// The animations.
    pub animations: Vec<Animation>,
}

fn parse_error(path: &Path, message: String) -> BakeError {
    BakeError::Parse {
        path: path.to_path_buf(),
        line: 0,
        message,
    }
}

/// Parses the bytes of a glTF file (`.glb` or `.gltf`; `path` names it in errors), refusing
/// first what the `gltf` crate trusts without checking and panics on (accessors of the wrong
/// type or none, channels targeting nothing; predict-core's check, which its terrain loader
/// uses too).
///
/// # Errors
/// [`BakeError::Parse`] naming the file and what is wrong.
pub fn parse_gltf(bytes: &[u8], path: &Path) -> Result<gltf::Gltf, BakeError> {
    predict_core::terrain::parse_gltf(bytes)
        .map_err(|m| parse_error(path, format!("not a valid glTF file: {m}")))
}

/// The bytes of every buffer of the glTF file at `path`, indexed as `gltf.buffers()`: the GLB's
/// binary chunk, a base64 data URI, or a file beside the glTF. Images are never read.
///
/// # Errors
/// [`BakeError::Io`] for a buffer file that cannot be read, [`BakeError::Parse`] naming the
/// buffer when it is missing, undecodable or shorter than it declares.
pub fn read_buffers(gltf: &gltf::Gltf, path: &Path) -> Result<Vec<Vec<u8>>, BakeError> {
    read_buffers_in(
        gltf,
        path,
        Some(path.parent().unwrap_or_else(|| Path::new("."))),
    )
}

/// [`read_buffers`], buffer files looked for in `dir` (refused without one).
fn read_buffers_in(
    gltf: &gltf::Gltf,
    path: &Path,
    dir: Option<&Path>,
) -> Result<Vec<Vec<u8>>, BakeError> {
    use base64::Engine as _;
    let mut all = Vec::with_capacity(gltf.buffers().len());
    for buffer in gltf.buffers() {
        let index = buffer.index();
        let bytes = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                parse_error(
                    path,
                    format!("buffer {index}: the file has no binary chunk"),
                )
            })?,
            gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
                Some(data) => {
                    let Some((_, encoded)) = data.split_once(";base64,") else {
                        return Err(parse_error(
                            path,
                            format!("buffer {index}: only base64 data URIs are read"),
                        ));
                    };
                    base64::engine::general_purpose::STANDARD
                        .decode(encoded)
                        .map_err(|e| parse_error(path, format!("buffer {index}: base64: {e}")))?
                }
                None => {
                    let Some(dir) = dir else {
                        return Err(parse_error(
                            path,
                            format!("buffer {index}: a separate file ({uri}) read from memory"),
                        ));
                    };
                    std::fs::read(dir.join(uri)).map_err(|source| BakeError::Io {
                        path: dir.join(uri),
                        source,
                    })?
                }
            },
        };
        if bytes.len() < buffer.length() {
            return Err(parse_error(
                path,
                format!(
                    "buffer {index}: {} bytes where {} are declared",
                    bytes.len(),
                    buffer.length()
                ),
            ));
        }
        all.push(bytes);
    }
    Ok(all)
}

impl GltfClips {
    /// Reads the nodes, the first skin's joints and every animation.
    ///
    /// # Errors
    /// [`BakeError::Io`] / [`BakeError::Parse`] for an unreadable or malformed file, a channel
    /// whose keys are unsorted, non-finite or mismatched in count (naming the animation, node
    /// and property), or a file without animations.
    pub fn load(path: &Path) -> Result<Self, BakeError> {
        let bytes = std::fs::read(path).map_err(|source| BakeError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let gltf = parse_gltf(&bytes, path)?;
        let buffers = read_buffers(&gltf, path)?;
        Self::from_gltf(&gltf, &buffers, path)
    }

    /// As [`load`](Self::load), from a `.glb` or a `.gltf` with embedded buffers already in
    /// memory; `path` names it in errors.
    ///
    /// # Errors
    /// As [`load`](Self::load); a buffer in a separate file is refused.
    pub fn from_slice(bytes: &[u8], path: &Path) -> Result<Self, BakeError> {
        let gltf = parse_gltf(bytes, path)?;
        let buffers = read_buffers_in(&gltf, path, None)?;
        Self::from_gltf(&gltf, &buffers, path)
    }

    fn from_gltf(gltf: &gltf::Gltf, buffers: &[Vec<u8>], path: &Path) -> Result<Self, BakeError> {
        let doc = &gltf.document;
        let n = doc.nodes().len();
        let names: Vec<String> = doc
            .nodes()
            .map(|node| {
                node.name()
                    .map_or_else(|| format!("node {}", node.index()), str::to_string)
            })
            .collect();
        let mut parents = vec![None; n];
        let mut children = vec![Vec::new(); n];
        for node in doc.nodes() {
            for child in node.children() {
                if parents[child.index()].replace(node.index()).is_some() {
                    return Err(parse_error(
                        path,
                        format!("node {} has two parents", names[child.index()]),
                    ));
                }
                children[node.index()].push(child.index());
            }
        }
        let rest: Vec<Trs> = doc
            .nodes()
            .map(|node| {
                let (t, r, s) = node.transform().decomposed();
                Trs {
                    translation: Vec3::from(t),
                    rotation: Quat::from_array(r).normalize(),
                    scale: Vec3::from(s),
                }
            })
            .collect();
        for (i, trs) in rest.iter().enumerate() {
            if !(trs.translation.is_finite() && trs.rotation.is_finite() && trs.scale.is_finite()) {
                return Err(parse_error(
                    path,
                    format!("node {} has a non-finite transform", names[i]),
                ));
            }
        }
        // Parents first: down from every root, each node after its parent. A node no root
        // reaches is in a cycle.
        let mut order = Vec::with_capacity(n);
        let mut stack: Vec<usize> = (0..n).filter(|&i| parents[i].is_none()).collect();
        while let Some(i) = stack.pop() {
            order.push(i);
            stack.extend_from_slice(&children[i]);
        }
        if order.len() < n {
            return Err(parse_error(path, "the node hierarchy has a cycle".into()));
        }
        let joints: Vec<usize> = match doc.skins().next() {
            Some(skin) => skin.joints().map(|j| j.index()).collect(),
            None => (0..n).collect(),
        };
        let mut animations = Vec::new();
        for anim in doc.animations() {
            let name = anim
                .name()
                .map_or_else(|| format!("animation {}", anim.index()), str::to_string);
            let mut channels = Vec::new();
            let mut length = 0.0f32;
            for channel in anim.channels() {
                let node = channel.target().node().index();
                let property = channel.target().property();
                let what = || format!("animation {name}, node {}, {property:?}", names[node]);
                if property == Property::MorphTargetWeights {
                    continue;
                }
                let interpolation = channel.sampler().interpolation();
                let reader = channel.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
                let times: Vec<f32> = reader
                    .read_inputs()
                    .ok_or_else(|| parse_error(path, format!("{}: no key times", what())))?
                    .collect();
                if times.is_empty() {
                    return Err(parse_error(path, format!("{}: no keys", what())));
                }
                if let Some(k) = times.iter().position(|t| !t.is_finite()) {
                    return Err(parse_error(
                        path,
                        format!("{}: key {k} time is not finite", what()),
                    ));
                }
                if let Some(k) = times.windows(2).position(|w| w[1] < w[0]) {
                    return Err(parse_error(
                        path,
                        format!("{}: key {} time goes backwards", what(), k + 1),
                    ));
                }
                let values = match reader.read_outputs() {
                    Some(ReadOutputs::Translations(v)) | Some(ReadOutputs::Scales(v)) => {
                        Values::Vec3(v.map(Vec3::from).collect())
                    }
                    Some(ReadOutputs::Rotations(v)) => {
                        Values::Quat(v.into_f32().map(Quat::from_array).collect())
                    }
                    _ => return Err(parse_error(path, format!("{}: no values", what()))),
                };
                let per_key = if interpolation == Interpolation::CubicSpline {
                    3
                } else {
                    1
                };
                let (count, finite) = match &values {
                    Values::Vec3(v) => (v.len(), v.iter().all(|x| x.is_finite())),
                    Values::Quat(v) => (v.len(), v.iter().all(|x| x.is_finite())),
                };
                if count != times.len() * per_key {
                    return Err(parse_error(
                        path,
                        format!(
                            "{}: {count} values for {} keys ({interpolation:?})",
                            what(),
                            times.len()
                        ),
                    ));
                }
                if !finite {
                    return Err(parse_error(
                        path,
                        format!("{}: a value is not finite", what()),
                    ));
                }
                length = length.max(times[times.len() - 1]);
                channels.push(Channel {
                    node,
                    property,
                    interpolation,
                    times,
                    values,
                });
            }
            animations.push(Animation {
                name,
                length,
                channels,
            });
        }
        if animations.is_empty() {
            return Err(parse_error(path, "the file has no animation".into()));
        }
        Ok(Self {
            path: path.to_path_buf(),
            names,
            joints,
            parents,
            rest,
            order,
            animations,
        })
    }

    /// A node's parent.
    #[must_use]
    pub fn parent(&self, node: usize) -> Option<usize> {
        self.parents.get(node).copied().flatten()
    }

    /// The names of the joints bone detection chooses from.
    #[must_use]
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints
            .iter()
            .map(|&j| self.names[j].as_str())
            .collect()
    }

    /// World transform (position, rotation) of every node at time `t` of animation `anim`
    /// (clamped to its keys), indexed like [`Self::names`]. Scale is applied to positions but not
    /// returned.
    #[must_use]
    pub fn pose(&self, anim: usize, t: f32) -> Vec<(Vec3, Quat)> {
        let mut local = self.rest.clone();
        for ch in &self.animations[anim].channels {
            let trs = &mut local[ch.node];
            match (&ch.values, ch.property) {
                (Values::Vec3(v), Property::Translation) => {
                    trs.translation = sample_vec3(ch, v, t);
                }
                (Values::Vec3(v), Property::Scale) => trs.scale = sample_vec3(ch, v, t),
                (Values::Quat(v), Property::Rotation) => trs.rotation = sample_quat(ch, v, t),
                _ => {}
            }
        }
        let mut world = vec![Mat4::IDENTITY; self.names.len()];
        for &i in &self.order {
            let m = local[i].matrix();
            world[i] = match self.parents[i] {
                Some(p) => world[p] * m,
                None => m,
            };
        }
        world
            .iter()
            .map(|m| {
                let (_, r, t) = m.to_scale_rotation_translation();
                (t, r.normalize())
            })
            .collect()
    }
}

/// The key interval holding `t`: `(i, u)` with `t` between keys `i` and `i + 1` at fraction `u`,
/// and the interval's length (clamped at both ends: `u` is 0 or 1 there).
fn locate(times: &[f32], t: f32) -> (usize, f32, f32) {
    let last = times.len() - 1;
    if last == 0 || t <= times[0] {
        return (0, 0.0, 0.0);
    }
    if t >= times[last] {
        return (last.saturating_sub(1), 1.0, times[last] - times[last - 1]);
    }
    let i = times.partition_point(|&k| k <= t) - 1;
    let span = times[i + 1] - times[i];
    let u = if span > 0.0 {
        (t - times[i]) / span
    } else {
        0.0
    };
    (i, u, span)
}

/// Cubic Hermite basis at `u`: weights of the start value, start tangent, end value, end
/// tangent.
fn hermite(u: f32) -> (f32, f32, f32, f32) {
    let (u2, u3) = (u * u, u * u * u);
    (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    )
}

fn sample_vec3(ch: &Channel, v: &[Vec3], t: f32) -> Vec3 {
    let (i, u, span) = locate(&ch.times, t);
    let last = ch.times.len() - 1;
    match ch.interpolation {
        Interpolation::Step => v[if u >= 1.0 { (i + 1).min(last) } else { i }],
        Interpolation::Linear => {
            let j = (i + 1).min(last);
            v[i].lerp(v[j], u)
        }
        Interpolation::CubicSpline => {
            let j = (i + 1).min(last);
            // Keys are (in-tangent, value, out-tangent); tangents are scaled by the interval.
            let (p0, m0) = (v[3 * i + 1], v[3 * i + 2] * span);
            let (p1, m1) = (v[3 * j + 1], v[3 * j] * span);
            let (h00, h10, h01, h11) = hermite(u);
            p0 * h00 + m0 * h10 + p1 * h01 + m1 * h11
        }
    }
}

fn sample_quat(ch: &Channel, v: &[Quat], t: f32) -> Quat {
    let (i, u, span) = locate(&ch.times, t);
    let last = ch.times.len() - 1;
    let q = match ch.interpolation {
        Interpolation::Step => v[if u >= 1.0 { (i + 1).min(last) } else { i }],
        Interpolation::Linear => {
            let j = (i + 1).min(last);
            v[i].normalize().slerp(v[j].normalize(), u)
        }
        Interpolation::CubicSpline => {
            let j = (i + 1).min(last);
            let (p0, m0) = (v[3 * i + 1], v[3 * i + 2] * span);
            let (p1, m1) = (v[3 * j + 1], v[3 * j] * span);
            let (h00, h10, h01, h11) = hermite(u);
            p0 * h00 + m0 * h10 + p1 * h01 + m1 * h11
        }
    };
    q.normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(interpolation: Interpolation, times: Vec<f32>, values: Vec<Vec3>) -> Channel {
        Channel {
            node: 0,
            property: Property::Translation,
            interpolation,
            times,
            values: Values::Vec3(values),
        }
    }

    #[test]
    fn step_linear_and_cubic_sampling() {
        let (a, b) = (Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0));
        let step = channel(Interpolation::Step, vec![0.0, 1.0], vec![a, b]);
        assert_eq!(sample_vec3(&step, &[a, b], 0.99), a);
        assert_eq!(sample_vec3(&step, &[a, b], 1.0), b);
        let lin = channel(Interpolation::Linear, vec![0.0, 1.0], vec![a, b]);
        assert!(sample_vec3(&lin, &[a, b], 0.25).distance(Vec3::new(0.5, 0.0, 0.0)) < 1e-6);
        assert_eq!(sample_vec3(&lin, &[a, b], -1.0), a);
        assert_eq!(sample_vec3(&lin, &[a, b], 9.0), b);
        // Cubic with tangents equal to the chord is a straight line at constant speed.
        let m = b - a;
        let cubic = vec![m, a, m, m, b, m];
        let ch = channel(Interpolation::CubicSpline, vec![0.0, 1.0], cubic.clone());
        for u in [0.0, 0.3, 0.5, 0.9, 1.0] {
            let p = sample_vec3(&ch, &cubic, u);
            assert!(p.distance(a.lerp(b, u)) < 1e-5, "{u}: {p}");
        }
        // Zero tangents ease in and out: slower than linear near the start.
        let eased = vec![Vec3::ZERO, a, Vec3::ZERO, Vec3::ZERO, b, Vec3::ZERO];
        let ch = channel(Interpolation::CubicSpline, vec![0.0, 1.0], eased.clone());
        assert!(sample_vec3(&ch, &eased, 0.1).x < 0.2);
    }

    #[test]
    fn quaternion_channels_slerp_and_stay_unit() {
        let a = Quat::IDENTITY;
        let b = Quat::from_rotation_y(1.0);
        let ch = Channel {
            node: 0,
            property: Property::Rotation,
            interpolation: Interpolation::Linear,
            times: vec![0.0, 2.0],
            values: Values::Quat(vec![a, b]),
        };
        let q = sample_quat(&ch, &[a, b], 1.0);
        assert!(q.angle_between(Quat::from_rotation_y(0.5)) < 1e-5);
        assert!((q.length() - 1.0).abs() < 1e-6);
    }
}
