//! Loading terrain from glTF: node transforms, index widths, strips and fans, and clear errors.

use std::path::{Path, PathBuf};

use base64::Engine as _;
use predict_core::glam::Vec3;
use predict_core::terrain::{
    BoxSweep, GltfTerrainError, Terrain, gltf_triangles, load_gltf_terrain,
};

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gltf-terrain-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One primitive: positions, indices, index component type, mode.
type Prim = (Vec<[f32; 3]>, Vec<u32>, u32, u32);

/// A glTF with one node (translated by `offset`) holding a mesh of the given primitives:
/// `(positions, indices, component type, mode)`; component type 5121 u8, 5123 u16, 5125 u32.
fn write_gltf(dir: &Path, name: &str, offset: [f32; 3], prims: &[Prim]) -> PathBuf {
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut primitives = Vec::new();
    for (positions, indices, ctype, mode) in prims {
        let start = bin.len();
        for p in positions {
            for c in p {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{start},"byteLength":{}}}"#,
            bin.len() - start
        ));
        let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
        for p in positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let pos_acc = accessors.len();
        accessors.push(format!(r#"{{"bufferView":{},"componentType":5126,"count":{},"type":"VEC3","min":{:?},"max":{:?}}}"#, views.len() - 1, positions.len(), lo, hi));
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let start = bin.len();
        for &i in indices {
            match ctype {
                5121 => bin.push(i as u8),
                5123 => bin.extend_from_slice(&(i as u16).to_le_bytes()),
                _ => bin.extend_from_slice(&i.to_le_bytes()),
            }
        }
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{start},"byteLength":{}}}"#,
            bin.len() - start
        ));
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let idx_acc = accessors.len();
        accessors.push(format!(
            r#"{{"bufferView":{},"componentType":{ctype},"count":{},"type":"SCALAR"}}"#,
            views.len() - 1,
            indices.len()
        ));
        primitives.push(format!(
            r#"{{"attributes":{{"POSITION":{pos_acc}}},"indices":{idx_acc},"mode":{mode}}}"#
        ));
    }
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0,"translation":{offset:?}}}],"meshes":[{{"name":"ground","primitives":[{}]}}],"buffers":[{{"byteLength":{},"uri":"{uri}"}}],"bufferViews":[{}],"accessors":[{}]}}"#,
        primitives.join(","),
        bin.len(),
        views.join(","),
        accessors.join(",")
    );
    let path = dir.join(name);
    std::fs::write(&path, json).unwrap();
    path
}

fn quad() -> Vec<[f32; 3]> {
    vec![
        [-1.0, 0.0, -1.0],
        [-1.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [1.0, 0.0, -1.0],
    ]
}

#[test]
fn gltf_primitives_index_widths_modes_and_transforms() {
    let dir = tempdir("ok");
    let prims = vec![
        (quad(), vec![0, 1, 2, 0, 2, 3], 5121, 4), // u8 triangle list
        (
            quad().iter().map(|p| [p[0] + 3.0, p[1], p[2]]).collect(),
            vec![0, 1, 3, 2],
            5123,
            5,
        ), // u16 strip
        (
            quad().iter().map(|p| [p[0] + 6.0, p[1], p[2]]).collect(),
            vec![0, 1, 2, 3],
            5125,
            6,
        ), // u32 fan
        (
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
            vec![0, 1, 2],
            5123,
            4,
        ), // degenerate
    ];
    let path = write_gltf(&dir, "ground.gltf", [0.0, 0.5, 0.0], &prims);
    let (v, t) = gltf_triangles(&path).unwrap();
    assert_eq!(t.len(), 2 + 2 + 2 + 1);
    assert!(
        v.iter().all(|p| (p.y - 0.5).abs() < 1e-6),
        "the node's translation is applied"
    );
    let terrain = load_gltf_terrain(&path).unwrap();
    assert_eq!(terrain.skipped_degenerate(), 1);
    for x in [0.0, 3.0, 6.0] {
        let hit = terrain
            .sweep_box(&BoxSweep::vertical(
                Vec3::new(x, 1.0, 0.0),
                Vec3::splat(0.1),
                0.0,
                2.0,
            ))
            .unwrap()
            .unwrap();
        assert!(
            (hit.time_of_impact - 0.4).abs() < 1e-5,
            "x = {x}: {}",
            hit.time_of_impact
        );
        assert!(
            hit.status.is_clear(),
            "front faces stay front faces (strip winding)"
        );
    }
}

#[test]
fn gltf_errors_name_the_file_mesh_and_primitive() {
    let dir = tempdir("bad");
    let nan = write_gltf(
        &dir,
        "nan.gltf",
        [0.0; 3],
        &[(
            vec![[0.0, f32::NAN, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            vec![0, 1, 2],
            5123,
            4,
        )],
    );
    let e = gltf_triangles(&nan).unwrap_err();
    assert!(
        matches!(
            e,
            GltfTerrainError::NonFiniteVertex {
                primitive: 0,
                vertex: 0,
                ..
            }
        ) || matches!(e, GltfTerrainError::Read { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("nan.gltf"));
    let range = write_gltf(
        &dir,
        "range.gltf",
        [0.0; 3],
        &[
            (quad(), vec![0, 1, 2], 5123, 4),
            (quad(), vec![0, 1, 9], 5123, 4),
        ],
    );
    let e = gltf_triangles(&range).unwrap_err();
    assert!(
        matches!(
            e,
            GltfTerrainError::IndexOutOfRange {
                primitive: 1,
                index: 9,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("mesh ground primitive 1"), "{e}");
    let lines = write_gltf(
        &dir,
        "lines.gltf",
        [0.0; 3],
        &[(quad(), vec![0, 1, 2, 3], 5123, 1)],
    );
    assert!(matches!(
        gltf_triangles(&lines).unwrap_err(),
        GltfTerrainError::NoTriangles { .. }
    ));
    let missing = gltf_triangles(Path::new("/nonexistent/terrain.glb")).unwrap_err();
    assert!(missing.to_string().contains("/nonexistent/terrain.glb"));
    let garbage = dir.join("garbage.glb");
    std::fs::write(&garbage, b"not a gltf").unwrap();
    assert!(
        gltf_triangles(&garbage)
            .unwrap_err()
            .to_string()
            .contains("garbage.glb")
    );
}

/// The real characters under `../shared/assets/characters/` are GLB files with binary chunks and
/// node hierarchies; their meshes load as triangle soups.
#[test]
fn gltf_loads_the_shared_characters_as_triangles() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/assets/characters");
    assert!(
        dir.is_dir(),
        "the shared characters are missing: {}",
        dir.display()
    );
    for name in ["RobotExpressive.glb", "CesiumMan.glb", "Fox.glb"] {
        let terrain = load_gltf_terrain(&dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            terrain.triangles().len() > 500,
            "{name}: {} triangles",
            terrain.triangles().len()
        );
    }
}
