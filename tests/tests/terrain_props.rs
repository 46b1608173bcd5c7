//! Differential tests of the terrain queries: the BVH against brute force, the clipping narrow
//! phase against the separating-axis one, and parry3d as a second oracle.

use parry3d::math::Pose;
use parry3d::query::{ShapeCastOptions, cast_shapes};
use parry3d::shape::{Cuboid, TriMesh};
use predict_core::glam::{Quat, Vec3};
use predict_core::terrain::{
    BoxSweep, BruteForceTerrain, HitStatus, MAX_RAY_BATCH, PATCH_TRIANGLES, ProfileHit,
    ProfileQuery, Ray, RayHit, RegionPrefetch, SweepHit, Terrain, TerrainError, TrianglePatch,
    TriangleTerrain, Walked,
};
use predict_tests::strategies::{TestMesh, direction, rotation, rough_heightfield, triangle_soup};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    predict_tests::strategies::proptest_config(256)
}

fn terrains(mesh: &TestMesh) -> (TriangleTerrain, BruteForceTerrain) {
    let bvh = TriangleTerrain::new(mesh.vertices.clone(), mesh.triangles.clone()).unwrap();
    let brute = bvh.to_brute_force();
    (bvh, brute)
}

/// A terrain with only the queries the trait requires: the rest are the trait's defaults.
struct Plain<'a>(&'a BruteForceTerrain);

impl Terrain for Plain<'_> {
    fn sweep_box(&self, sweep: &BoxSweep) -> Result<Option<SweepHit>, TerrainError> {
        self.0.sweep_box(sweep)
    }

    fn cast_ray(&self, ray: &Ray) -> Result<Option<RayHit>, TerrainError> {
        self.0.cast_ray(ray)
    }

    fn profile(
        &self,
        query: &ProfileQuery,
        out: &mut [Option<SweepHit>],
    ) -> Result<(), TerrainError> {
        self.0.profile(query, out)
    }
}

/// A sweep asked for its time alone gives the whole sweep's time, status and triangle: from the
/// BVH, the brute force and the trait's default.
fn same_time(
    bvh: &TriangleTerrain,
    brute: &BruteForceTerrain,
    s: &BoxSweep,
    hit: Option<SweepHit>,
) -> Result<(), TestCaseError> {
    let want = hit.as_ref().map(ProfileHit::from);
    prop_assert_eq!(bvh.sweep_box_time(s).unwrap(), want, "{:?}", s);
    prop_assert_eq!(brute.sweep_box_time(s).unwrap(), want, "{:?}", s);
    prop_assert_eq!(Plain(brute).sweep_box_time(s).unwrap(), want, "{:?}", s);
    Ok(())
}

fn same(a: Option<SweepHit>, b: Option<SweepHit>) -> Result<(), TestCaseError> {
    match (a, b) {
        (None, None) => Ok(()),
        (Some(a), Some(b)) => {
            prop_assert!(
                (a.time_of_impact - b.time_of_impact).abs() <= 1e-4,
                "toi {} vs {}",
                a.time_of_impact,
                b.time_of_impact
            );
            prop_assert_eq!(
                a.status == HitStatus::StartInside,
                b.status == HitStatus::StartInside
            );
            Ok(())
        }
        (a, b) => Err(TestCaseError::fail(format!(
            "hit/miss differ: {a:?} vs {b:?}"
        ))),
    }
}

/// A vertical sweep over a heightfield's area, from 0–0.6 m above its highest point or lower.
fn vertical_sweeps(mesh: &TestMesh) -> impl Strategy<Value = Vec<BoxSweep>> + use<> {
    let (lo, hi) = mesh
        .vertices
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    prop::collection::vec(
        (
            0.0f32..1.0,
            0.0f32..1.0,
            -0.4f32..0.8,
            prop::array::uniform3(0.01f32..0.15),
            -3.2f32..3.2,
            0.0f32..1.5,
        ),
        1..16,
    )
    .prop_map(move |qs| {
        qs.into_iter()
            .map(|(u, w, y, h, yaw, d)| {
                let c = Vec3::new(lo.x + u * (hi.x - lo.x), hi.y + y, lo.z + w * (hi.z - lo.z));
                BoxSweep::vertical(c, Vec3::from_array(h), yaw, d)
            })
            .collect()
    })
}

fn general_sweeps() -> impl Strategy<Value = Vec<BoxSweep>> {
    prop::collection::vec(
        (
            prop::array::uniform3(-0.5f32..2.5),
            prop::array::uniform3(0.01f32..0.2),
            rotation(),
            direction(),
            0.0f32..2.0,
        ),
        1..16,
    )
    .prop_map(|qs| {
        qs.into_iter()
            .map(|(c, h, rotation, direction, max_distance)| BoxSweep {
                center: Vec3::from_array(c),
                half_extents: Vec3::from_array(h),
                rotation,
                direction,
                max_distance,
            })
            .collect()
    })
}

/// Flat boxes (no height: a tilted sole) moving straight down, tilted up to 80° (past 60° they
/// take the separating axes).
fn flat_sweeps() -> impl Strategy<Value = Vec<BoxSweep>> {
    prop::collection::vec(
        (
            prop::array::uniform3(-0.5f32..2.5),
            (0.01f32..0.2, 0.01f32..0.2),
            (
                prop::array::uniform3(-1.0f32..1.0),
                -1.4f32..1.4,
                -3.2f32..3.2,
            ),
            0.0f32..2.0,
        ),
        1..16,
    )
    .prop_map(|qs| {
        qs.into_iter()
            .map(|(c, (hx, hz), (axis, tilt, yaw), max_distance)| BoxSweep {
                center: Vec3::from_array(c),
                half_extents: Vec3::new(hx, 0.0, hz),
                rotation: Quat::from_axis_angle(Vec3::from_array(axis).normalize_or(Vec3::X), tilt)
                    * Quat::from_rotation_y(yaw),
                direction: Vec3::NEG_Y,
                max_distance,
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(config())]

    // The BVH and the brute force run the same narrow phases and keep the same hit of equal
    // times (the lowest triangle index), so they agree exactly: time, point, normal, triangle.
    #[test]
    fn bvh_matches_brute_force_vertical((mesh, sweeps) in rough_heightfield().prop_flat_map(|m| { let s = vertical_sweeps(&m); (Just(m), s) })) {
        let (bvh, brute) = terrains(&mesh);
        for s in &sweeps {
            let hit = bvh.sweep_box(s).unwrap();
            prop_assert_eq!(hit, brute.sweep_box(s).unwrap(), "{:?}", s);
            same_time(&bvh, &brute, s, hit)?;
        }
    }

    #[test]
    fn bvh_matches_brute_force_general(mesh in prop_oneof![rough_heightfield(), triangle_soup()], sweeps in general_sweeps(), flat in flat_sweeps()) {
        let (bvh, brute) = terrains(&mesh);
        for s in sweeps.iter().chain(&flat) {
            let hit = bvh.sweep_box(s).unwrap();
            prop_assert_eq!(hit, brute.sweep_box(s).unwrap(), "{:?}", s);
            same_time(&bvh, &brute, s, hit)?;
        }
    }

    #[test]
    fn bvh_matches_brute_force_rays(mesh in prop_oneof![rough_heightfield(), triangle_soup()], rays in prop::collection::vec((prop::array::uniform3(-0.5f32..2.5), direction(), 0.0f32..3.0), 1..16)) {
        let (bvh, brute) = terrains(&mesh);
        for (o, d, l) in rays {
            let ray = Ray::new(Vec3::from_array(o), d, l);
            prop_assert_eq!(bvh.cast_ray(&ray).unwrap(), brute.cast_ray(&ray).unwrap(), "{:?}", ray);
        }
    }

    #[test]
    fn ray_batches_equal_single_rays(mesh in prop_oneof![rough_heightfield(), triangle_soup()], origins in prop::collection::vec(prop::array::uniform3(-0.5f32..2.5), 1..=16), reach in 0.0f32..3.0) {
        // Heightfield rays hit shared edges and corners often: of equal distances every query
        // keeps the lowest triangle index, so a batch's hit is the single ray's, whole.
        let (bvh, brute) = terrains(&mesh);
        let origins: Vec<Vec3> = origins.into_iter().map(Vec3::from_array).collect();
        let mut out = [None; 16];
        bvh.cast_rays_down(&origins, reach, &mut out).unwrap();
        let mut oracle = [None; 16];
        brute.cast_rays_down(&origins, reach, &mut oracle).unwrap();
        for (i, &o) in origins.iter().enumerate() {
            let single = bvh.cast_ray(&Ray::new(o, Vec3::NEG_Y, reach)).unwrap();
            for batch in [out[i], oracle[i]] {
                prop_assert_eq!(batch, single, "ray {} from {}", i, o);
            }
            prop_assert_eq!(oracle[i], brute.cast_ray(&Ray::new(o, Vec3::NEG_Y, reach)).unwrap());
        }
        prop_assert!(out[origins.len()..].iter().all(Option::is_none));
    }

    #[test]
    fn profile_equals_separate_sweeps((mesh, sweeps) in rough_heightfield().prop_flat_map(|m| { let s = vertical_sweeps(&m); (Just(m), s) }), count in 1usize..=32, dx in -1.0f32..1.0, dz in -1.0f32..1.0, last in 0.0f32..=1.0) {
        // The last box's reach anywhere from none to the first's: the boxes stop at a sloping
        // line, as the predictor's do.
        let (bvh, brute) = terrains(&mesh);
        let s = sweeps[0];
        let query = ProfileQuery {
            start: s.center,
            end: s.center + Vec3::new(dx, 0.1, dz),
            count,
            half_extents: s.half_extents,
            yaw: s.rotation.to_euler(predict_core::glam::EulerRot::YXZ).0,
            max_distance: s.max_distance,
            max_distance_last: s.max_distance * last,
        };
        let mut out = [None; 32];
        bvh.profile(&query, &mut out).unwrap();
        let mut oracle = [None; 32];
        brute.profile(&query, &mut oracle).unwrap();
        // Times only: the BVH's own search, and the trait's default (through `profile`).
        let mut times = [None; 32];
        bvh.profile_times(&query, &mut times).unwrap();
        let mut oracle_times = [None; 32];
        brute.profile_times(&query, &mut oracle_times).unwrap();
        for i in 0..count {
            let single = bvh.sweep_box(&query.sweep(i)).unwrap();
            same(out[i], single)?;
            same(out[i], oracle[i])?;
            prop_assert_eq!(times[i], out[i].as_ref().map(ProfileHit::from));
            prop_assert_eq!(oracle_times[i], oracle[i].as_ref().map(ProfileHit::from));
        }
        prop_assert!(out[count..].iter().all(Option::is_none));
        prop_assert!(times[count..].iter().all(Option::is_none));
    }

    /// A patch gathered around a spot answers every sweep and ray batch its box covers exactly
    /// as the terrain does (the same triangle of equal hits too), and declines the rest.
    #[test]
    fn a_patch_answers_as_its_terrain(mesh in prop_oneof![rough_heightfield(), triangle_soup()], corner in prop::array::uniform3(-0.2f32..1.5), size in prop::array::uniform3(0.05f32..1.2), sweeps in general_sweeps(), origins in prop::collection::vec(prop::array::uniform3(-0.2f32..2.5), 1..=MAX_RAY_BATCH), reach in 0.0f32..1.5) {
        let (bvh, _) = terrains(&mesh);
        let (min, max) = (Vec3::from_array(corner), Vec3::from_array(corner) + Vec3::from_array(size));
        let mut patch = TrianglePatch::new();
        if !bvh.gather(min, max, &mut patch) {
            // Only when more triangles meet the box than a patch holds; it covers nothing then.
            prop_assert!(patch.is_empty());
            prop_assert!(patch.sweep_box(&sweeps[0]).is_none());
            return Ok(());
        }
        // Upright sweeps and rays made to fit inside the box (the landing's case): always
        // covered. The random sweeps as they are: answered where covered, declined elsewhere.
        let span = max - min;
        let at = |p: Vec3, lo: Vec3, hi: Vec3| lo + (p / 2.5).clamp(Vec3::ZERO, Vec3::ONE) * (hi - lo);
        for s in &sweeps {
            let half = Vec3::new(span.x.min(span.z) * 0.2, span.y * 0.1, span.x.min(span.z) * 0.2);
            let down = span.y * 0.5;
            // Its yawed bounds are at most half·√2 across in x and z.
            let r = (half.x * half.x + half.z * half.z).sqrt() + 1e-3;
            let c = at(s.center, Vec3::new(min.x + r, min.y + half.y + down + 1e-3, min.z + r), Vec3::new(max.x - r, max.y - half.y - 1e-3, max.z - r));
            let yaw = s.rotation.to_euler(predict_core::glam::EulerRot::YXZ).0;
            let upright = BoxSweep::vertical(c, half, yaw, down);
            let hit = patch.sweep_box(&upright);
            prop_assert!(hit.is_some(), "an upright sweep inside the box declined: {:?}", upright);
            prop_assert_eq!(hit.unwrap().unwrap(), bvh.sweep_box(&upright).unwrap(), "{:?}", upright);
            if let Some(hit) = patch.sweep_box(s) {
                prop_assert_eq!(hit.unwrap(), bvh.sweep_box(s).unwrap(), "{:?}", s);
            }
            // The sole the landing drops (a flat box tilted a little), answered where covered.
            let sole = BoxSweep {
                half_extents: Vec3::new(half.x, 0.0, half.z),
                rotation: Quat::from_axis_angle(s.direction, 0.3) * Quat::from_rotation_y(yaw),
                ..upright
            };
            if let Some(hit) = patch.sweep_box(&sole) {
                prop_assert_eq!(hit.unwrap(), bvh.sweep_box(&sole).unwrap(), "{:?}", sole);
            }
            // Times only: the same hits, covered where the whole sweeps are.
            for q in [&upright, s, &sole] {
                let full = patch.sweep_box(q).map(|h| h.unwrap().map(|h| ProfileHit::from(&h)));
                prop_assert_eq!(patch.sweep_box_time(q).map(Result::unwrap), full, "{:?}", q);
            }
        }
        let reach = reach.min(span.y * 0.9);
        let origins: Vec<Vec3> = origins.into_iter().map(|o| at(Vec3::from_array(o), Vec3::new(min.x, min.y + reach, min.z) + 1e-3, max - 1e-3)).collect();
        let mut from_patch = [None; MAX_RAY_BATCH];
        let done = patch.cast_rays_down(&origins, reach, &mut from_patch);
        prop_assert!(done.is_some(), "rays inside the box declined");
        done.unwrap().unwrap();
        let mut from_bvh = [None; MAX_RAY_BATCH];
        bvh.cast_rays_down(&origins, reach, &mut from_bvh).unwrap();
        prop_assert_eq!(from_patch, from_bvh);
        // Past the box: declined.
        let beyond = Ray::new(max + Vec3::ONE, Vec3::NEG_Y, 0.5);
        prop_assert!(patch.cast_rays_down(&[beyond.origin], 0.5, &mut from_patch).is_none());
    }

    /// A region walked to its end answers the gathers and transition profiles inside it from
    /// the leaves it met, and those outside from the tree: through `Walked`, every answer is
    /// the terrain's own (the same triangles, times and ties).
    #[test]
    fn a_walked_region_answers_as_its_terrain(mesh in prop_oneof![rough_heightfield(), triangle_soup()], corner in prop::array::uniform3(-0.5f32..1.5), size in prop::array::uniform3(0.1f32..2.5), boxes in prop::collection::vec((prop::array::uniform3(0.0f32..=1.0), prop::array::uniform3(0.0f32..=1.0), 0.01f32..0.3, -3.2f32..3.2, 1usize..=32, 0.0f32..=1.0), 1..6)) {
        let (bvh, _) = terrains(&mesh);
        let (min, max) = (Vec3::from_array(corner), Vec3::from_array(corner) + Vec3::from_array(size));
        let mut region = RegionPrefetch::new(min, max);
        while bvh.prefetch_step(&mut region) {}
        prop_assert!(region.is_done());
        let walked = Walked { terrain: &bvh, region: Some(&region) };
        let span = max - min;
        for &(a, b, h, yaw, count, last) in &boxes {
            // Two points in the region, a box size; the profile between them and a gather box
            // about the second, both within the region when they fit in it.
            let (a, b) = (min + Vec3::from_array(a) * span, min + Vec3::from_array(b) * span);
            let half = Vec3::new(h, h * 0.5, h * 1.5);
            let r = (half.x * half.x + half.z * half.z).sqrt() + 1e-3;
            let fall = (a.y.min(b.y) - min.y).max(0.0) * last;
            let query = ProfileQuery {
                start: a + Vec3::Y * half.y,
                end: b + Vec3::Y * half.y,
                count,
                half_extents: half,
                yaw,
                max_distance: fall,
                max_distance_last: fall * last,
            };
            let mut got = [None; 32];
            walked.profile_times(&query, &mut got).unwrap();
            let mut want = [None; 32];
            bvh.profile_times(&query, &mut want).unwrap();
            prop_assert_eq!(got, want, "{:?}", query);
            let (glo, ghi) = (b - Vec3::new(h, 2.0 * h, h), b + Vec3::new(h, 2.0 * h, h));
            let (mut from_walk, mut from_tree) = (TrianglePatch::new(), TrianglePatch::new());
            let ok = walked.gather(glo, ghi, &mut from_walk);
            prop_assert_eq!(ok, bvh.gather(glo, ghi, &mut from_tree));
            prop_assert_eq!(from_walk.len(), from_tree.len());
            // The same triangles, in the same order: every query the two answer is the same.
            let down = BoxSweep::vertical(b + Vec3::Y * h, Vec3::splat(h * 0.5), yaw, h);
            prop_assert_eq!(from_walk.sweep_box(&down).map(Result::unwrap), from_tree.sweep_box(&down).map(Result::unwrap));
            // A whole walk (one that met no more leaves than it keeps) covers just what lies
            // inside its box: the profile's and the gather's bounds when they fit.
            let whole = region.covers(min, max);
            let inside = |lo: Vec3, hi: Vec3| lo.cmpge(min).all() && hi.cmple(max).all();
            let bounds = (a.min(b) - Vec3::new(r, fall, r), a.max(b) + Vec3::new(r, 2.0 * half.y, r));
            prop_assert_eq!(region.covers(bounds.0, bounds.1), whole && inside(bounds.0, bounds.1));
            prop_assert_eq!(region.covers(glo, ghi), whole && inside(glo, ghi));
        }
        prop_assert!(!region.covers(min - Vec3::splat(0.01), max));
    }

    /// Clipping (vertical path) and separating axes (the same sweep seen in a rotated world) are
    /// independent narrow phases; they agree to 1e-4 m except where a box only grazes a triangle.
    #[test]
    fn clipping_agrees_with_separating_axes((mesh, sweeps) in rough_heightfield().prop_flat_map(|m| { let s = vertical_sweeps(&m); (Just(m), s) }), world in rotation()) {
        let (_, brute) = terrains(&mesh);
        let rotated = BruteForceTerrain::new(mesh.vertices.iter().map(|v| world * *v).collect(), mesh.triangles.clone()).unwrap();
        let turn = |s: &BoxSweep, grow: f32| BoxSweep {
            center: world * s.center,
            half_extents: s.half_extents + Vec3::splat(grow),
            rotation: world * s.rotation,
            direction: world * s.direction,
            max_distance: s.max_distance + grow,
        };
        for s in &sweeps {
            let clip = brute.sweep_box(s).unwrap();
            let sat = rotated.sweep_box(&turn(s, 0.0)).unwrap();
            match (clip, sat) {
                (Some(a), Some(b)) => prop_assert!((a.time_of_impact - b.time_of_impact).abs() <= 1e-4, "clip {} sat {}", a.time_of_impact, b.time_of_impact),
                (None, None) => {}
                (Some(_), None) => prop_assert!(rotated.sweep_box(&turn(s, 2e-4)).unwrap().is_some(), "clip hit, SAT missed by more than grazing"),
                (None, Some(_)) => {
                    let grown = BoxSweep { half_extents: s.half_extents + Vec3::splat(2e-4), max_distance: s.max_distance + 2e-4, ..*s };
                    prop_assert!(brute.sweep_box(&grown).unwrap().is_some(), "SAT hit, clip missed by more than grazing");
                }
            }
        }
    }

    /// parry3d's shape cast as a second oracle. Where it differs from ours by more than 1e-4 m,
    /// ours is shown exact by brute force: the box just before our time of impact touches
    /// nothing, just after it overlaps the terrain. parry may stop short (by up to ~2 cm).
    #[test]
    fn parry_agrees_or_ours_is_exact(mesh in rough_heightfield(), sweeps in general_sweeps(), vsweeps in rough_heightfield().prop_flat_map(|m| vertical_sweeps(&m))) {
        let (bvh, brute) = terrains(&mesh);
        let trimesh = TriMesh::new(mesh.vertices.clone(), mesh.triangles.clone()).unwrap();
        for s in sweeps.iter().chain(&vsweeps) {
            let ours = bvh.sweep_box(s).unwrap();
            let cuboid = Cuboid::new(s.half_extents);
            let pose = Pose::from_parts(s.center, s.rotation);
            let options = ShapeCastOptions { max_time_of_impact: s.max_distance, ..ShapeCastOptions::default() };
            let theirs = cast_shapes(&pose, s.direction, &cuboid, &Pose::IDENTITY, Vec3::ZERO, &trimesh, options).unwrap();
            let at = |d: f32| BoxSweep { center: s.center + s.direction * d, max_distance: 0.0, ..*s };
            if let Some(h) = ours {
                if h.time_of_impact > 1e-3 && h.status != HitStatus::StartInside {
                    prop_assert!(brute.sweep_box(&at(h.time_of_impact - 1e-3)).unwrap().is_none(), "box overlaps before our impact");
                }
                // Touching at our impact: the box grown by 1e-4 m overlaps the terrain there.
                let touch = BoxSweep { half_extents: s.half_extents + Vec3::splat(1e-4), ..at(h.time_of_impact) };
                let after = brute.sweep_box(&touch).unwrap();
                prop_assert!(after.is_some_and(|a| a.status == HitStatus::StartInside), "box does not touch at our impact: {s:?} {h:?}");
            }
            match (ours, theirs) {
                (Some(a), Some(b)) => {
                    let d = a.time_of_impact - b.time_of_impact;
                    // Agreement, or parry stopping short; never parry finding a contact earlier.
                    prop_assert!(d.abs() <= 1e-4 || (d < 0.0 && d > -0.025) || d > 0.0 && d < 0.025, "ours {} parry {}", a.time_of_impact, b.time_of_impact);
                }
                (None, Some(b)) => {
                    // parry reports a contact we do not: only as a shortfall near the end of the sweep.
                    let grown = BoxSweep { max_distance: s.max_distance + 0.03, half_extents: s.half_extents + Vec3::splat(1e-3), ..*s };
                    prop_assert!(bvh.sweep_box(&grown).unwrap().is_some(), "parry hit at {} where nothing is near", b.time_of_impact);
                }
                _ => {}
            }
        }
    }
}

fn flat(y: f32, size: f32, at: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let v = vec![
        at + Vec3::new(-size, y, -size),
        at + Vec3::new(-size, y, size),
        at + Vec3::new(size, y, size),
        at + Vec3::new(size, y, -size),
    ];
    (v, vec![[0, 1, 2], [0, 2, 3]])
}

#[test]
fn empty_terrain_misses_everything() {
    let t = TriangleTerrain::new(vec![], vec![]).unwrap();
    assert_eq!(
        t.sweep_box(&BoxSweep::vertical(Vec3::ZERO, Vec3::splat(0.1), 0.0, 10.0))
            .unwrap(),
        None
    );
    assert_eq!(
        t.cast_ray(&Ray::new(Vec3::ZERO, Vec3::NEG_Y, 10.0))
            .unwrap(),
        None
    );
    let q = ProfileQuery {
        start: Vec3::ZERO,
        end: Vec3::X,
        count: 4,
        half_extents: Vec3::splat(0.1),
        yaw: 0.0,
        max_distance: 1.0,
        max_distance_last: 1.0,
    };
    let mut out = [None; 4];
    t.profile(&q, &mut out).unwrap();
    assert!(out.iter().all(Option::is_none));
}

#[test]
fn profile_times_tell_faces_apart_at_any_yaw() {
    // A level floor at y = 0 facing up, and over half of it a face at y = 0.2 facing down (the
    // underside of a closed volume): boxes coming down over that half meet its back face, the
    // rest the floor, at every yaw.
    let (mut v, mut t) = flat(0.0, 2.0, Vec3::ZERO);
    let base = v.len() as u32;
    v.extend([
        Vec3::new(-2.0, 0.2, -2.0),
        Vec3::new(0.0, 0.2, -2.0),
        Vec3::new(0.0, 0.2, 2.0),
        Vec3::new(-2.0, 0.2, 2.0),
    ]);
    // Clockwise seen from above: the normal points down.
    t.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
    let terrain = TriangleTerrain::new(v, t).unwrap();
    for yaw in [0.0f32, 0.7, 2.5, -1.9] {
        let q = ProfileQuery {
            start: Vec3::new(-1.5, 0.4, 0.0),
            end: Vec3::new(1.5, 0.4, 0.0),
            count: 8,
            half_extents: Vec3::new(0.05, 0.05, 0.1),
            yaw,
            max_distance: 1.0,
            max_distance_last: 1.0,
        };
        let mut full = [None; 8];
        terrain.profile(&q, &mut full).unwrap();
        let mut times = [None; 8];
        terrain.profile_times(&q, &mut times).unwrap();
        let statuses: Vec<_> = times.iter().map(|h| h.unwrap().status).collect();
        assert!(
            statuses.contains(&HitStatus::Clear) && statuses.contains(&HitStatus::BackFace),
            "yaw {yaw}: {statuses:?}"
        );
        for (i, (f, h)) in full.iter().zip(&times).enumerate() {
            assert_eq!(*h, f.as_ref().map(ProfileHit::from), "yaw {yaw}, box {i}");
        }
    }
}

#[test]
fn start_inside_is_flagged_and_back_faces_too() {
    let (v, t) = flat(0.0, 2.0, Vec3::ZERO);
    let terrain = TriangleTerrain::new(v, t).unwrap();
    let inside = terrain
        .sweep_box(&BoxSweep::vertical(
            Vec3::new(0.0, 0.05, 0.0),
            Vec3::splat(0.1),
            0.3,
            1.0,
        ))
        .unwrap()
        .unwrap();
    assert_eq!(inside.status, HitStatus::StartInside);
    assert_eq!(inside.time_of_impact, 0.0);
    // From below, a downward sweep never meets the ground; an upward one meets its back face.
    assert!(
        terrain
            .sweep_box(&BoxSweep::vertical(
                Vec3::new(0.0, -0.5, 0.0),
                Vec3::splat(0.1),
                0.0,
                1.0
            ))
            .unwrap()
            .is_none()
    );
    let up = BoxSweep {
        direction: Vec3::Y,
        ..BoxSweep::vertical(Vec3::new(0.0, -0.5, 0.0), Vec3::splat(0.1), 0.0, 1.0)
    };
    let back = terrain.sweep_box(&up).unwrap().unwrap();
    assert_eq!(back.status, HitStatus::BackFace);
    assert!((back.time_of_impact - 0.4).abs() < 1e-5);
    assert!(
        back.normal.y < -0.99,
        "normal faces the box: {}",
        back.normal
    );
}

#[test]
fn ten_thousand_identical_triangles_deep_tree() {
    let (v, _) = flat(0.0, 1.0, Vec3::ZERO);
    let tris = vec![[0u32, 1, 2]; 10_000];
    let terrain = TriangleTerrain::new(v, tris).unwrap();
    assert_eq!(terrain.triangles().len(), 10_000);
    let hit = terrain
        .sweep_box(&BoxSweep::vertical(
            Vec3::new(-0.5, 0.5, 0.5),
            Vec3::splat(0.05),
            0.0,
            1.0,
        ))
        .unwrap()
        .unwrap();
    assert!((hit.time_of_impact - 0.45).abs() < 1e-5);
    let brute = terrain.to_brute_force();
    let b = brute
        .sweep_box(&BoxSweep::vertical(
            Vec3::new(-0.5, 0.5, 0.5),
            Vec3::splat(0.05),
            0.0,
            1.0,
        ))
        .unwrap()
        .unwrap();
    assert_eq!(hit.time_of_impact, b.time_of_impact);
}

#[test]
fn huge_coordinates_keep_precision() {
    let at = Vec3::new(1e5, 0.0, -1e5);
    let (v, t) = flat(10.0, 3.0, at);
    let terrain = TriangleTerrain::new(v, t).unwrap();
    let c = at + Vec3::new(0.3, 10.5, 0.2);
    let hit = terrain
        .sweep_box(&BoxSweep::vertical(
            c,
            Vec3::new(0.06, 0.05, 0.13),
            0.7,
            1.0,
        ))
        .unwrap()
        .unwrap();
    assert!(
        (hit.time_of_impact - 0.45).abs() < 1e-4,
        "{}",
        hit.time_of_impact
    );
    let general = BoxSweep {
        rotation: Quat::from_rotation_x(0.3),
        ..BoxSweep::vertical(c, Vec3::new(0.06, 0.05, 0.13), 0.7, 1.0)
    };
    let g = terrain.sweep_box(&general).unwrap().unwrap();
    let want = 0.5 - (0.05 * 0.3f32.cos() + 0.13 * 0.3f32.sin());
    assert!(
        (g.time_of_impact - want).abs() < 1e-4,
        "{} vs {want}",
        g.time_of_impact
    );
    let ray = terrain
        .cast_ray(&Ray::new(c, Vec3::NEG_Y, 2.0))
        .unwrap()
        .unwrap();
    assert!((ray.distance - 0.5).abs() < 1e-4);
}

#[test]
fn degenerate_triangles_are_skipped_and_counted() {
    let (mut v, mut t) = flat(0.0, 1.0, Vec3::ZERO);
    v.push(Vec3::new(0.5, 0.0, 0.5));
    t.push([0, 0, 1]);
    t.push([0, 2, 4]); // collinear: 0, 2 and 4 lie on the diagonal
    let terrain = TriangleTerrain::new(v, t).unwrap();
    assert_eq!(terrain.skipped_degenerate(), 2);
    assert_eq!(terrain.triangles().len(), 2);
}

#[test]
fn triangles_past_max_coordinate_are_skipped_and_counted() {
    use predict_core::MAX_COORDINATE;
    let (mut v, mut t) = flat(0.0, 1.0, Vec3::ZERO);
    // A flat triangle high above (its area finite, one corner out of range) and one that
    // reaches exactly to the limit.
    let base = v.len() as u32;
    v.extend([
        Vec3::new(0.0, 2.0 * MAX_COORDINATE, 0.0),
        Vec3::new(1.0, 2.0 * MAX_COORDINATE, 0.0),
        Vec3::new(0.0, 2.0 * MAX_COORDINATE, 1.0),
        Vec3::new(MAX_COORDINATE, 0.0, 0.0),
    ]);
    t.push([base, base + 2, base + 1]);
    t.push([0, base + 3, 1]);
    let terrain = TriangleTerrain::new(v, t).unwrap();
    assert_eq!(terrain.skipped_degenerate(), 1);
    assert_eq!(terrain.triangles().len(), 3);
}

#[test]
fn bad_input_and_queries_are_refused() {
    let (mut v, t) = flat(0.0, 1.0, Vec3::ZERO);
    assert_eq!(
        TriangleTerrain::new(v.clone(), vec![[0, 1, 9]]).unwrap_err(),
        TerrainError::IndexOutOfRange { triangle: 0 }
    );
    v[2].y = f32::INFINITY;
    assert_eq!(
        TriangleTerrain::new(v, t.clone()).unwrap_err(),
        TerrainError::NonFiniteVertex { index: 2 }
    );
    let (v, t) = flat(0.0, 1.0, Vec3::ZERO);
    let terrain = TriangleTerrain::new(v, t).unwrap();
    let s = BoxSweep::vertical(Vec3::new(0.0, f32::NAN, 0.0), Vec3::splat(0.1), 0.0, 1.0);
    assert_eq!(
        terrain.sweep_box(&s).unwrap_err(),
        TerrainError::NonFiniteQuery("center")
    );
    let s = BoxSweep {
        direction: Vec3::ZERO,
        ..BoxSweep::vertical(Vec3::ZERO, Vec3::splat(0.1), 0.0, 1.0)
    };
    assert_eq!(
        terrain.sweep_box(&s).unwrap_err(),
        TerrainError::ZeroDirection
    );
    let s = BoxSweep::vertical(Vec3::ZERO, Vec3::new(0.1, -0.1, 0.1), 0.0, 1.0);
    assert_eq!(
        terrain.sweep_box(&s).unwrap_err(),
        TerrainError::NegativeQuery("half_extents")
    );
    let q = ProfileQuery {
        start: Vec3::ZERO,
        end: Vec3::X,
        count: 5,
        half_extents: Vec3::splat(0.1),
        yaw: 0.0,
        max_distance: 1.0,
        max_distance_last: 1.0,
    };
    let mut out = [None; 4];
    assert_eq!(
        terrain.profile(&q, &mut out).unwrap_err(),
        TerrainError::TooManySamples {
            count: 5,
            capacity: 4
        }
    );
    // Either reach is named when bad.
    let mut out = [None; 5];
    for (q, e) in [
        (
            ProfileQuery {
                max_distance_last: f32::NAN,
                ..q
            },
            TerrainError::NonFiniteQuery("max_distance_last"),
        ),
        (
            ProfileQuery {
                max_distance_last: -0.5,
                ..q
            },
            TerrainError::NegativeQuery("max_distance_last"),
        ),
        (
            ProfileQuery {
                max_distance: f32::INFINITY,
                ..q
            },
            TerrainError::NonFiniteQuery("max_distance"),
        ),
    ] {
        assert_eq!(terrain.profile(&q, &mut out).unwrap_err(), e);
        assert_eq!(
            terrain.to_brute_force().profile(&q, &mut out).unwrap_err(),
            e
        );
    }
    // Ray batches: a bad origin or distance is named, and a batch must fit its limit and `out`,
    // from the BVH and from the trait's default alike.
    let brute = terrain.to_brute_force();
    let terrains: [&dyn Terrain; 2] = [&terrain, &brute];
    for t in terrains {
        let mut hits = [None; 20];
        let nan = [Vec3::ZERO, Vec3::new(0.0, f32::NAN, 0.0)];
        assert_eq!(
            t.cast_rays_down(&nan, 1.0, &mut hits).unwrap_err(),
            TerrainError::NonFiniteQuery("origin")
        );
        assert_eq!(
            t.cast_rays_down(&[Vec3::ZERO], -1.0, &mut hits)
                .unwrap_err(),
            TerrainError::NegativeQuery("max_distance")
        );
        assert_eq!(
            t.cast_rays_down(&[Vec3::ZERO; 17], 1.0, &mut hits)
                .unwrap_err(),
            TerrainError::TooManySamples {
                count: 17,
                capacity: MAX_RAY_BATCH
            }
        );
        assert_eq!(
            t.cast_rays_down(&[Vec3::ZERO; 3], 1.0, &mut hits[..2])
                .unwrap_err(),
            TerrainError::TooManySamples {
                count: 3,
                capacity: 2
            }
        );
    }
}

/// `n` × `n` square cells of `size` metres at height `y` from the origin, two triangles each.
fn level_grid(n: usize, size: f32, y: f32) -> TriangleTerrain {
    let mut vertices = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            vertices.push(Vec3::new(i as f32 * size, y, j as f32 * size));
        }
    }
    let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..n {
            triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            triangles.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    TriangleTerrain::new(vertices, triangles).unwrap()
}

/// On level ground every triangle under a box or on a ray's vertex lies at the same height:
/// the BVH's traversals meet them in their own order, yet every query keeps the hit the brute
/// force keeps (of equal times, the lowest triangle index), whole.
#[test]
fn ties_on_level_ground_resolve_as_the_brute_force_does() {
    let n = 24;
    let bvh = level_grid(n, 0.1, 0.25);
    let brute = bvh.to_brute_force();
    for k in 0..400 {
        let (u, w) = (
            (k * 37 % 200) as f32 / 100.0 + 0.2,
            (k * 53 % 200) as f32 / 100.0 + 0.2,
        );
        let yaw = k as f32 * 0.7;
        let vertical =
            BoxSweep::vertical(Vec3::new(u, 0.6, w), Vec3::new(0.06, 0.05, 0.13), yaw, 1.0);
        let tilted = BoxSweep {
            rotation: Quat::from_rotation_x(0.05 * (k % 5) as f32) * vertical.rotation,
            direction: Vec3::new(0.1 * ((k % 3) as f32 - 1.0), -1.0, 0.0).normalize(),
            ..vertical
        };
        for s in [vertical, tilted] {
            let hit = bvh.sweep_box(&s).unwrap();
            assert_eq!(hit, brute.sweep_box(&s).unwrap(), "{s:?}");
            assert!(hit.is_some());
        }
        // A ray down a grid vertex: up to six triangles meet there.
        let at = Vec3::new((k % n) as f32 * 0.1, 0.6, (k * 7 % n) as f32 * 0.1);
        let ray = Ray::new(at, Vec3::NEG_Y, 1.0);
        let hit = bvh.cast_ray(&ray).unwrap();
        assert_eq!(hit, brute.cast_ray(&ray).unwrap(), "{ray:?}");
        let mut batch = [None; 1];
        bvh.cast_rays_down(&[at], 1.0, &mut batch).unwrap();
        assert_eq!(batch[0], hit);
        // A profile over level ground: every box's hit ties across many triangles, and each box
        // keeps the lowest index of them (the profile's pair tests settle ties lane by lane).
        // Within the grid's 2.4 m, boxes and all.
        let count = 4 + k % 13;
        let (u, w) = (
            (k * 37 % 140) as f32 / 100.0 + 0.5,
            (k * 53 % 140) as f32 / 100.0 + 0.5,
        );
        let query = ProfileQuery {
            start: Vec3::new(u, 0.6, w),
            end: Vec3::new(u + 0.3 * yaw.cos(), 0.6, w + 0.3 * yaw.sin()),
            count,
            half_extents: Vec3::new(0.06, 0.05, 0.13),
            yaw,
            max_distance: 1.0,
            max_distance_last: 1.0 - 0.5 * (k % 2) as f32,
        };
        let (mut got, mut want) = ([None; 16], [None; 16]);
        bvh.profile_times(&query, &mut got).unwrap();
        brute.profile_times(&query, &mut want).unwrap();
        assert_eq!(got, want, "{query:?}");
        assert!(got[..count].iter().all(Option::is_some));
        // The full hits name the same triangles at the same times (their contact points are
        // worked out in different frames, so equal to rounding only).
        let (mut full, mut full_brute) = ([None; 16], [None; 16]);
        bvh.profile(&query, &mut full).unwrap();
        brute.profile(&query, &mut full_brute).unwrap();
        for ((a, b), t) in full.iter().zip(&full_brute).zip(&got) {
            let key = |h: &Option<SweepHit>| h.map(|h| (h.triangle, h.time_of_impact));
            assert_eq!(key(a), key(b), "{query:?}");
            assert_eq!(
                key(a),
                t.map(|t| (t.triangle, t.time_of_impact)),
                "{query:?}"
            );
        }
    }
}

/// A box that more triangles meet than a patch holds is not gathered, and the patch covers
/// nothing; one within the limit is, whole.
#[test]
fn a_patch_holds_what_it_can_or_nothing() {
    let terrain = level_grid(20, 0.05, 0.0);
    let mut patch = TrianglePatch::new();
    assert!(!terrain.gather(Vec3::splat(-1.0), Vec3::splat(2.0), &mut patch));
    assert!(patch.is_empty());
    let sweep = BoxSweep::vertical(Vec3::new(0.5, 0.2, 0.5), Vec3::splat(0.02), 0.0, 0.5);
    assert!(patch.sweep_box(&sweep).is_none());
    // A 0.12 m square at the centre: 4 × 4 cells and their neighbours' bounds.
    assert!(terrain.gather(
        Vec3::new(0.44, -0.5, 0.44),
        Vec3::new(0.56, 0.5, 0.56),
        &mut patch
    ));
    assert!(
        patch.len() > 8 && patch.len() <= PATCH_TRIANGLES,
        "{}",
        patch.len()
    );
    assert_eq!(
        patch.sweep_box(&sweep).unwrap().unwrap(),
        terrain.sweep_box(&sweep).unwrap()
    );
}
