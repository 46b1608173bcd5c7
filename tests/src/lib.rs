//! Shared helpers and proptest strategies for the workspace's end-to-end tests.
//!
//! The tests themselves live in `tests/tests/`.

pub mod counting;
pub mod fuzzing;
pub mod strategies;
