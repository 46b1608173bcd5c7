//! Fuzz target `solver`: see `predict_tests::fuzzing::solver`. The allocator counts this
//! thread's allocations, for the allocation-free frames.
#![no_main]

use predict_tests::counting::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

libfuzzer_sys::fuzz_target!(|data: &[u8]| predict_tests::fuzzing::solver(data, allocations));
