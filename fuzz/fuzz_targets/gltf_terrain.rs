//! Fuzz target `gltf_terrain`: see `predict_tests::fuzzing::gltf_terrain`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::gltf_terrain(data));
