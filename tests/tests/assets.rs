//! The committed generated assets equal a fresh generation, and load back as the same terrain.
//! Regenerate with `cargo run --release -p predict-eval -- --write-assets assets/terrain`.

use std::path::Path;

use predict_core::terrain::gltf_triangles;
use predict_eval::export::scene_glb;
use predict_eval::scenes;

#[test]
fn committed_terrains_equal_a_fresh_generation() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/terrain");
    let all = scenes::all();
    let committed = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "glb")
        })
        .count();
    assert_eq!(
        committed,
        all.len(),
        "assets/terrain holds {committed} files for {} scenes",
        all.len()
    );
    for scene in &all {
        let path = dir.join(format!("{}.glb", scene.name));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            bytes == scene_glb(scene),
            "{} differs from a fresh generation; rerun the command in this file's doc",
            path.display()
        );
        let (v, t) = gltf_triangles(&path).unwrap();
        assert_eq!(v, scene.vertices, "{}", scene.name);
        assert_eq!(t, scene.triangles, "{}", scene.name);
    }
}
