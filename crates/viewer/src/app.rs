//! The windowed viewer: eframe with the wgpu renderer; the 3D view is [`SceneRenderer`]'s
//! offscreen texture shown as an egui image, with panels around it.

use core::time::Duration;
use std::path::PathBuf;

use egui::{Color32, Key, Sense, Ui};
use predict_core::glam::Vec2;

use crate::camera::{Orbit, follow_target};
use crate::draw::{self, Layers};
use crate::live::{Body, Control, Live, LoadedScene};
use crate::panels;
use crate::render::{Geometry, SceneRenderer};

/// Playback state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playback {
    /// Paused: the simulation advances only by "Step".
    pub paused: bool,
    /// Simulated seconds per real second.
    pub speed: f32,
    accumulated: f32,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            paused: false,
            speed: 1.0,
            accumulated: 0.0,
        }
    }
}

/// The viewer application.
pub struct ViewerApp {
    live: Live,
    layers: Layers,
    orbit: Orbit,
    playback: Playback,
    geometry: Geometry,
    renderer: Option<SceneRenderer>,
    texture: Option<egui::TextureId>,
    terrain_dirty: bool,
    terrain_path: String,
    character_path: String,
    messages: Vec<String>,
    quit_after: Option<Duration>,
    window_shot: Option<PathBuf>,
    shot_done: std::sync::Arc<core::sync::atomic::AtomicBool>,
    shot_requested: bool,
    started: std::time::Instant,
}

impl ViewerApp {
    /// The app over a simulation; `messages` are errors to show from the start (a bad file given
    /// on the command line); `quit_after` closes the window after that long (smoke tests), first
    /// saving the whole window to `window_shot` as PNG when given.
    #[must_use]
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        live: Live,
        layers: Layers,
        messages: Vec<String>,
        quit_after: Option<Duration>,
        window_shot: Option<PathBuf>,
    ) -> Self {
        let renderer = cc
            .wgpu_render_state
            .as_ref()
            .map(|rs| SceneRenderer::new(&rs.device, 640, 360));
        Self {
            live,
            layers,
            orbit: Orbit::default(),
            playback: Playback::default(),
            geometry: Geometry::default(),
            renderer,
            texture: None,
            terrain_dirty: true,
            terrain_path: String::new(),
            character_path: String::new(),
            messages,
            quit_after,
            window_shot,
            shot_done: std::sync::Arc::default(),
            shot_requested: false,
            started: std::time::Instant::now(),
        }
    }

    fn report(&mut self, message: String) {
        eprintln!("error: {message}");
        self.messages.push(message);
    }

    fn controls(&mut self, ui: &mut Ui) {
        ui.heading("Playback");
        ui.horizontal(|ui| {
            let label = if self.playback.paused {
                "Play"
            } else {
                "Pause"
            };
            if ui.button(label).clicked() {
                self.playback.paused = !self.playback.paused;
            }
            if ui.button("Step").clicked() {
                self.playback.paused = true;
                self.live.step();
            }
            if ui.button("Restart").clicked() {
                self.live.restart();
            }
        });
        ui.add(egui::Slider::new(&mut self.playback.speed, 0.05..=2.0).text("speed ×"));
        ui.label(format!(
            "t = {:.2} s   move {:.2}   run {:.2}",
            self.live.time(),
            self.live.weights().0,
            self.live.weights().1
        ));
        ui.separator();
        ui.heading("Gait");
        ui.horizontal(|ui| {
            ui.radio_value(&mut self.live.control, Control::Scripted, "scenario script");
            ui.radio_value(&mut self.live.control, Control::Keyboard, "keyboard");
        });
        if self.live.control == Control::Keyboard {
            ui.label(if self.live.body.has_all_directions() {
                "Hold W to walk, Shift to run; S backward, A and D to strafe."
            } else {
                "Hold W to walk, W + Shift to run (this character has no strafing clips)."
            });
        }
        ui.separator();
        ui.heading("View");
        ui.checkbox(&mut self.layers.debug, "prediction steps / reactive traces");
        ui.checkbox(&mut self.layers.both, "both modes (other one ghosted)");
        ui.checkbox(
            &mut self.layers.mesh,
            "skinned mesh (when the character has one)",
        );
        ui.separator();
        ui.heading("Scene");
        let current = self.live.scene.name.clone();
        let mut chosen = None;
        egui::ComboBox::from_label("scenario")
            .selected_text(current.as_str())
            .show_ui(ui, |ui| {
                for (scene, _) in predict_eval::scenarios() {
                    if ui
                        .selectable_label(scene.name == current, &scene.name)
                        .clicked()
                    {
                        chosen = Some(scene.name);
                    }
                }
            });
        if let Some(name) = chosen {
            match LoadedScene::scenario(&name) {
                Ok(scene) => {
                    self.live.set_scene(scene);
                    self.terrain_dirty = true;
                }
                Err(e) => self.report(e),
            }
        }
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.terrain_path).hint_text("terrain .glb"));
            if ui.button("Load").clicked() {
                match LoadedScene::gltf(&PathBuf::from(&self.terrain_path)) {
                    Ok(scene) => {
                        self.live.set_scene(scene);
                        self.terrain_dirty = true;
                    }
                    Err(e) => self.report(e),
                }
            }
        });
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.character_path)
                    .hint_text("character .bvh / .glb"),
            );
            if ui.button("Load").clicked() {
                let path = PathBuf::from(&self.character_path);
                match Body::load(&path) {
                    Ok(body) => {
                        let gltf = matches!(&body, Body::Biped(c) if c.foot_count() == 2);
                        self.live.set_body(body);
                        self.live.mesh = None;
                        if gltf {
                            match crate::skin::SkinnedMesh::load(&path) {
                                Ok(m) => self.live.mesh = Some(m),
                                Err(e) => self.report(format!("no skinned mesh: {e}")),
                            }
                        }
                    }
                    Err(e) => self.report(e),
                }
            }
        });
        if ui.button("Generated biped").clicked() {
            self.live.set_body(Body::generated());
            self.live.mesh = crate::skin::SkinnedMesh::generated().ok();
        }
        ui.label(format!("character: {}", self.live.body.name()));
        if let Some(e) = &self.live.error {
            ui.colored_label(Color32::from_rgb(220, 60, 60), e);
        }
        if !self.messages.is_empty() {
            ui.separator();
            for m in &self.messages {
                ui.colored_label(Color32::from_rgb(220, 60, 60), m);
            }
            if ui.button("Dismiss").clicked() {
                self.messages.clear();
            }
        }
    }

    fn advance(&mut self, ui: &Ui) {
        let (dt, keys) = ui.input(|i| {
            (
                i.stable_dt.min(0.1),
                crate::live::Steer {
                    forward: i.key_down(Key::W),
                    back: i.key_down(Key::S),
                    left: i.key_down(Key::A),
                    right: i.key_down(Key::D),
                    run: i.modifiers.shift,
                },
            )
        });
        let typing = ui.ctx().egui_wants_keyboard_input();
        if self.live.control == Control::Keyboard && !typing {
            self.live.steer(keys, dt);
        }
        if self.playback.paused {
            return;
        }
        let step = 1.0 / self.live.fps as f32;
        self.playback.accumulated += dt * self.playback.speed;
        let mut steps = 0;
        while self.playback.accumulated >= step && steps < 8 {
            self.playback.accumulated -= step;
            self.live.step();
            steps += 1;
        }
        if steps == 8 {
            self.playback.accumulated = 0.0;
        }
    }

    fn view(&mut self, ui: &mut Ui, frame: &eframe::Frame) {
        let Some(rs) = frame.wgpu_render_state() else {
            ui.label("The 3D view needs the wgpu renderer.");
            return;
        };
        let Some(renderer) = self.renderer.as_mut() else {
            return;
        };
        let size = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let (w, h) = (
            (size.x * ppp).round().max(1.0) as u32,
            (size.y * ppp).round().max(1.0) as u32,
        );
        let resized = renderer.resize(&rs.device, w, h);
        if self.terrain_dirty {
            let mesh = draw::terrain_mesh(&self.live.scene.vertices, &self.live.scene.triangles);
            renderer.set_terrain(&rs.device, &rs.queue, &mesh);
            self.terrain_dirty = false;
        }
        draw::scene(&mut self.geometry, &self.live, self.layers);
        let camera = self
            .orbit
            .view(follow_target(self.live.frame(self.live.main_side())));
        renderer.render(&rs.device, &rs.queue, &camera, &self.geometry);
        let id = match self.texture {
            Some(id) if !resized => id,
            Some(id) => {
                rs.renderer.write().update_egui_texture_from_wgpu_texture(
                    &rs.device,
                    renderer.color_view(),
                    wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => {
                let id = rs.renderer.write().register_native_texture(
                    &rs.device,
                    renderer.color_view(),
                    wgpu::FilterMode::Linear,
                );
                self.texture = Some(id);
                id
            }
        };
        let response = ui.add(
            egui::Image::new(egui::load::SizedTexture::new(id, size))
                .sense(Sense::click_and_drag()),
        );
        if response.dragged() {
            let d: Vec2 = Vec2::new(response.drag_delta().x, response.drag_delta().y);
            self.orbit.drag(d.x, d.y);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit.zoom(scroll);
            }
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        if let Some(limit) = self.quit_after
            && self.started.elapsed() >= limit
        {
            match &self.window_shot {
                Some(path) if !self.shot_requested => {
                    self.shot_requested = true;
                    let (path, done) = (path.clone(), self.shot_done.clone());
                    ui.ctx().request_screenshot(move |image| {
                        let [w, h] = image.size;
                        let rgba: Vec<u8> =
                            image.pixels.iter().flat_map(|c| c.to_array()).collect();
                        match crate::headless::write_png(&path, w as u32, h as u32, &rgba) {
                            Ok(()) => println!("wrote {}", path.display()),
                            Err(e) => eprintln!("error: {e}"),
                        }
                        done.store(true, core::sync::atomic::Ordering::Release);
                    });
                }
                Some(_) if !self.shot_done.load(core::sync::atomic::Ordering::Acquire) => {}
                _ => ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close),
            }
        }
        self.advance(ui);
        egui::Panel::left("config")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Configuration (SPEC §6)");
                    panels::config_panel(ui, &mut self.live.config);
                    ui.separator();
                    self.controls(ui);
                });
            });
        egui::Panel::bottom("timeline")
            .resizable(true)
            .default_size(240.0)
            .show(ui, |ui| {
                panels::metrics_panel(ui, &self.live);
                panels::timeline(ui, &self.live, 6.0);
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.view(ui, frame));
        ui.ctx().request_repaint();
    }
}
