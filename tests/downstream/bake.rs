//! curve-bake with its default features: a BVH take baked, written, read back and walked.

mod common;

use curve_bake::{BakeOptions, bake_bvh, read_clip, write_clip};

fn main() {
    let path = std::env::args().nth(1).expect("usage: bake TAKE.bvh");
    let baked = bake_bvh(path.as_ref(), &BakeOptions::default())
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    let dir = std::env::temp_dir().join(format!("downstream-bake-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["take.clip.json", "take.clip.bin"] {
        let file = dir.join(name);
        write_clip(&baked.clip, &file, true).unwrap();
        assert_eq!(read_clip(&file).unwrap(), baked.clip, "{name} reads back");
    }
    std::fs::remove_dir_all(&dir).ok();
    let (landings, pelvis) = common::walk(&baked.clip, &common::step_terrain(), 4.0);
    assert!(landings.len() >= 4, "{path}: {} landings", landings.len());
    println!(
        "bake: {path}: {} feet, {:.2} s, {} landings (pelvis offset up to {pelvis:.3} m)",
        baked.clip.foot_count(),
        baked.clip.length(),
        landings.len()
    );
}
