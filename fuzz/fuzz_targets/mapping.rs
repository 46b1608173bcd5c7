//! Fuzz target `mapping`: see `predict_tests::fuzzing::mapping`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::mapping(data));
