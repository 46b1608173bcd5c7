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
    let gltf = gltf::Gltf::open(path).map_err(|e| read_err(e.to_string()))?;
    let buffers = gltf_buffers(&gltf, path).map_err(read_err)?;
    let doc = &gltf.document;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut visit: Vec<(gltf::Node<'_>, Mat4)> =
        match doc.default_scene().or_else(|| doc.scenes().next()) {
            Some(scene) => scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect(),
            None => doc.nodes().map(|n| (n, Mat4::IDENTITY)).collect(),
        };
    while let Some((node, parent)) = visit.pop() {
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

/// The binary data of every buffer of a parsed glTF file at `path`: the GLB's own chunk, a data
/// URI, or a file beside the glTF, indexed as `gltf.buffers()`. Images are never read (no image
/// decoder is linked). `curve-bake` reads animation data through this too.
///
/// # Errors
/// A message naming the buffer when it is missing, undecodable or shorter than declared.
pub(crate) fn gltf_buffers(gltf: &gltf::Gltf, path: &Path) -> Result<Vec<Vec<u8>>, String> {
    use base64::Engine as _;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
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

/// Loads a glTF file as a [`TriangleTerrain`] (see [`gltf_triangles`]). Degenerate triangles are
/// dropped and counted in [`TriangleTerrain::skipped_degenerate`].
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
