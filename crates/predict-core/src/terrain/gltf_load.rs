//! Loading terrain triangles from glTF 2.0 files (`.gltf` or `.glb`).

use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};

use super::{TerrainError, TriangleTerrain};

/// Why a glTF file gave no terrain. Every variant names the file; mesh problems name the mesh
/// and primitive.
#[derive(Debug)]
#[non_exhaustive]
pub enum GltfTerrainError {
    /// The file could not be read or parsed as glTF.
    Read {
        /// The file.
        path: PathBuf,
        /// What the glTF reader said.
        message: String,
    },
    /// A primitive has no `POSITION` attribute.
    NoPositions {
        /// The file.
        path: PathBuf,
        /// Mesh name (or `#index`).
        mesh: String,
        /// Primitive index within the mesh.
        primitive: usize,
    },
    /// A primitive's accessor names data outside its buffer (a count, an offset or a sparse
    /// block past the end).
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Mesh name (or `#index`).
        mesh: String,
        /// Primitive index within the mesh.
        primitive: usize,
        /// Which accessor: `POSITION` or `indices`.
        what: &'static str,
    },
    /// A vertex is NaN or infinite after applying node transforms.
    NonFiniteVertex {
        /// The file.
        path: PathBuf,
        /// Mesh name (or `#index`).
        mesh: String,
        /// Primitive index within the mesh.
        primitive: usize,
        /// Vertex index within the primitive.
        vertex: usize,
    },
    /// An index points past the primitive's vertices.
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// Mesh name (or `#index`).
        mesh: String,
        /// Primitive index within the mesh.
        primitive: usize,
        /// The bad index.
        index: u32,
    },
    /// The scene has no triangles at all.
    NoTriangles {
        /// The file.
        path: PathBuf,
    },
    /// The triangles were refused by [`TriangleTerrain::new`].
    Terrain {
        /// The file.
        path: PathBuf,
        /// The reason.
        source: TerrainError,
    },
}

impl fmt::Display for GltfTerrainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { path, message } => {
                write!(f, "{}: cannot read glTF: {message}", path.display())
            }
            Self::Unreadable {
                path,
                mesh,
                primitive,
                what,
            } => write!(
                f,
                "{}: mesh {mesh} primitive {primitive}: its {what} accessor names data outside \
                 its buffer",
                path.display()
            ),
            Self::NoPositions {
                path,
                mesh,
                primitive,
            } => {
                write!(
                    f,
                    "{}: mesh {mesh} primitive {primitive} has no POSITION attribute",
                    path.display()
                )
            }
            Self::NonFiniteVertex {
                path,
                mesh,
                primitive,
                vertex,
            } => write!(
                f,
                "{}: mesh {mesh} primitive {primitive} vertex {vertex} is not finite",
                path.display()
            ),
            Self::IndexOutOfRange {
                path,
                mesh,
                primitive,
                index,
            } => write!(
                f,
                "{}: mesh {mesh} primitive {primitive} index {index} points past its vertices",
                path.display()
            ),
            Self::NoTriangles { path } => {
                write!(f, "{}: the scene has no triangles", path.display())
            }
            Self::Terrain { path, source } => write!(f, "{}: {source}", path.display()),
        }
    }
}

impl core::error::Error for GltfTerrainError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::Terrain { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Every triangle of a glTF file's default scene (or its first scene, or every mesh node when it
/// has no scene), with node transforms applied: world-space vertices and counter-clockwise
/// triangles. Triangle lists, strips and fans are read; points and lines are ignored.
///
/// # Errors
/// [`GltfTerrainError`] naming the file, and for mesh problems the mesh and primitive.
pub fn gltf_triangles(path: &Path) -> Result<(Vec<Vec3>, Vec<[u32; 3]>), GltfTerrainError> {
    let read_err = |message: String| GltfTerrainError::Read {
        path: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| read_err(e.to_string()))?;
    let gltf = parse_gltf(&bytes).map_err(read_err)?;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    let buffers = gltf_buffers(&gltf, Some(dir)).map_err(read_err)?;
    scene_triangles(&gltf, &buffers, path)
}

/// [`gltf_triangles`] of a `.glb` (or a `.gltf` with embedded buffers) already in memory: an
/// engine's asset loader hands over bytes. `path` names the asset in errors.
///
/// # Errors
/// As [`gltf_triangles`]; a buffer in a separate file is refused.
pub fn gltf_triangles_from_slice(
    bytes: &[u8],
    path: &Path,
) -> Result<(Vec<Vec3>, Vec<[u32; 3]>), GltfTerrainError> {
    let read_err = |message: String| GltfTerrainError::Read {
        path: path.to_path_buf(),
        message,
    };
    let gltf = parse_gltf(bytes).map_err(read_err)?;
    let buffers = gltf_buffers(&gltf, None).map_err(read_err)?;
    scene_triangles(&gltf, &buffers, path)
}

/// The triangles of a parsed glTF's scene (see [`gltf_triangles`]).
fn scene_triangles(
    gltf: &gltf::Gltf,
    buffers: &[Vec<u8>],
    path: &Path,
) -> Result<(Vec<Vec3>, Vec<[u32; 3]>), GltfTerrainError> {
    let doc = &gltf.document;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut visit: Vec<(gltf::Node<'_>, Mat4)> =
        match doc.default_scene().or_else(|| doc.scenes().next()) {
            Some(scene) => scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect(),
            None => doc.nodes().map(|n| (n, Mat4::IDENTITY)).collect(),
        };
    // A node reached twice is in a cycle or under two parents (glTF's nodes form trees): its
    // walk would not end, or count its triangles twice.
    let mut reached = alloc::vec![false; doc.nodes().len()];
    while let Some((node, parent)) = visit.pop() {
        if core::mem::replace(&mut reached[node.index()], true) {
            return Err(GltfTerrainError::Read {
                path: path.to_path_buf(),
                message: alloc::format!(
                    "node {} is reached twice: the node hierarchy is not a tree",
                    node.index()
                ),
            });
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        for child in node.children() {
            visit.push((child, world));
        }
        let Some(mesh) = node.mesh() else { continue };
        let mesh_name = mesh
            .name()
            .map_or_else(|| alloc::format!("#{}", mesh.index()), ToString::to_string);
        for (pi, prim) in mesh.primitives().enumerate() {
            let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
            let Some(positions) = reader.read_positions() else {
                // Named but unreadable: its data lies outside its buffer (a count, offset or
                // sparse block past the end).
                if prim.get(&gltf::Semantic::Positions).is_some() {
                    return Err(GltfTerrainError::Unreadable {
                        path: path.to_path_buf(),
                        mesh: mesh_name,
                        primitive: pi,
                        what: "POSITION",
                    });
                }
                return Err(GltfTerrainError::NoPositions {
                    path: path.to_path_buf(),
                    mesh: mesh_name,
                    primitive: pi,
                });
            };
            let base = vertices.len() as u32;
            let mut count = 0u32;
            for (vi, p) in positions.enumerate() {
                let v = world.transform_point3(Vec3::from(p));
                if !v.is_finite() {
                    return Err(GltfTerrainError::NonFiniteVertex {
                        path: path.to_path_buf(),
                        mesh: mesh_name,
                        primitive: pi,
                        vertex: vi,
                    });
                }
                vertices.push(v);
                count += 1;
            }
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None if prim.indices().is_some() => {
                    return Err(GltfTerrainError::Unreadable {
                        path: path.to_path_buf(),
                        mesh: mesh_name,
                        primitive: pi,
                        what: "indices",
                    });
                }
                None => (0..count).collect(),
            };
            if let Some(&index) = indices.iter().find(|&&i| i >= count) {
                return Err(GltfTerrainError::IndexOutOfRange {
                    path: path.to_path_buf(),
                    mesh: mesh_name,
                    primitive: pi,
                    index,
                });
            }
            // A mirroring transform flips the winding; undo it so front faces stay front faces.
            let flip = world.determinant() < 0.0;
            let mut push = |a: u32, b: u32, c: u32| {
                let t = if flip {
                    [base + a, base + c, base + b]
                } else {
                    [base + a, base + b, base + c]
                };
                triangles.push(t);
            };
            match prim.mode() {
                gltf::mesh::Mode::Triangles => {
                    for t in indices.chunks_exact(3) {
                        push(t[0], t[1], t[2]);
                    }
                }
                gltf::mesh::Mode::TriangleStrip => {
                    for (k, w) in indices.windows(3).enumerate() {
                        if k % 2 == 0 {
                            push(w[0], w[1], w[2])
                        } else {
                            push(w[1], w[0], w[2])
                        }
                    }
                }
                gltf::mesh::Mode::TriangleFan => {
                    for w in indices.get(1..).unwrap_or(&[]).windows(2) {
                        push(indices[0], w[0], w[1]);
                    }
                }
                _ => {}
            }
        }
    }
    if triangles.is_empty() {
        return Err(GltfTerrainError::NoTriangles {
            path: path.to_path_buf(),
        });
    }
    Ok((vertices, triangles))
}

/// Parses glTF bytes (a `.glb` or `.gltf`), refusing first what the `gltf` crate (1.4) trusts
/// without checking and panics on: a GLB whose declared length is shorter than its header, an
/// attribute, index, skin or animation accessor that does not exist or whose element type is
/// not the one its use reads, an animation channel whose target node or property does not
/// exist. `curve-bake` and the viewer parse their glTF files through this too; it is not part
/// of this crate's API.
///
/// # Errors
/// What is wrong, naming the mesh, primitive, accessor, skin or animation channel.
#[doc(hidden)]
pub fn parse_gltf(bytes: &[u8]) -> Result<gltf::Gltf, String> {
    if let Some(header) = bytes.strip_prefix(b"glTF") {
        let declared = header
            .get(4..8)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if declared.is_none_or(|n| n < 12) {
            return Err("the GLB header declares a length shorter than itself".into());
        }
    }
    let raw = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| e.to_string())?;
    let root = raw.document.into_json();
    unchecked_indices(&root)?;
    let document = gltf::Document::from_json(root).map_err(|e| e.to_string())?;
    Ok(gltf::Gltf {
        document,
        blob: raw.blob,
    })
}

/// The uses of `root`'s accessors, nodes and properties that `gltf` reads without checking
/// (see [`parse_gltf`]).
fn unchecked_indices(root: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::accessor::{ComponentType as C, Type as T};
    use gltf::json::animation::Property;
    use gltf::json::mesh::Semantic;
    use gltf::json::validation::Checked;

    // Whether accessor `index` exists and holds elements of one of `types`, components one of
    // `components`.
    let holds = |index: usize, types: &[T], components: &[C]| {
        root.accessors.get(index).is_some_and(|a| {
            matches!(a.type_, Checked::Valid(t) if types.contains(&t))
                && matches!(a.component_type, Checked::Valid(c) if components.contains(&c.0))
        })
    };
    let floats = [C::F32];
    let normalized = [C::F32, C::U8, C::U16, C::I8, C::I16];
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &prim.attributes {
                let i = index.value();
                let ok = match semantic {
                    Checked::Valid(Semantic::Positions | Semantic::Normals) => {
                        holds(i, &[T::Vec3], &floats)
                    }
                    Checked::Valid(Semantic::Tangents) => holds(i, &[T::Vec4], &floats),
                    Checked::Valid(Semantic::Joints(_)) => holds(i, &[T::Vec4], &[C::U8, C::U16]),
                    Checked::Valid(Semantic::Weights(_)) => holds(i, &[T::Vec4], &normalized),
                    Checked::Valid(Semantic::TexCoords(_)) => holds(i, &[T::Vec2], &normalized),
                    Checked::Valid(Semantic::Colors(_)) => {
                        holds(i, &[T::Vec3, T::Vec4], &normalized)
                    }
                    _ => i < root.accessors.len(),
                };
                if !ok {
                    return Err(alloc::format!(
                        "mesh {m} primitive {p}: attribute accessor {i} does not exist or holds \
                         the wrong type"
                    ));
                }
            }
            if let Some(index) = &prim.indices
                && !holds(index.value(), &[T::Scalar], &[C::U8, C::U16, C::U32])
            {
                return Err(alloc::format!(
                    "mesh {m} primitive {p}: index accessor {} does not exist or holds other \
                     than unsigned integers",
                    index.value()
                ));
            }
        }
    }
    for (k, skin) in root.skins.iter().enumerate() {
        if let Some(index) = &skin.inverse_bind_matrices
            && !holds(index.value(), &[T::Mat4], &floats)
        {
            return Err(alloc::format!(
                "skin {k}: inverse bind accessor {} does not exist or holds other than 4×4 \
                 float matrices",
                index.value()
            ));
        }
    }
    for (a, anim) in root.animations.iter().enumerate() {
        for (c, channel) in anim.channels.iter().enumerate() {
            let at = |what: &str| alloc::format!("animation {a} channel {c}: {what}");
            if channel.target.node.value() >= root.nodes.len() {
                return Err(at("its target node does not exist"));
            }
            let Checked::Valid(property) = channel.target.path else {
                return Err(at("its target property is unknown"));
            };
            let Some(sampler) = anim.samplers.get(channel.sampler.value()) else {
                return Err(at("its sampler does not exist"));
            };
            if !holds(sampler.input.value(), &[T::Scalar], &floats) {
                return Err(at("its key times are not a float accessor"));
            }
            let output = sampler.output.value();
            let ok = match property {
                Property::Translation | Property::Scale => holds(output, &[T::Vec3], &floats),
                Property::Rotation => holds(output, &[T::Vec4], &normalized),
                Property::MorphTargetWeights => holds(output, &[T::Scalar], &normalized),
            };
            if !ok {
                return Err(at(
                    "its values' accessor does not exist or holds the wrong type",
                ));
            }
        }
    }
    Ok(())
}

/// The binary data of every buffer of a parsed glTF file at `path`: the GLB's own chunk, a data
/// URI, or a file beside the glTF, indexed as `gltf.buffers()`. Images are never read (no image
/// decoder is linked). `curve-bake` reads animation data through this too.
///
/// # Errors
/// A message naming the buffer when it is missing, undecodable or shorter than declared.
pub(crate) fn gltf_buffers(gltf: &gltf::Gltf, dir: Option<&Path>) -> Result<Vec<Vec<u8>>, String> {
    use base64::Engine as _;
    let mut out = Vec::new();
    for buffer in gltf.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or("the GLB has no binary chunk")?,
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let b64 = rest.split_once(";base64,").map(|(_, d)| d).ok_or_else(|| {
                        alloc::format!("buffer {}: unsupported data URI", buffer.index())
                    })?;
                    base64::engine::general_purpose::STANDARD
                        .decode(b64)
                        .map_err(|e| alloc::format!("buffer {}: bad base64: {e}", buffer.index()))?
                } else {
                    let Some(dir) = dir else {
                        return Err(alloc::format!(
                            "buffer {}: a separate file ({uri}) read from memory",
                            buffer.index()
                        ));
                    };
                    let file = dir.join(uri);
                    std::fs::read(&file).map_err(|e| {
                        alloc::format!("buffer {}: {}: {e}", buffer.index(), file.display())
                    })?
                }
            }
        };
        if data.len() < buffer.length() {
            return Err(alloc::format!(
                "buffer {} holds {} bytes, {} declared",
                buffer.index(),
                data.len(),
                buffer.length()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// Loads a glTF file as a [`TriangleTerrain`] (see [`gltf_triangles`]). Degenerate triangles,
/// and those with a corner past [`MAX_COORDINATE`](crate::MAX_COORDINATE), are dropped and
/// counted in [`TriangleTerrain::skipped_degenerate`].
///
/// # Errors
/// As [`gltf_triangles`], and [`GltfTerrainError::Terrain`] if the terrain refuses the triangles.
pub fn load_gltf_terrain(path: &Path) -> Result<TriangleTerrain, GltfTerrainError> {
    let (vertices, triangles) = gltf_triangles(path)?;
    TriangleTerrain::new(vertices, triangles).map_err(|source| GltfTerrainError::Terrain {
        path: path.to_path_buf(),
        source,
    })
}

/// [`load_gltf_terrain`] of a `.glb` (or a `.gltf` with embedded buffers) already in memory;
/// `path` names it in errors.
///
/// # Errors
/// As [`load_gltf_terrain`]; a buffer in a separate file is refused.
pub fn load_gltf_terrain_from_slice(
    bytes: &[u8],
    path: &Path,
) -> Result<TriangleTerrain, GltfTerrainError> {
    let (vertices, triangles) = gltf_triangles_from_slice(bytes, path)?;
    TriangleTerrain::new(vertices, triangles).map_err(|source| GltfTerrainError::Terrain {
        path: path.to_path_buf(),
        source,
    })
}
