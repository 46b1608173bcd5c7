//! Importers: each gives joint world positions per sample time.

pub mod bvh;
pub mod gltf;
