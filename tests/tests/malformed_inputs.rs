//! Bad input, class by class and loader by loader: each is refused with an error that names the
//! file and what in it is wrong (the accessor, mesh, node, animation, line, byte or field). Run
//! with `--nocapture` to print the table of messages that `docs/malformed-inputs.md` shows.

use std::path::{Path, PathBuf};

use predict_core::clip::Clip;
use predict_eval::export::glb;

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("malformed-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir().join(name.replace('/', "-"));
    std::fs::write(&p, bytes).unwrap();
    p
}

/// One triangle's glTF: JSON and its binary chunk (three positions).
fn triangle(json_edit: impl Fn(&mut serde_json::Value)) -> Vec<u8> {
    let mut bin = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]] {
        for c in v {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let mut json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"name": "ground", "primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0.0, 0.0, 0.0], "max": [1.0, 0.0, 1.0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "buffers": [{"byteLength": 36}]
    });
    json_edit(&mut json);
    glb(serde_json::to_vec(&json).unwrap(), bin)
}

/// The message, after checking it names the file and says `what`.
fn refused(message: String, file: &Path, what: &str) -> String {
    let name = file.file_name().unwrap().to_string_lossy().to_string();
    assert!(
        message.contains(&name),
        "the message names no file: {message}"
    );
    assert!(
        message.to_lowercase().contains(&what.to_lowercase()),
        "`{message}` does not say `{what}`"
    );
    message
}

fn row(loader: &str, class: &str, message: &str) {
    println!("| {loader} | {class} | {} |", message.replace('|', "\\|"));
}

#[test]
fn gltf_terrain_refusals_name_the_file_and_the_part() {
    let load = |name: &str, bytes: &[u8]| {
        let path = write(name, bytes);
        let e = predict_core::terrain::load_gltf_terrain(&path).unwrap_err();
        (e.to_string(), path)
    };
    let good = triangle(|_| {});
    assert!(predict_core::terrain::load_gltf_terrain(&write("good.glb", &good)).is_ok());
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated",
            good[..good.len() - 20].to_vec(),
            "truncated.glb",
        ),
        (
            "wrong magic",
            [b"glTX".as_slice(), &good[4..]].concat(),
            "wrong magic.glb",
        ),
        (
            "out-of-range accessor",
            triangle(|j| j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7.into()),
            "accessor",
        ),
        (
            "sparse accessor overflow",
            triangle(|j| {
                j["accessors"][0]["sparse"] = serde_json::json!({"count": 99,
                    "indices": {"bufferView": 0, "componentType": 5125},
                    "values": {"bufferView": 0}});
            }),
            "",
        ),
        (
            "cyclic node hierarchy",
            triangle(|j| {
                j["nodes"] = serde_json::json!([{"mesh": 0, "children": [1]}, {"children": [0]}]);
            }),
            "node",
        ),
        (
            "missing buffer",
            triangle(|j| j["buffers"][0]["uri"] = "missing.bin".into()),
            "missing.bin",
        ),
        (
            "absurd count",
            triangle(|j| j["accessors"][0]["count"] = 1_000_000_000.into()),
            "",
        ),
        (
            "NaN/inf value",
            {
                let mut g = triangle(|_| {});
                let at = g.len() - 4;
                g[at..].copy_from_slice(&f32::INFINITY.to_le_bytes());
                g
            },
            "not finite",
        ),
        (
            "non-UTF-8",
            {
                let mut g = triangle(|_| {});
                g[28] = 0xFF;
                g
            },
            "",
        ),
        (
            "deep nesting",
            glb(
                format!(
                    "{{\"asset\":{{\"version\":\"2.0\"}},\"x\":{}{}}}",
                    "[".repeat(10_000),
                    "]".repeat(10_000)
                )
                .into_bytes(),
                Vec::new(),
            ),
            "no triangles",
        ),
        (
            "huge declared size",
            triangle(|j| j["buffers"][0]["byteLength"] = 4_000_000_000u64.into()),
            "buffer 0",
        ),
    ];
    for (class, bytes, what) in cases {
        let (message, path) = load(&format!("{class}.glb"), &bytes);
        let message = refused(message, &path, what);
        row("glTF terrain (`load_gltf_terrain`)", class, &message);
    }
}

#[test]
fn bvh_refusals_name_the_file_and_the_line() {
    let take = predict_tests::fuzzing::seeds()
        .into_iter()
        .find(|(t, n, _)| *t == "bvh" && n == "seed-walk.bvh")
        .unwrap()
        .2;
    let text = String::from_utf8(take).unwrap();
    let bake = |name: &str, bytes: &[u8]| {
        let path = write(name, bytes);
        let e = curve_bake::bake_bvh(&path, &curve_bake::BakeOptions::default()).unwrap_err();
        (e.to_string(), path)
    };
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("truncated", text.as_bytes()[..text.len() / 2].to_vec(), "end of file"),
        ("wrong magic", text.replacen("HIERARCHY", "HIERARCHX", 1).into_bytes(), ".bvh:1: expected HIERARCHY"),
        ("absurd count", text.replacen("Frames: 24", "Frames: 4000000000", 1).into_bytes(), "frame 24: unexpected end of file"),
        ("NaN/inf value", text.replacen("90.000", "NaN", 1).into_bytes(), "not finite"),
        ("non-UTF-8", [text.as_bytes(), &[0xFF, 0xFE]].concat(), ""),
        (
            "deep nesting",
            format!(
                "HIERARCHY\nROOT Hips\n{{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n{}",
                "JOINT J\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n".repeat(20_000)
            )
            .into_bytes(),
            "unexpected end of file",
        ),
    ];
    for (class, bytes, what) in cases {
        let (message, path) = bake(&format!("{class}.bvh"), &bytes);
        let message = refused(message, &path, what);
        row("BVH take (`curve-bake`)", class, &message);
    }
}

#[test]
fn clip_refusals_name_the_file_and_the_field_or_byte() {
    let walk = predict_eval::gait::make_clip(
        &predict_eval::gait::Rig::default(),
        &predict_eval::gait::GaitParams::WALK,
        predict_core::clip::Direction::F,
    );
    let json = serde_json::to_string(&walk).unwrap();
    let bin = walk.to_binary();
    let read = |name: &str, bytes: &[u8]| {
        let path = write(name, bytes);
        (curve_bake::read_clip(&path).unwrap_err().to_string(), path)
    };
    let cases: Vec<(&str, &str, Vec<u8>, &str)> = vec![
        (
            "JSON",
            "truncated",
            json.as_bytes()[..json.len() / 2].to_vec(),
            "EOF",
        ),
        (
            "JSON",
            "an older schema",
            json.replacen("\"schema_version\":2", "\"schema_version\":1", 1)
                .into_bytes(),
            "bake the clip again",
        ),
        (
            "JSON",
            "NaN/inf value",
            json.replacen("\"length\":1.1", "\"length\":1e39", 1)
                .into_bytes(),
            "length",
        ),
        (
            "JSON",
            "non-UTF-8",
            [json.as_bytes(), &[0xFF]].concat(),
            "UTF-8",
        ),
        (
            "JSON",
            "deep nesting",
            json.replacen(
                "\"feet\":",
                &format!(
                    "\"feet\":{}{},\"_\":",
                    "[".repeat(10_000),
                    "]".repeat(10_000)
                ),
                1,
            )
            .into_bytes(),
            "invalid type",
        ),
        (
            "JSON",
            "unknown gait",
            json.replacen("\"walk\"", "\"crawl\"", 1).into_bytes(),
            "crawl",
        ),
        ("binary", "truncated", bin[..bin.len() - 7].to_vec(), "byte"),
        (
            "binary",
            "wrong magic",
            [b"PFIKCLIQ".as_slice(), &bin[8..]].concat(),
            "magic",
        ),
        (
            "binary",
            "absurd count",
            {
                let mut b = bin.clone();
                b[16..20].copy_from_slice(&u32::MAX.to_le_bytes());
                b
            },
            "count of 4294967295",
        ),
        (
            "binary",
            "NaN/inf value",
            {
                let mut b = bin.clone();
                let at = 8 + 4 + 4 + 4 + walk.name.len() + 1 + 4 + 1 + 1;
                b[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
                b
            },
            "not finite",
        ),
    ];
    for (format, class, bytes, what) in cases {
        let ext = if format == "JSON" {
            "clip.json"
        } else {
            "clip.bin"
        };
        let (message, path) = read(&format!("{class}.{ext}"), &bytes);
        let message = refused(message, &path, what);
        row(&format!("clip, {format} (`read_clip`)"), class, &message);
    }
    // Read from memory, the core names the byte and field without a file.
    assert!(
        Clip::from_binary(&bin[..10])
            .unwrap_err()
            .to_string()
            .contains("byte")
    );
}

/// A GLB's JSON (as a value) and binary chunk.
fn split_glb(g: &[u8]) -> (serde_json::Value, Vec<u8>) {
    let len = u32::from_le_bytes([g[12], g[13], g[14], g[15]]) as usize;
    let json = serde_json::from_slice(&g[20..20 + len]).unwrap();
    let bin = g.get(20 + len + 8..).map_or_else(Vec::new, <[u8]>::to_vec);
    (json, bin)
}

#[test]
fn gltf_animation_refusals_name_the_file_and_the_animation() {
    let walk = predict_tests::fuzzing::seeds()
        .into_iter()
        .find(|(t, _, _)| *t == "gltf_animation")
        .unwrap()
        .2;
    let edited = |edit: &dyn Fn(&mut serde_json::Value)| {
        let (mut json, bin) = split_glb(&walk);
        edit(&mut json);
        glb(serde_json::to_vec(&json).unwrap(), bin)
    };
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated",
            walk[..walk.len() / 2].to_vec(),
            "not a valid glTF",
        ),
        (
            "channel on a missing node",
            edited(&|j| j["animations"][0]["channels"][0]["target"]["node"] = 999.into()),
            "animation 0 channel 0",
        ),
        (
            "unknown channel property",
            edited(&|j| j["animations"][0]["channels"][0]["target"]["path"] = "pointer".into()),
            "animation 0 channel 0",
        ),
        (
            "values of the wrong type",
            edited(&|j| {
                let s = j["animations"][0]["channels"][0]["sampler"]
                    .as_u64()
                    .unwrap() as usize;
                let out = j["animations"][0]["samplers"][s]["output"].clone();
                j["animations"][0]["samplers"][s]["input"] = out;
            }),
            "animation 0 channel 0",
        ),
        (
            "cyclic node hierarchy",
            edited(&|j| {
                // A parent made the child of its own child.
                let nodes = j["nodes"].as_array().unwrap().clone();
                let p = nodes.iter().position(|n| n["children"].is_array()).unwrap();
                let c = nodes[p]["children"][0].as_u64().unwrap() as usize;
                j["nodes"][c]["children"] = serde_json::json!([p]);
            }),
            "node",
        ),
        (
            "no animation",
            edited(&|j| j["animations"] = serde_json::json!([])),
            "animation",
        ),
    ];
    for (class, bytes, what) in cases {
        let path = write(&format!("{class}.glb"), &bytes);
        let message = match curve_bake::bake_file(&path, &curve_bake::BakeOptions::default(), &[]) {
            Err(e) => e.to_string(),
            Ok(b) => panic!("{class}: baked {} clips", b.baked.len()),
        };
        let message = refused(message, &path, what);
        row("glTF animations (`curve-bake`)", class, &message);
    }
}

#[test]
fn mapping_phase_and_binding_files_are_refused_by_name() {
    let joints = [
        "Hips",
        "UpperLegL",
        "LowerLegL",
        "FootL",
        "UpperLegR",
        "LowerLegR",
        "FootR",
    ];
    let good = r#"{"pelvis": "Hips", "feet": [{"hip": "UpperLegL", "knee": "LowerLegL", "ankle": "FootL"}, {"hip": "UpperLegR", "knee": "LowerLegR", "ankle": "FootR"}]}"#;
    let mapping = |name: &str, text: &[u8]| {
        let path = write(name, text);
        let m = curve_bake::BoneMap::read_mapping(&path)
            .and_then(|m| curve_bake::BoneMap::from_mapping(&m, &joints, &path));
        (m.unwrap_err().to_string(), path)
    };
    for (class, text, what) in [
        ("truncated", &good.as_bytes()[..40], "EOF"),
        (
            "unknown field",
            good.replacen("\"pelvis\"", "\"pelvs\"", 1).as_bytes(),
            "pelvs",
        ),
        (
            "a joint the skeleton lacks",
            good.replacen("FootR", "Foot_R", 1).as_bytes(),
            "Foot_R",
        ),
        ("non-UTF-8", &[0xFF, 0xFE, b'{'][..], "UTF-8"),
    ] {
        let (message, path) = mapping(&format!("bones {class}.json"), text);
        row("`--bones` mapping", class, &refused(message, &path, what));
    }
    for (class, text, what) in [
        ("truncated", r#"{"*": {"swing_fraction": 0.5, "li"#, "EOF"),
        (
            "unknown rule",
            r#"{"*": {"swing_fraction": 0.5, "lift": {"guess": 1}}}"#,
            "guess",
        ),
        (
            "NaN/inf value",
            r#"{"*": {"swing_fraction": 1e39, "lift": {"fractions": [0.0, 0.5]}}}"#,
            "swing fraction",
        ),
    ] {
        let path = write(&format!("phases {class}.json"), text.as_bytes());
        let message = match curve_bake::read_phases(&path) {
            Err(e) => e.to_string(),
            Ok(p) => p
                .values()
                .find_map(|placement| placement.place(1.0, &[]).err())
                .map(|e| format!("{}: {e}", path.display()))
                .expect("refused when read or placed"),
        };
        row("`--phases` file", class, &refused(message, &path, what));
    }
    // `bind`: the map, then the character file it names.
    let d = dir().join("bind");
    for dir in predict_core::clip::Direction::ALL {
        std::fs::create_dir_all(d.join(format!("Curves/Walk_{}", dir.suffix()))).unwrap();
    }
    let bind = |map: &str, character: Option<&str>| {
        std::fs::write(d.join("map.json"), map).unwrap();
        if let Some(c) = character {
            std::fs::write(d.join("hero.json"), c).unwrap();
        }
        curve_bake::layout::bind(&curve_bake::layout::BindRequest {
            map: d.join("map.json"),
            character: "Hero".into(),
            state: "normal".into(),
            gait: "walk".into(),
            curves: d.join("Curves"),
        })
        .unwrap_err()
        .to_string()
    };
    for (class, map, character, file, what) in [
        ("map not JSON", "{\"Hero\": ", None, "map.json", "EOF"),
        (
            "unknown character",
            r#"{"Villain": "v.json"}"#,
            None,
            "map.json",
            "Villain",
        ),
        (
            "character file not an object",
            r#"{"Hero": "hero.json"}"#,
            Some("[1, 2]"),
            "hero.json",
            "not a JSON object",
        ),
        (
            "`states` not an object",
            r#"{"Hero": "hero.json"}"#,
            Some(r#"{"states": 3}"#),
            "hero.json",
            "states",
        ),
    ] {
        let message = bind(map, character);
        row(
            "`bind` map and character file",
            class,
            &refused(message, &d.join(file), what),
        );
    }
}

/// The inputs on which the fuzz targets found the `gltf` crate (1.4) panicking, each made here
/// in its smallest form: a GLB whose header declares a length shorter than itself, accessors of
/// the wrong element type where positions, indices, inverse binds or key times are read, a
/// channel whose sampler does not exist. Both glTF loaders refuse each one, naming the part.
#[test]
fn what_the_fuzzers_found_the_gltf_crate_panicking_on_is_refused() {
    let mut short_header = triangle(|_| {});
    short_header[8..12].copy_from_slice(&4u32.to_le_bytes());
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("GLB length under its header", short_header, "header"),
        (
            "positions of two components",
            triangle(|j| j["accessors"][0]["type"] = "VEC2".into()),
            "attribute accessor 0",
        ),
        (
            "indices of floats",
            triangle(|j| j["meshes"][0]["primitives"][0]["indices"] = 0.into()),
            "index accessor 0",
        ),
        (
            "inverse binds of vectors",
            triangle(|j| {
                j["nodes"][0]["skin"] = 0.into();
                j["skins"] = serde_json::json!([{"joints": [0], "inverseBindMatrices": 0}]);
            }),
            "skin 0",
        ),
        (
            "key times of vectors",
            triangle(|j| {
                j["animations"] = serde_json::json!([{
                    "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                    "samplers": [{"input": 0, "output": 0}]}]);
            }),
            "key times",
        ),
        (
            "a channel's missing sampler",
            triangle(|j| {
                j["animations"] = serde_json::json!([{
                    "channels": [{"sampler": 3, "target": {"node": 0, "path": "translation"}}],
                    "samplers": []}]);
            }),
            "sampler",
        ),
    ];
    for (class, bytes, what) in cases {
        let path = PathBuf::from(format!("{class}.glb"));
        let terrain = predict_core::terrain::load_gltf_terrain_from_slice(&bytes, &path)
            .map(|_| ())
            .unwrap_err();
        refused(terrain.to_string(), &path, what);
        let bake = curve_bake::bake_gltf_slice(&bytes, &path, &curve_bake::BakeOptions::default())
            .map(|_| ())
            .unwrap_err();
        refused(bake.to_string(), &path, what);
    }
}
