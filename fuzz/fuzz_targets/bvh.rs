//! Fuzz target `bvh`: see `predict_tests::fuzzing::bvh`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::bvh(data));
