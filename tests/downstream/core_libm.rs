//! predict-core with `default-features = false, features = ["libm"]`: the `no_std` build (its
//! own BVH builder, no glTF), used from a host program.

mod common;

fn main() {
    let clip = common::walk_clip();
    let (landings, pelvis) = common::walk(&clip, &common::step_terrain(), 3.0);
    common::check(&landings);
    common::degenerate_terrain_on_small_stack();
    println!(
        "core-libm: {} landings on the step (pelvis offset up to {pelvis:.3} m)",
        landings.len()
    );
}
