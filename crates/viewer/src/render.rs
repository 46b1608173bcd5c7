//! The 3D view: terrain, characters and debug lines rendered by wgpu into an offscreen colour +
//! depth target. The window shows that texture through egui; the headless mode and the tests read
//! it back; so all three see the same image.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

/// Colour format of the offscreen target: plain 8-bit RGBA holding display (sRGB-encoded)
/// values, so egui shows it and a PNG stores it without conversion.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// One vertex of a triangle or a line: position, normal (unused by lines), linear RGBA colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// World position.
    pub position: [f32; 3],
    /// Surface normal.
    pub normal: [f32; 3],
    /// Linear colour and alpha.
    pub color: [f32; 4],
}

impl Vertex {
    /// A vertex.
    #[must_use]
    pub fn new(position: Vec3, normal: Vec3, color: [f32; 4]) -> Self {
        Self {
            position: position.to_array(),
            normal: normal.to_array(),
            color,
        }
    }
}

/// Geometry rebuilt every frame: solid triangles (opaque first, then ghosted, see
/// [`Geometry::ghost_from`]) and line segments.
#[derive(Clone, Debug, Default)]
pub struct Geometry {
    /// Triangle list.
    pub triangles: Vec<Vertex>,
    /// Index into `triangles` from which vertices are translucent (drawn after the opaque ones,
    /// without depth writes); `triangles.len()` when none are.
    pub ghost_from: usize,
    /// Line list.
    pub lines: Vec<Vertex>,
}

impl Geometry {
    /// Empties the buffers, keeping their capacity.
    pub fn clear(&mut self) {
        self.triangles.clear();
        self.lines.clear();
        self.ghost_from = 0;
    }
}

/// Where the camera is: eye, target, vertical field of view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraView {
    /// Eye position, world.
    pub eye: Vec3,
    /// Point looked at, world.
    pub target: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl CameraView {
    /// View-projection matrix for an aspect ratio (wgpu's 0..1 depth).
    #[must_use]
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let proj =
            glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), 0.05, 200.0);
        let view = glam::camera::rh::view::look_at_mat4(self.eye, self.target, Vec3::Y);
        proj * view
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [f32; 16],
    light: [f32; 4],
    eye: [f32; 4],
}

/// A growable vertex buffer.
struct DynamicBuffer {
    buffer: wgpu::Buffer,
    capacity: u64,
    label: &'static str,
}

impl DynamicBuffer {
    fn new(device: &wgpu::Device, label: &'static str) -> Self {
        let capacity = 64 * 1024;
        Self {
            buffer: Self::make(device, label, capacity),
            capacity,
            label,
        }
    }

    fn make(device: &wgpu::Device, label: &'static str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, vertices: &[Vertex]) {
        let bytes: &[u8] = bytemuck::cast_slice(vertices);
        let needed = bytes.len() as u64;
        if needed > self.capacity {
            self.capacity = needed.next_power_of_two();
            self.buffer = Self::make(device, self.label, self.capacity);
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

/// The offscreen target.
struct Target {
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    width: u32,
    height: u32,
}

impl Target {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let depth = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("viewer depth"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        Self {
            color_view: color.create_view(&wgpu::TextureViewDescriptor::default()),
            depth_view: depth.create_view(&wgpu::TextureViewDescriptor::default()),
            color,
            width,
            height,
        }
    }
}

/// Pipelines, buffers and the offscreen target of the 3D view.
pub struct SceneRenderer {
    terrain_pipeline: wgpu::RenderPipeline,
    solid_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    xray_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    terrain: wgpu::Buffer,
    terrain_count: u32,
    triangles: DynamicBuffer,
    lines: DynamicBuffer,
    target: Target,
}

impl SceneRenderer {
    /// Builds the pipelines and a `width × height` target.
    #[must_use]
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewer shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewer globals"),
            size: size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewer globals layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewer globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let make = |label: &str,
                    topology: wgpu::PrimitiveTopology,
                    fragment: &str,
                    depth_write: bool,
                    depth_compare: wgpu::CompareFunction,
                    blend: Option<wgpu::BlendState>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: None,
                    ..wgpu::PrimitiveState::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fragment),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let alpha = Some(wgpu::BlendState::ALPHA_BLENDING);
        let less = wgpu::CompareFunction::Less;
        let tris = wgpu::PrimitiveTopology::TriangleList;
        let line_list = wgpu::PrimitiveTopology::LineList;
        Self {
            terrain_pipeline: make("terrain", tris, "fs_terrain", true, less, None),
            solid_pipeline: make("solid", tris, "fs_lit", true, less, alpha),
            ghost_pipeline: make("ghost", tris, "fs_lit", false, less, alpha),
            line_pipeline: make(
                "lines",
                line_list,
                "fs_line",
                false,
                wgpu::CompareFunction::LessEqual,
                alpha,
            ),
            xray_pipeline: make(
                "x-ray lines",
                line_list,
                "fs_xray",
                false,
                wgpu::CompareFunction::Always,
                alpha,
            ),
            globals,
            bind_group,
            terrain: DynamicBuffer::make(device, "terrain", 16),
            terrain_count: 0,
            triangles: DynamicBuffer::new(device, "triangles"),
            lines: DynamicBuffer::new(device, "lines"),
            target: Target::new(device, width.max(1), height.max(1)),
        }
    }

    /// Replaces the static terrain mesh (a triangle list).
    pub fn set_terrain(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, mesh: &[Vertex]) {
        let bytes: &[u8] = bytemuck::cast_slice(mesh);
        self.terrain = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("terrain"),
            size: (bytes.len() as u64).max(16),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        if !bytes.is_empty() {
            queue.write_buffer(&self.terrain, 0, bytes);
        }
        self.terrain_count = mesh.len() as u32;
    }

    /// Resizes the target; returns whether it changed (a window must re-register the texture).
    pub fn resize(&mut self, device: &wgpu::Device, width: u32, height: u32) -> bool {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) == (self.target.width, self.target.height) {
            return false;
        }
        self.target = Target::new(device, width, height);
        true
    }

    /// Target size in pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.target.width, self.target.height)
    }

    /// The colour target, for egui to show.
    #[must_use]
    pub fn color_view(&self) -> &wgpu::TextureView {
        &self.target.color_view
    }

    /// Renders one frame into the target and submits it.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        camera: &CameraView,
        geometry: &Geometry,
    ) -> wgpu::SubmissionIndex {
        let aspect = self.target.width as f32 / self.target.height as f32;
        let light = Vec3::new(-0.45, -1.0, -0.3).normalize();
        let globals = Globals {
            view_proj: camera.view_proj(aspect).to_cols_array(),
            light: light.extend(0.0).to_array(),
            eye: camera.eye.extend(1.0).to_array(),
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        self.triangles.upload(device, queue, &geometry.triangles);
        self.lines.upload(device, queue, &geometry.lines);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("viewer frame"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.target.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: 0.55,
                            g: 0.62,
                            b: 0.70,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.target.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            if self.terrain_count > 0 {
                pass.set_pipeline(&self.terrain_pipeline);
                pass.set_vertex_buffer(0, self.terrain.slice(..));
                pass.draw(0..self.terrain_count, 0..1);
            }
            let solid = geometry.ghost_from.min(geometry.triangles.len()) as u32;
            let total = geometry.triangles.len() as u32;
            if total > 0 {
                pass.set_vertex_buffer(0, self.triangles.buffer.slice(..));
                pass.set_pipeline(&self.solid_pipeline);
                pass.draw(0..solid, 0..1);
                pass.set_pipeline(&self.ghost_pipeline);
                pass.draw(solid..total, 0..1);
            }
            let lines = geometry.lines.len() as u32;
            if lines > 0 {
                pass.set_vertex_buffer(0, self.lines.buffer.slice(..));
                pass.set_pipeline(&self.xray_pipeline);
                pass.draw(0..lines, 0..1);
                pass.set_pipeline(&self.line_pipeline);
                pass.draw(0..lines, 0..1);
            }
        }
        queue.submit([encoder.finish()])
    }

    /// Copies the target back to the CPU as tightly packed RGBA rows (blocks until done).
    ///
    /// # Errors
    /// A message when the GPU readback fails.
    pub fn read_rgba(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Vec<u8>, String> {
        let (width, height) = (self.target.width, self.target.height);
        let row = width * 4;
        let padded =
            row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.target.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = sender.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| format!("GPU readback: {e}"))?;
        receiver
            .recv()
            .map_err(|e| format!("GPU readback: {e}"))?
            .map_err(|e| format!("GPU readback: {e}"))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| format!("GPU readback: {e}"))?;
        let mut out = Vec::with_capacity((row * height) as usize);
        for y in 0..height as usize {
            let start = y * padded as usize;
            out.extend_from_slice(&data[start..start + row as usize]);
        }
        drop(data);
        buffer.unmap();
        Ok(out)
    }
}

/// The headless GPU: a wgpu device without a window (lavapipe on these machines).
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter calls itself (`llvmpipe (LLVM …)` under lavapipe).
    pub adapter_name: String,
}

impl Gpu {
    /// Opens the first adapter wgpu finds (any backend it was built with; Vulkan here).
    ///
    /// # Errors
    /// A message naming what is missing when no adapter or device is available (install
    /// `mesa-vulkan-drivers` for lavapipe).
    pub fn new() -> Result<Self, String> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::default(),
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| {
            format!(
                "no GPU adapter ({e}); on a machine without a GPU install Mesa's software \
                 Vulkan: apt-get install mesa-vulkan-drivers"
            )
        })?;
        let adapter_name = adapter.get_info().name;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("viewer"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|e| format!("cannot open the GPU device on {adapter_name}: {e}"))?;
        Ok(Self {
            device,
            queue,
            adapter_name,
        })
    }
}
