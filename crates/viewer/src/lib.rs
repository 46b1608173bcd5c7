//! # viewer
//!
//! The debug visualiser of predictive foot IK: a character walking over a glTF terrain, driven by
//! the same clip blend, un-mixing, predictor and leg IK as the evaluator (`predict-eval`), with
//! every prediction step of SPEC §4 drawn. egui + eframe with wgpu; on machines without a GPU it
//! runs on lavapipe (Mesa's software Vulkan), windowed under Xvfb or headless.
//!
//! - [`live`]: the simulation it shows (both modes on identical input).
//! - [`draw`]: terrain, bones and debug drawing as triangles and lines.
//! - [`render`]: wgpu pipelines and the offscreen colour + depth target.
//! - [`camera`]: the orbit camera that follows the character.
//! - [`skin`]: a glTF character's skinned mesh, posed from the solved legs.
//! - [`panels`]: configuration, metrics and timeline panels.
//! - [`app`]: the eframe window.
//! - [`headless`]: rendering to PNG without a window, with frame times.
//!
//! ```no_run
//! use viewer::{draw::Layers, camera::Orbit, headless, live::{Body, Live, LoadedScene}};
//!
//! let scene = LoadedScene::scenario("stairs_up_15cm")?;
//! let body = Body::generated();
//! let mut live = Live::new(scene, body, Default::default(), 60);
//! let gpu = viewer::render::Gpu::new()?;
//! let shot = headless::render(&gpu, &mut live, 120, (640, 360), Layers::default(), Orbit::default())?;
//! headless::write_png("stairs.png".as_ref(), shot.width, shot.height, &shot.rgba)?;
//! # Ok::<(), String>(())
//! ```

pub mod app;
pub mod camera;
pub mod draw;
pub mod headless;
pub mod live;
pub mod panels;
pub mod render;
pub mod skin;
