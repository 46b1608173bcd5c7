//! Fuzz target `gltf_animation`: see `predict_tests::fuzzing::gltf_animation`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::gltf_animation(data));
