//! The compact binary clip format: lossless round trips, smaller than JSON, and every damaged
//! file refused with a message (never a panic).

use curve_bake::{BakeOptions, bake_file, read_clip, write_clip};
use predict_core::clip::Clip;
use predict_eval::gait::{self, GaitParams, Rig};
use predict_tests::strategies::proptest_config;
use proptest::prelude::*;

fn encode(clip: &Clip) -> Vec<u8> {
    clip.to_binary()
}

/// The decoded clip, or the error's message.
fn decode(bytes: &[u8]) -> Result<Clip, String> {
    Clip::from_binary(bytes).map_err(|e| e.to_string())
}

fn clips() -> Vec<Clip> {
    let rig = Rig::default();
    let mut v = vec![gait::make_idle(&rig)];
    v.extend(gait::make_gait(&rig, &GaitParams::WALK));
    v.extend(gait::make_gait(&rig, &GaitParams::RUN));
    let take = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/assets/mocap-bandai/walk_normal_001.bvh");
    v.extend(
        bake_file(&take, &BakeOptions::default(), &[])
            .unwrap()
            .baked
            .into_iter()
            .map(|b| b.clip),
    );
    v
}

#[test]
fn binary_clips_round_trip_exactly_and_are_compact() {
    let dir = std::env::temp_dir().join(format!("clip-bin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for clip in clips() {
        let bytes = encode(&clip);
        assert_eq!(decode(&bytes).unwrap(), clip, "{}", clip.name);
        let json = serde_json::to_vec_pretty(&clip).unwrap();
        assert!(
            bytes.len() * 3 < json.len(),
            "{}: {} vs {} bytes",
            clip.name,
            bytes.len(),
            json.len()
        );
        // Through the files, by extension on write and by magic on read.
        let bin = dir.join(format!("{}.clip.bin", clip.name));
        write_clip(&clip, &bin, true).unwrap();
        assert_eq!(std::fs::read(&bin).unwrap(), bytes);
        assert_eq!(read_clip(&bin).unwrap(), clip);
    }
}

#[test]
fn damaged_binary_clips_are_refused_with_the_place() {
    let clip = &clips()[1];
    let bytes = encode(clip);
    // Cut inside the last curve (the root height's): its count or its key asks for bytes that
    // are not there, and the message says where.
    let e = decode(&bytes[..bytes.len() - 3]).unwrap_err();
    assert!(
        e.contains("truncated at byte") || e.contains("runs past the end"),
        "{e}"
    );
    let e = decode(&bytes[..bytes.len() / 2]).unwrap_err();
    assert!(e.contains("byte "), "{e}");
    let mut extra = bytes.clone();
    extra.push(0);
    assert!(decode(&extra).unwrap_err().contains("after the clip's end"));
    // A NaN where the phase length is (after magic, versions, name, gait, direction).
    let mut nan = bytes.clone();
    let at = 8 + 4 + 4 + 4 + clip.name.len() + 1 + "walk".len() + 1 + "F".len();
    nan[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let e = decode(&nan).unwrap_err();
    assert!(
        e.contains(&format!("byte {at}")) && e.contains("not finite"),
        "{e}"
    );
    assert!(decode(b"{\"name\": 1}").unwrap_err().contains("magic"));
}

proptest! {
    #![proptest_config(proptest_config(256))]

    /// Any truncation or single-byte corruption decodes to an error or to a valid clip.
    #[test]
    fn corrupt_bytes_never_panic(cut in 0usize..4000, flip in 0usize..4000, value in any::<u8>()) {
        let clip = gait::make_clip(&Rig::default(), &GaitParams::WALK, predict_core::clip::Direction::F);
        let mut bytes = encode(&clip);
        let flip = flip % bytes.len();
        bytes[flip] = value;
        bytes.truncate(cut.min(bytes.len()));
        if let Ok(c) = decode(&bytes) {
            prop_assert!(c.validate().is_ok());
        }
    }
}

#[test]
fn an_older_format_is_refused_with_the_way_to_update_it() {
    let clip = &clips()[1];
    let mut old = encode(clip);
    old[8..12].copy_from_slice(&1u32.to_le_bytes());
    let e = decode(&old).unwrap_err();
    assert!(
        e.contains("format 1") && e.contains("bake the clip again"),
        "{e}"
    );
}
