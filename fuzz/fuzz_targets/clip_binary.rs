//! Fuzz target `clip_binary`: see `predict_tests::fuzzing::clip_binary`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::clip_binary(data));
