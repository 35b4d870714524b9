//! The wgpu renderer: a shadow pass from the sun, the sky, the lit meshes and the
//! sea with 4× MSAA (or none), resolved into the target, then the egui panels on top.
//! The same code draws into the window's surface and into an offscreen texture.

use super::camera::{orthographic_zo, Camera};
use super::frame::{DrawItem, SceneGeometry, SeaGrid, STILL_WATER_Z_M};
use super::mesh::Mesh;
use bytemuck::{Pod, Zeroable};
use nalgebra::{Matrix3, Matrix4, Point3, Vector3};
use wgpu::util::DeviceExt;

/// Samples per pixel of the 3-D pass by default (1 or 4 are supported).
pub const MSAA: u32 = 4;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const SHADOW_SIZE: u32 = 1024;
/// Uniform slots are 256 bytes apart (wgpu's minimum dynamic-offset alignment).
const SLOT: u64 = 256;

const SEA_BLUE: [f32; 4] = [0.015, 0.09, 0.13, 1.0];
const FOG: [f32; 4] = [0.62, 0.72, 0.80, 0.0022];
const SKY_TOP: [f32; 4] = [0.16, 0.34, 0.62, 1.0];

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light_view_proj: [[f32; 4]; 4],
    inv_view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    sun_dir: [f32; 4],
    fog: [f32; 4],
    sky_top: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Object {
    model: [[f32; 4]; 4],
    normal_matrix: [[f32; 4]; 4],
    color: [f32; 4],
    params: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    pos: [f32; 3],
    normal: [f32; 3],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

struct Targets {
    size: (u32, u32),
    color: wgpu::TextureView,
    depth: wgpu::TextureView,
}

/// What to draw this frame.
pub struct FrameInput<'a> {
    pub items: &'a [DrawItem],
    pub sea_positions: &'a [[f32; 3]],
    pub sea_normals: &'a [[f32; 3]],
    pub camera: Camera,
    /// Centre of the area the shadow map covers (world, m).
    pub shadow_centre: Point3<f32>,
    /// The part of the target the 3-D view fills: x, y, width, height in pixels
    /// (`None`: all of it). The panels cover the rest, so it is not drawn.
    pub viewport: Option<[u32; 4]>,
}

/// egui's output for this frame.
pub struct UiPaint<'a> {
    pub primitives: &'a [egui::ClippedPrimitive],
    /// Texture changes, applied and then cleared by the renderer.
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
}

fn m4(m: &Matrix4<f32>) -> [[f32; 4]; 4] {
    (*m).into()
}

fn vertices(positions: &[[f32; 3]], normals: &[[f32; 3]]) -> Vec<Vertex> {
    positions
        .iter()
        .zip(normals)
        .map(|(p, n)| Vertex { pos: *p, normal: *n })
        .collect()
}

pub struct Renderer {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub format: wgpu::TextureFormat,
    msaa: u32,
    mesh_pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
    sky_pipeline: wgpu::RenderPipeline,
    globals_buf: wgpu::Buffer,
    globals_bg: wgpu::BindGroup,
    /// The globals alone (shadow and sky passes, which sample no shadow map).
    globals_only_bg: wgpu::BindGroup,
    object_layout: wgpu::BindGroupLayout,
    object_buf: wgpu::Buffer,
    object_bg: wgpu::BindGroup,
    object_slots: u64,
    meshes: Vec<GpuMesh>,
    sea: GpuMesh,
    far_sea: GpuMesh,
    shadow_view: wgpu::TextureView,
    targets: Option<Targets>,
    pub egui: egui_wgpu::Renderer,
}

impl Renderer {
    pub fn new(
        device: wgpu::Device,
        queue: wgpu::Queue,
        format: wgpu::TextureFormat,
        geometry: &SceneGeometry,
        sea: &SeaGrid,
        msaa: u32,
    ) -> Self {
        let msaa = if msaa >= 4 { 4 } else { 1 };
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("../../shaders/globals.wgsl"),
                    include_str!("../../shaders/mesh.wgsl")
                )
                .into(),
            ),
        });
        let sky_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("sky.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("../../shaders/globals.wgsl"),
                    include_str!("../../shaders/sky.wgsl")
                )
                .into(),
            ),
        });
        let uniform = |binding: u32, dynamic: bool, vis: wgpu::ShaderStages| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: vis,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: dynamic,
                min_binding_size: None,
            },
            count: None,
        };
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[
                uniform(0, false, vf),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        let globals_only_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals only"),
            entries: &[uniform(0, false, vf)],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[uniform(0, true, vf)],
        });
        let globals_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let shadow_tex = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow map"),
            size: wgpu::Extent3d {
                width: SHADOW_SIZE,
                height: SHADOW_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let shadow_view = shadow_tex.create_view(&Default::default());
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let globals_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
            ],
        });
        let globals_only_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals only"),
            layout: &globals_only_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals_buf.as_entire_binding(),
            }],
        });
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
        };
        let mesh_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[Some(&globals_layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let primitive = wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        };
        let color_targets = [Some(wgpu::ColorTargetState {
            format,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let depth = |write: bool, compare: wgpu::CompareFunction, bias: wgpu::DepthBiasState| {
            Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias,
            })
        };
        let multisample = wgpu::MultisampleState {
            count: msaa,
            ..Default::default()
        };
        let mesh_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("mesh"),
            layout: Some(&mesh_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(vertex_layout.clone())],
            },
            primitive,
            depth_stencil: depth(true, wgpu::CompareFunction::Less, Default::default()),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &color_targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        let shadow_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow"),
            bind_group_layouts: &[Some(&globals_only_layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_shadow"),
                compilation_options: Default::default(),
                buffers: &[Some(vertex_layout)],
            },
            primitive,
            depth_stencil: depth(
                true,
                wgpu::CompareFunction::Less,
                wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            ),
            multisample: Default::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        let sky_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("sky"),
            bind_group_layouts: &[Some(&globals_only_layout)],
            immediate_size: 0,
        });
        let sky_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("sky"),
            layout: Some(&sky_layout),
            vertex: wgpu::VertexState {
                module: &sky_shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: depth(false, wgpu::CompareFunction::LessEqual, Default::default()),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &sky_shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &color_targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        let upload = |m: &Mesh, usage: wgpu::BufferUsages| GpuMesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("vertices"),
                contents: bytemuck::cast_slice(&vertices(&m.positions, &m.normals)),
                usage: wgpu::BufferUsages::VERTEX | usage,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("indices"),
                contents: bytemuck::cast_slice(&m.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: m.indices.len() as u32,
        };
        let meshes = geometry
            .meshes
            .iter()
            .map(|m| upload(m, wgpu::BufferUsages::empty()))
            .collect();
        let n = sea.n * sea.n;
        let sea_mesh = Mesh {
            positions: vec![[0.0; 3]; n],
            normals: vec![[0.0, 0.0, 1.0]; n],
            indices: sea.indices.clone(),
        };
        let sea_gpu = upload(&sea_mesh, wgpu::BufferUsages::COPY_DST);
        // the open sea beyond the wave grid: flat, below the troughs, lost in the haze
        let z = (STILL_WATER_Z_M - 3.0) as f32;
        let r = 20_000.0f32;
        let far = Mesh {
            positions: vec![[-r, -r, z], [r, -r, z], [r, r, z], [-r, r, z]],
            normals: vec![[0.0, 0.0, 1.0]; 4],
            indices: vec![0, 1, 2, 0, 2, 3],
        };
        let far_sea = upload(&far, wgpu::BufferUsages::empty());
        let object_slots = 64;
        let (object_buf, object_bg) = Self::object_buffer(&device, &object_layout, object_slots);
        let egui = egui_wgpu::Renderer::new(
            &device,
            format,
            egui_wgpu::RendererOptions {
                msaa_samples: 1,
                depth_stencil_format: None,
                dithering: false,
                predictable_texture_filtering: true,
            },
        );
        Self {
            device,
            queue,
            format,
            msaa,
            mesh_pipeline,
            shadow_pipeline,
            sky_pipeline,
            globals_buf,
            globals_bg,
            globals_only_bg,
            object_layout,
            object_buf,
            object_bg,
            object_slots,
            meshes,
            sea: sea_gpu,
            far_sea,
            shadow_view,
            targets: None,
            egui,
        }
    }

    fn object_buffer(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        slots: u64,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("objects"),
            size: slots * SLOT,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("objects"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buf,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<Object>() as u64),
                }),
            }],
        });
        (buf, bg)
    }

    fn ensure_targets(&mut self, size: (u32, u32)) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let make = |format: wgpu::TextureFormat, label: &str| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: self.msaa,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        self.targets = Some(Targets {
            size,
            color: make(self.format, "msaa colour"),
            depth: make(DEPTH, "depth"),
        });
    }

    /// Renders a frame into `target` (size in pixels), the panels on top.
    pub fn render(&mut self, target: &wgpu::TextureView, size: (u32, u32), frame: &FrameInput, ui: Option<UiPaint>) {
        let size = (size.0.max(1), size.1.max(1));
        self.ensure_targets(size);
        let [vx, vy, vw, vh] = frame
            .viewport
            .map(|[x, y, w, h]| {
                let x = x.min(size.0 - 1);
                let y = y.min(size.1 - 1);
                [x, y, w.clamp(1, size.0 - x), h.clamp(1, size.1 - y)]
            })
            .unwrap_or([0, 0, size.0, size.1]);
        let aspect = vw as f32 / vh as f32;
        let vp = frame.camera.view_projection(aspect);
        let sun = Vector3::new(-0.45f32, -0.55, 0.70).normalize();
        let c = frame.shadow_centre;
        let light_view = Matrix4::look_at_rh(&(c + sun * 200.0), &c, &Vector3::z());
        let light_vp = orthographic_zo(70.0, 70.0, 1.0, 500.0) * light_view;
        let globals = Globals {
            view_proj: m4(&vp),
            light_view_proj: m4(&light_vp),
            inv_view_proj: m4(&vp.try_inverse().unwrap_or_else(Matrix4::identity)),
            eye: [frame.camera.eye.x, frame.camera.eye.y, frame.camera.eye.z, 1.0],
            sun_dir: [sun.x, sun.y, sun.z, 1.0 / SHADOW_SIZE as f32],
            fog: FOG,
            sky_top: SKY_TOP,
        };
        self.queue
            .write_buffer(&self.globals_buf, 0, bytemuck::bytes_of(&globals));
        // objects: the draw items, then the sea grid, then the far sea
        let count = frame.items.len() as u64 + 2;
        if count > self.object_slots {
            self.object_slots = count.next_power_of_two();
            let (b, g) = Self::object_buffer(&self.device, &self.object_layout, self.object_slots);
            self.object_buf = b;
            self.object_bg = g;
        }
        let mut data = vec![0u8; (count * SLOT) as usize];
        let object = |model: &Matrix4<f32>, color: [f32; 4], sea: bool| {
            let upper: Matrix3<f32> = model.fixed_view::<3, 3>(0, 0).into();
            let normal = upper
                .try_inverse()
                .map(|m| m.transpose())
                .unwrap_or_else(Matrix3::identity);
            Object {
                model: m4(model),
                normal_matrix: m4(&normal.to_homogeneous()),
                color,
                params: [if sea { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0],
            }
        };
        let mut put = |slot: usize, o: Object| {
            let at = slot * SLOT as usize;
            data[at..at + std::mem::size_of::<Object>()].copy_from_slice(bytemuck::bytes_of(&o));
        };
        for (k, item) in frame.items.iter().enumerate() {
            put(k, object(&item.world_from_mesh, item.rgba, false));
        }
        let sea_slot = frame.items.len();
        put(sea_slot, object(&Matrix4::identity(), SEA_BLUE, true));
        put(sea_slot + 1, object(&Matrix4::identity(), SEA_BLUE, true));
        self.queue.write_buffer(&self.object_buf, 0, &data);
        if !frame.sea_positions.is_empty() {
            let v = vertices(frame.sea_positions, frame.sea_normals);
            self.queue.write_buffer(&self.sea.vertices, 0, bytemuck::cast_slice(&v));
        }

        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, &self.globals_only_bg, &[]);
            for (k, item) in frame.items.iter().enumerate() {
                let m = &self.meshes[item.mesh];
                pass.set_bind_group(1, &self.object_bg, &[(k as u64 * SLOT) as u32]);
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..m.count, 0, 0..1);
            }
        }
        let targets = self.targets.as_ref().expect("targets were just made");
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(if self.msaa > 1 {
                    wgpu::RenderPassColorAttachment {
                        view: &targets.color,
                        depth_slice: None,
                        resolve_target: Some(target),
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Discard,
                        },
                    }
                } else {
                    wgpu::RenderPassColorAttachment {
                        view: target,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    }
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            pass.set_viewport(vx as f32, vy as f32, vw as f32, vh as f32, 0.0, 1.0);
            pass.set_scissor_rect(vx, vy, vw, vh);
            pass.set_pipeline(&self.mesh_pipeline);
            pass.set_bind_group(0, &self.globals_bg, &[]);
            let draws = frame
                .items
                .iter()
                .enumerate()
                .map(|(k, item)| (k, &self.meshes[item.mesh]))
                .chain([(sea_slot, &self.sea), (sea_slot + 1, &self.far_sea)]);
            for (slot, m) in draws {
                pass.set_bind_group(1, &self.object_bg, &[(slot as u64 * SLOT) as u32]);
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..m.count, 0, 0..1);
            }
            // the sky last, only where nothing was drawn (depth still at the far plane)
            pass.set_pipeline(&self.sky_pipeline);
            pass.set_bind_group(0, &self.globals_only_bg, &[]);
            pass.draw(0..3, 0..1);
        }
        let mut extra = Vec::new();
        if let Some(mut ui) = ui {
            for (id, deltas) in &ui.textures.set {
                for delta in deltas.iter() {
                    self.egui.update_texture(&self.device, &self.queue, *id, delta);
                }
            }
            let screen = egui_wgpu::ScreenDescriptor {
                size_in_pixels: [size.0, size.1],
                pixels_per_point: ui.pixels_per_point,
            };
            extra = self
                .egui
                .update_buffers(&self.device, &self.queue, &mut encoder, ui.primitives, &screen);
            {
                let mut pass = encoder
                    .begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("egui"),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: target,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Load,
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        ..Default::default()
                    })
                    .forget_lifetime();
                self.egui.render(&mut pass, ui.primitives, &screen);
            }
            for id in &ui.textures.free {
                self.egui.free_texture(id);
            }
            ui.textures.clear();
        }
        self.queue.submit(extra.into_iter().chain([encoder.finish()]));
    }
}
