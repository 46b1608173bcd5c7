//! predict-core with its default features, as a new project depends on it.

mod common;

use predict_core::terrain::load_gltf_terrain;

fn main() {
    let clip = common::walk_clip();
    let (landings, pelvis) = common::walk(&clip, &common::step_terrain(), 3.0);
    common::check(&landings);

    let path = std::env::args().nth(1).expect("usage: core-default TERRAIN.glb");
    let terrain = load_gltf_terrain(path.as_ref()).unwrap_or_else(|e| panic!("{path}: {e}"));
    let (on_gltf, _) = common::walk(&clip, &terrain, 2.0);
    assert!(on_gltf.len() >= 2, "{path}: {} landings", on_gltf.len());

    common::degenerate_terrain_on_small_stack();
    println!(
        "core-default: {} landings on the step (pelvis offset up to {pelvis:.3} m), {} on {path}",
        landings.len(),
        on_gltf.len()
    );
}
