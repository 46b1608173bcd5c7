//! What each fuzz target runs (`fuzz/fuzz_targets/*.rs`, libFuzzer through cargo-fuzz), as
//! plain functions of the input bytes, so that the stable test `tests/tests/fuzz_replay.rs` can
//! feed them every committed corpus and regression input without nightly Rust.
//!
//! Each takes whatever bytes it is given and must neither panic nor hang; what it reads must be
//! either refused with an error or valid, and every number the solver hands back finite.

use std::path::Path;
use std::sync::OnceLock;

use arbitrary::{Arbitrary, Unstructured};
use predict_core::clip::{CLIP_SCHEMA_VERSION, Clip, Direction, FootCurves, Gait, RootMotion};
use predict_core::config::PredictConfig;
use predict_core::curve::{Key, Vec3Curve};
use predict_core::glam::{Quat, Vec3};
use predict_core::phase::{FootSwing, PhaseCurves, PhasePlacement};
use predict_core::predict::{
    ClipTimes, CrowdUpdate, FootIk, FrameInput, FrameOutput, LegPose, RootPrediction,
    TrajectoryPoint,
};
use predict_core::terrain::{BoxSweep, Ray, Terrain, TriangleTerrain};

/// The fuzz targets, by name: each a directory of `fuzz/corpus/` and `fuzz/regressions/`.
pub const TARGETS: [&str; 7] = [
    "gltf_terrain",
    "gltf_animation",
    "bvh",
    "clip_json",
    "clip_binary",
    "mapping",
    "solver",
];

/// Runs target `name` on `data` (`allocations` counts this thread's heap allocations, for the
/// solver's allocation-free frames; pass a function returning 0 where nothing counts them).
///
/// # Panics
/// On a property broken (that is the point), or an unknown target name.
pub fn run(name: &str, data: &[u8], allocations: fn() -> u64) {
    match name {
        "gltf_terrain" => gltf_terrain(data),
        "gltf_animation" => gltf_animation(data),
        "bvh" => bvh(data),
        "clip_json" => clip_json(data),
        "clip_binary" => clip_binary(data),
        "mapping" => mapping(data),
        "solver" => solver(data, allocations),
        other => panic!("no fuzz target `{other}`"),
    }
}

/// A glTF terrain from bytes: refused, or a terrain whose queries answer finitely.
pub fn gltf_terrain(data: &[u8]) {
    let path = Path::new("fuzz.glb");
    match predict_core::terrain::load_gltf_terrain_from_slice(data, path) {
        Ok(terrain) => {
            if let Some((lo, hi)) = terrain.bounds() {
                let centre = (lo + hi) * 0.5;
                let top = Vec3::new(centre.x, hi.y + 1.0, centre.z);
                let reach = (hi.y - lo.y + 2.0).min(1.0e6);
                if let Ok(Some(hit)) = terrain.cast_ray(&Ray::new(top, Vec3::NEG_Y, reach)) {
                    assert!(hit.point.is_finite() && hit.normal.is_finite());
                }
                let sweep = BoxSweep::vertical(top, Vec3::new(0.05, 0.05, 0.13), 0.3, reach);
                if let Ok(Some(hit)) = terrain.sweep_box(&sweep) {
                    assert!(hit.time_of_impact.is_finite());
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// glTF animations baked from bytes: refused, or clips that validate and survive the binary
/// format.
pub fn gltf_animation(data: &[u8]) {
    let options = curve_bake::BakeOptions {
        sample_rate: 30.0,
        ..curve_bake::BakeOptions::default()
    };
    match curve_bake::bake_gltf_slice(data, Path::new("fuzz.glb"), &options) {
        Ok(all) => {
            for (_, result) in all {
                match result {
                    Ok(baked) => round_trips(&baked.clip),
                    Err(e) => assert!(!e.to_string().is_empty()),
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A BVH take baked from bytes: refused, or a clip that validates and survives the binary
/// format.
pub fn bvh(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match curve_bake::bake_bvh_text(
        text,
        Path::new("fuzz.bvh"),
        &curve_bake::BakeOptions::default(),
    ) {
        Ok(baked) => round_trips(&baked.clip),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A clip read from JSON: refused, or valid and the same after writing and reading again.
pub fn clip_json(data: &[u8]) {
    if let Ok(clip) = serde_json::from_slice::<Clip>(data) {
        round_trips(&clip);
        let text = serde_json::to_vec(&clip).expect("a clip serialises");
        assert_eq!(
            serde_json::from_slice::<Clip>(&text).expect("and reads back"),
            clip
        );
        walk_clip(&clip);
    }
}

/// A clip read from the binary format: refused with a message, or valid.
pub fn clip_binary(data: &[u8]) {
    match Clip::from_binary(data) {
        Ok(clip) => {
            round_trips(&clip);
            walk_clip(&clip);
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// The JSON inputs of `curve-bake`: a `--bones` mapping (applied to a biped's joint names),
/// a `--phases` file (each placement placed in a clip), and a character file that `bind` merges
/// a record into (in a temporary folder of its own).
pub fn mapping(data: &[u8]) {
    const JOINTS: [&str; 9] = [
        "Hips",
        "UpperLegL",
        "LowerLegL",
        "FootL",
        "ToeL",
        "UpperLegR",
        "LowerLegR",
        "FootR",
        "ToeR",
    ];
    if let Ok(m) = serde_json::from_slice::<curve_bake::MappingFile>(data) {
        let _ = curve_bake::BoneMap::from_mapping(&m, &JOINTS, Path::new("fuzz.json"));
    }
    if let Ok(phases) =
        serde_json::from_slice::<std::collections::BTreeMap<String, PhasePlacement>>(data)
    {
        for placement in phases.values() {
            if let Ok(p) = placement.place(1.1, &[]) {
                assert!((p.length() - 1.1).abs() < 1e-6);
            }
        }
    }
    bind_into(data);
}

/// `curve-bake bind` merging a walk record into `existing` (the character file as it was):
/// refused with the file left as it was, or a JSON object holding the record.
fn bind_into(existing: &[u8]) {
    use std::sync::atomic::{AtomicU64, Ordering};
    static RUN: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!(
        "predict-fuzz-bind-{}-{}",
        std::process::id(),
        RUN.fetch_add(1, Ordering::Relaxed)
    ));
    let curves = dir.join("Curves");
    for d in Direction::ALL {
        std::fs::create_dir_all(curves.join(format!("Walk_{}", d.suffix()))).unwrap();
    }
    std::fs::write(dir.join("map.json"), br#"{"Hero": "hero.json"}"#).unwrap();
    let character = dir.join("hero.json");
    std::fs::write(&character, existing).unwrap();
    let result = curve_bake::layout::bind(&curve_bake::layout::BindRequest {
        map: dir.join("map.json"),
        character: "Hero".into(),
        state: "normal".into(),
        gait: "walk".into(),
        curves,
    });
    let after = std::fs::read(&character).unwrap();
    match result {
        Ok(_) => {
            let doc: serde_json::Value = serde_json::from_slice(&after).expect("JSON written");
            assert!(doc["states"]["normal"]["walk"]["F"].is_string());
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            assert_eq!(after, existing, "a refused bind changed the character file");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A valid clip validates, and reads back from the binary format as it was.
fn round_trips(clip: &Clip) {
    clip.validate().expect("a clip read is valid");
    let bytes = clip.to_binary();
    assert_eq!(
        &Clip::from_binary(&bytes).expect("its bytes read back"),
        clip
    );
}

/// A few frames of a solver on a read clip, over flat ground: every output finite.
fn walk_clip(clip: &Clip) {
    let n = clip.foot_count();
    let Ok(mut ik) = FootIk::new(n) else {
        return;
    };
    let terrain = flat();
    let legs: Vec<LegPose> = (0..n)
        .map(|f| LegPose {
            ankle: clip.ankle_root_space(f, 0.0),
            toe: clip.toe_root_space(f, 0.0),
        })
        .collect();
    for k in 0..8 {
        let t = k as f32 * 0.05;
        let input = FrameInput {
            dt: 0.05,
            root_position: Vec3::Z * t,
            root_rotation: Quat::IDENTITY,
            root_velocity: Vec3::Z,
            yaw_rate: 0.0,
            clips: &[clip],
            weights: &[1.0],
            times: ClipTimes::PerClip(&[t]),
            legs: &legs,
            run_weight: 0.0,
            moving: true,
            root_prediction: RootPrediction::RootMotion,
        };
        if let Ok(out) = ik.update(&input, terrain, &PredictConfig::default()) {
            finite(out);
        }
    }
}

fn flat() -> &'static TriangleTerrain {
    static FLAT: OnceLock<TriangleTerrain> = OnceLock::new();
    FLAT.get_or_init(|| {
        let v = vec![
            Vec3::new(-50.0, 0.0, -50.0),
            Vec3::new(-50.0, 0.0, 50.0),
            Vec3::new(50.0, 0.0, 50.0),
            Vec3::new(50.0, 0.0, -50.0),
        ];
        TriangleTerrain::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
    })
}

/// Every number of an output is finite.
fn finite(out: &FrameOutput) {
    for t in [&out.targets, &out.predictive, &out.reactive] {
        assert!(t.pelvis_offset.is_finite(), "pelvis {:?}", t.pelvis_offset);
        for f in t.feet() {
            assert!(
                f.ankle_world.is_finite() && f.offset_world.is_finite() && f.tilt.is_finite(),
                "{f:?}"
            );
        }
    }
    assert!(out.pelvis_alpha.is_finite());
    assert!(out.predict_alpha.iter().all(|a| a.is_finite()));
    assert!(out.swing_progress.iter().all(|a| a.is_finite()));
}

/// A float a fuzzer would try: ordinary, tiny, huge, zero, negative, or not finite.
fn float(u: &mut Unstructured<'_>, ordinary: f32) -> arbitrary::Result<f32> {
    Ok(match u.int_in_range(0..=9)? {
        0 => 0.0,
        1 => -ordinary,
        2 => 1e-9,
        3 => 1e6,
        4 => 1e30,
        5 => f32::NAN,
        6 => f32::INFINITY,
        7 => f32::arbitrary(u)?,
        _ => ordinary * (1.0 + f32::from(u.int_in_range(0u8..=100)?) / 50.0),
    })
}

fn vec3(u: &mut Unstructured<'_>, ordinary: Vec3) -> arbitrary::Result<Vec3> {
    Ok(Vec3::new(
        float(u, ordinary.x)?,
        float(u, ordinary.y)?,
        float(u, ordinary.z)?,
    ))
}

/// The clips the solver fuzz target picks from: the generated walk and run, a clip whose
/// curves have one key, and one a ten-thousandth of a second long.
fn clips() -> &'static [Clip] {
    static CLIPS: OnceLock<Vec<Clip>> = OnceLock::new();
    CLIPS.get_or_init(|| {
        let c = predict_eval::sim::Character::generated();
        let still = |length: f32, swing: f32| {
            let foot = |x: f32| FootCurves {
                ankle_root_space: Vec3Curve::new(vec![Key::linear(0.0, Vec3::new(x, 0.1, 0.0))])
                    .unwrap(),
                toe_root_space: Vec3Curve::new(vec![Key::linear(0.0, Vec3::new(x, 0.0, 0.15))])
                    .unwrap(),
            };
            Clip {
                schema_version: CLIP_SCHEMA_VERSION,
                name: "still".into(),
                gait: Gait::Walk,
                direction: Direction::F,
                phases: PhaseCurves::biped(
                    length,
                    FootSwing::new(0.0, swing),
                    FootSwing::new(length * 0.5, swing),
                )
                .unwrap(),
                feet: vec![foot(0.1), foot(-0.1)],
                sync_markers: Vec::new(),
                root_velocity: Vec3::Z,
                root_motion: RootMotion::constant(Vec3::Z, length, 0.9),
            }
        };
        vec![
            c.walk.clone(),
            c.run.clone(),
            still(1.0, 0.4),
            still(1e-4, 4e-5),
        ]
    })
}

/// An arbitrary sequence of frames through `FootIk::update` and `CrowdUpdate` over an arbitrary
/// terrain: every update an error or finite, none allocating once the first has run.
pub fn solver(data: &[u8], allocations: fn() -> u64) {
    let mut u = Unstructured::new(data);
    let _ = solve_frames(&mut u, allocations);
}

fn solve_frames(u: &mut Unstructured<'_>, allocations: fn() -> u64) -> arbitrary::Result<()> {
    // A terrain of up to 24 triangles with any corners (degenerate, huge, non-finite), or flat
    // ground when they are refused.
    let count = u.int_in_range(0..=24)?;
    let mut vertices = Vec::with_capacity(count * 3);
    for _ in 0..count * 3 {
        let base = Vec3::new(
            f32::from(u.int_in_range(0u8..=40)?) * 0.25 - 5.0,
            f32::from(u.int_in_range(0u8..=8)?) * 0.05,
            f32::from(u.int_in_range(0u8..=40)?) * 0.25 - 5.0,
        );
        vertices.push(if u.ratio(1, 8)? { vec3(u, base)? } else { base });
    }
    let triangles: Vec<[u32; 3]> = (0..count as u32)
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    let own = TriangleTerrain::new(vertices, triangles).ok();
    let terrain: &TriangleTerrain = own.as_ref().unwrap_or_else(|| flat());

    let all = clips();
    let pick = u.int_in_range(0..=all.len() - 1)?;
    let two = u.ratio(1, 3)?;
    let chosen: Vec<&Clip> = if two {
        vec![&all[0], &all[1]]
    } else {
        vec![&all[pick]]
    };
    let config = if u.ratio(1, 6)? {
        PredictConfig {
            vertical_trace_height: float(u, 0.7)?,
            foot_height_modify: float(u, 0.1)?,
            ..PredictConfig::default()
        }
    } else {
        PredictConfig::default()
    };
    let mut ik = FootIk::new(2).expect("a biped");
    let mut crowd = vec![FootIk::new(2).expect("a biped"); 3];
    let mut frame = CrowdUpdate::new();
    let mut points = [TrajectoryPoint::default(); 8];
    let frames = u.int_in_range(1..=48)?;
    let mut time = 0.0f32;
    let mut root = Vec3::ZERO;
    for k in 0..frames {
        let dt = if u.ratio(1, 5)? {
            float(u, 1.0 / 60.0)?
        } else {
            1.0 / 60.0
        };
        time += if dt.is_finite() {
            dt.clamp(0.0, 10.0)
        } else {
            0.0
        };
        root = if u.ratio(1, 10)? {
            vec3(u, Vec3::new(1.0e6, 0.0, -1.0e6))?
        } else {
            Vec3::new(root.x, 0.0, 1.4 * time)
        };
        let rotation = if u.ratio(1, 10)? {
            Quat::from_xyzw(
                float(u, 0.0)?,
                float(u, 0.1)?,
                float(u, 0.0)?,
                float(u, 1.0)?,
            )
        } else {
            Quat::from_rotation_y(f32::from(u.int_in_range(0u8..=63)?) * 0.1)
        };
        let weights: Vec<f32> = chosen
            .iter()
            .map(|_| {
                if u.ratio(1, 6).unwrap_or(false) {
                    float(u, 0.5).unwrap_or(0.5)
                } else {
                    1.0 / chosen.len() as f32
                }
            })
            .collect();
        let times: Vec<f32> = chosen
            .iter()
            .map(|c| {
                if u.ratio(1, 8).unwrap_or(false) {
                    float(u, c.length() * 3.0).unwrap_or(0.0)
                } else {
                    time % c.length()
                }
            })
            .collect();
        let legs: Vec<LegPose> = (0..2)
            .map(|f| {
                let t = times[0];
                let (ankle, toe) = (
                    chosen[0].ankle_root_space(f, t),
                    chosen[0].toe_root_space(f, t),
                );
                if u.ratio(1, 12).unwrap_or(false) {
                    LegPose {
                        ankle: vec3(u, ankle).unwrap_or(ankle),
                        toe: vec3(u, toe).unwrap_or(toe),
                    }
                } else {
                    LegPose { ankle, toe }
                }
            })
            .collect();
        let blended = [float(u, 0.3)?, float(u, 0.1)?];
        // Own speeds (0, negative, huge, NaN among them), now and then one too few or many.
        let speeds = [float(u, 1.0)?, float(u, 1.3)?, 1.0];
        let speed_count = if u.ratio(1, 10)? {
            u.int_in_range(0..=3)?
        } else {
            chosen.len()
        };
        let times_given = if u.ratio(1, 6)? {
            ClipTimes::Blended {
                current_anim_time: float(u, 0.4)?,
                up_to_down: &blended,
            }
        } else if u.ratio(1, 4)? {
            ClipTimes::Unsynced {
                times: &times,
                speeds: &speeds[..speed_count],
            }
        } else {
            ClipTimes::PerClip(&times)
        };
        let used = u.int_in_range(0..=points.len())?;
        for (i, p) in points.iter_mut().enumerate().take(used) {
            let at = (i + 1) as f32 * 0.1;
            *p = TrajectoryPoint {
                time: if u.ratio(1, 8)? { float(u, at)? } else { at },
                position: root + Vec3::Z * (1.4 * at),
                yaw: if u.ratio(1, 8)? { float(u, 0.0)? } else { 0.0 },
            };
        }
        let root_prediction = match u.int_in_range(0..=2)? {
            0 => RootPrediction::Velocity,
            1 => RootPrediction::RootMotion,
            _ => RootPrediction::Trajectory(&points[..used]),
        };
        let input = FrameInput {
            dt,
            root_position: root,
            root_rotation: rotation,
            root_velocity: if u.ratio(1, 8)? {
                vec3(u, Vec3::Z * 1.4)?
            } else {
                Vec3::Z * 1.4
            },
            yaw_rate: if u.ratio(1, 8)? { float(u, 0.5)? } else { 0.0 },
            clips: &chosen,
            weights: &weights,
            times: times_given,
            legs: &legs,
            run_weight: if u.ratio(1, 8)? { float(u, 0.5)? } else { 0.0 },
            moving: u.ratio(7, 8)?,
            root_prediction,
        };
        let before = allocations();
        let result = ik.update(&input, terrain, &config).copied();
        let made = allocations() - before;
        if let Ok(out) = &result {
            finite(out);
        }
        // The solver's own allocation is its debug record, made by `new`; no frame allocates.
        assert_eq!(made, 0, "frame {k} allocated {made} times");
        // The same frame for a small crowd: the same updates, so the same outputs, and from
        // its second frame on no allocation either.
        let before = allocations();
        let crowd_result = frame.update(&mut crowd, |_| input, terrain, &config);
        let made = allocations() - before;
        if k > 0 {
            assert_eq!(made, 0, "crowd frame {k} allocated {made} times");
        }
        match (&result, crowd_result) {
            (Ok(out), Ok(())) => {
                for s in &crowd {
                    assert_eq!(s.output(), out, "frame {k}: a crowd's update differs");
                }
            }
            (Err(_), Err(_)) => {}
            (a, b) => panic!("frame {k}: update {a:?} but the crowd's {b:?}"),
        }
    }
    Ok(())
}

/// The seeds of every target, as `(target, file name, bytes)`, all generated: the project's own
/// scenes and character, clips baked from them, a small synthetic BVH walk, example JSON, and
/// pseudo-random bytes. `fuzz/corpus/<target>/seed-*` hold exactly these
/// (`tests/tests/fuzz_replay.rs` checks, and writes them with `FUZZ_SEEDS_WRITE=1`).
#[must_use]
pub fn seeds() -> Vec<(&'static str, String, Vec<u8>)> {
    let mut out = Vec::new();
    for scene in predict_eval::scenes::all() {
        if [
            "flat",
            "stairs_up_15cm",
            "box_10cm_at_300cm",
            "slope_up_20deg",
        ]
        .contains(&scene.name.as_str())
        {
            out.push((
                "gltf_terrain",
                format!("seed-{}.glb", scene.name),
                predict_eval::export::scene_glb(&scene),
            ));
        }
    }
    let rig = predict_eval::gait::Rig::default();
    let walk =
        predict_eval::gait::make_clip(&rig, &predict_eval::gait::GaitParams::WALK, Direction::F);
    out.push((
        "gltf_animation",
        "seed-walk.glb".into(),
        predict_eval::character_glb::character_glb_with(&rig, core::slice::from_ref(&walk)),
    ));
    out.push((
        "bvh",
        "seed-walk.bvh".into(),
        synthetic_bvh(24).into_bytes(),
    ));
    out.push((
        "bvh",
        "seed-short.bvh".into(),
        synthetic_bvh(3).into_bytes(),
    ));
    let json = serde_json::to_vec(&walk).expect("a clip serialises");
    out.push(("clip_json", "seed-walk.json".into(), json.clone()));
    out.push((
        "clip_json",
        "seed-walk-cut.json".into(),
        json[..json.len() / 3].to_vec(),
    ));
    let c = &clips()[2];
    out.push((
        "clip_json",
        "seed-still.json".into(),
        serde_json::to_vec_pretty(c).expect("a clip serialises"),
    ));
    let bin = walk.to_binary();
    out.push(("clip_binary", "seed-walk.bin".into(), bin.clone()));
    out.push((
        "clip_binary",
        "seed-walk-cut.bin".into(),
        bin[..bin.len() / 2].to_vec(),
    ));
    out.push(("clip_binary", "seed-still.bin".into(), c.to_binary()));
    for (name, text) in [
        (
            "seed-bones.json",
            r#"{"pelvis": "Hips", "feet": [{"hip": "UpperLegL", "knee": "LowerLegL", "ankle": "FootL", "toe": "ToeL"}, {"hip": "UpperLegR", "knee": "LowerLegR", "ankle": "FootR", "toe": null}]}"#,
        ),
        (
            "seed-phases.json",
            r#"{"Walk_F": {"swing_fraction": 0.5, "lift": {"fractions": [0.0, 0.5]}}, "*": {"swing_fraction": 0.4, "lift": {"fractions": [0.1, 0.6]}}}"#,
        ),
        (
            "seed-character.json",
            r#"{"name": "Hero", "states": {"normal": {"run": {"F": "Run_F"}}, "relax_rifle": {}}}"#,
        ),
    ] {
        out.push(("mapping", name.into(), text.as_bytes().to_vec()));
    }
    // Pseudo-random bytes (xorshift, fixed seeds).
    for (i, len) in [64usize, 256, 1024, 4096].into_iter().enumerate() {
        let mut x = 0x9E37_79B9_7F4A_7C15u64 ^ (i as u64 + 1);
        let bytes = (0..len)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 24) as u8
            })
            .collect();
        out.push(("solver", format!("seed-random-{len}"), bytes));
    }
    out
}

/// A BVH walk of `frames` frames at 30 fps: hips and two legs, each leg swinging.
fn synthetic_bvh(frames: usize) -> String {
    let mut s = String::from(
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    for (side, x) in [("Left", 10.0), ("Right", -10.0)] {
        s.push_str(&format!(
            "  JOINT {side}UpLeg\n  {{\n    OFFSET {x} -5 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT {side}Leg\n    {{\n      OFFSET 0 -40 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n      JOINT {side}Foot\n      {{\n        OFFSET 0 -40 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n        JOINT {side}ToeBase\n        {{\n          OFFSET 0 -8 12\n          CHANNELS 3 Zrotation Xrotation Yrotation\n          End Site\n          {{\n            OFFSET 0 0 5\n          }}\n        }}\n      }}\n    }}\n  }}\n"
        ));
    }
    s.push_str(&format!(
        "}}\nMOTION\nFrames: {frames}\nFrame Time: 0.0333333\n"
    ));
    for f in 0..frames {
        let t = f as f32 / 30.0;
        let phase = t * core::f32::consts::TAU;
        let swing = 25.0 * phase.sin();
        let mut row = vec![0.0, 90.0, 120.0 * t, 0.0, 0.0, 0.0];
        for sign in [1.0, -1.0] {
            row.extend([0.0, sign * swing, 0.0]);
            row.extend([0.0, (20.0 * (phase + sign).sin()).max(0.0), 0.0]);
            row.extend([0.0, 0.0, 0.0]);
            row.extend([0.0, 0.0, 0.0]);
        }
        let line: Vec<String> = row.iter().map(|v| format!("{v:.3}")).collect();
        s.push_str(&line.join(" "));
        s.push('\n');
    }
    s
}

/// Damaged copies of `data`, made at test time (nothing of it is written anywhere): `cuts`
/// prefixes spread over its length, then `flips` copies with one to four bytes overwritten
/// (xorshift from `seed`; half of the overwrites fall in the first 4 KiB, where a glTF's JSON
/// chunk or a BVH's hierarchy sits).
#[must_use]
pub fn damaged_copies(data: &[u8], cuts: usize, flips: usize, seed: u64) -> Vec<Vec<u8>> {
    let mut out = Vec::with_capacity(cuts + flips);
    if data.is_empty() {
        return out;
    }
    for i in 0..cuts {
        out.push(data[..data.len() * i / cuts.max(1)].to_vec());
    }
    let mut x = seed | 1;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for _ in 0..flips {
        let mut copy = data.to_vec();
        let n = 1 + (next() % 4) as usize;
        for _ in 0..n {
            let r = next();
            let span = if r & 1 == 0 {
                copy.len().min(4096)
            } else {
                copy.len()
            };
            let at = ((r >> 8) % span as u64) as usize;
            copy[at] = (r >> 40) as u8;
        }
        out.push(copy);
    }
    out
}
