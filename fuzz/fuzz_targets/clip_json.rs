//! Fuzz target `clip_json`: see `predict_tests::fuzzing::clip_json`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::clip_json(data));
