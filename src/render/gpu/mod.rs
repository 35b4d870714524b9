//! The wgpu renderer: a shadow pass from the sun, the sky, the lit meshes and the
//! sea with 4× MSAA (or none), resolved into the target, then the egui panels on top.
//! The same code draws into the window's surface and into an offscreen texture.
//!
//! `uniforms.rs` holds what the shaders read, `pipelines.rs` builds the
//! pipelines, `passes.rs` records the passes; this file owns the GPU resources
//! and puts a frame together.

mod passes;
mod pipelines;
mod uniforms;

use super::camera::{orthographic_zo, Camera};
use super::frame::{DrawItem, SceneGeometry, SeaGrid, STILL_WATER_Z_M};
use super::mesh::Mesh;
use glam::{Mat4, Vec3, Vec4};
use passes::{Draw, ScenePipelines, SceneTarget};
use pipelines::Pipelines;
use uniforms::{vertices, Globals, Object, ObjectSlots};
use wgpu::util::DeviceExt;

/// Samples per pixel of the 3-D pass by default (1 or 4 are supported).
pub const MSAA: u32 = 4;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Shadow map side, texels (70 m × 70 m: 7 cm a texel, enough for the booms).
const SHADOW_SIZE: u32 = 1024;
/// Object slots allocated at first (the built-in scene draws about 40).
const INITIAL_OBJECT_SLOTS: u64 = 64;

const SEA_BLUE: [f32; 4] = [0.015, 0.09, 0.13, 1.0];
const FOG: [f32; 4] = [0.62, 0.72, 0.80, 0.0022];
const SKY_TOP: [f32; 4] = [0.16, 0.34, 0.62, 1.0];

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
    pub shadow_centre: Vec3,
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

pub struct Renderer {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub format: wgpu::TextureFormat,
    msaa: u32,
    pipelines: Pipelines,
    globals_buf: wgpu::Buffer,
    globals_bg: wgpu::BindGroup,
    /// The globals alone (shadow and sky passes, which sample no shadow map).
    globals_only_bg: wgpu::BindGroup,
    objects: ObjectSlots,
    meshes: Vec<GpuMesh>,
    sea: GpuMesh,
    far_sea: GpuMesh,
    shadow_view: wgpu::TextureView,
    targets: Option<Targets>,
    pub egui: egui_wgpu::Renderer,
}

fn upload(device: &wgpu::Device, m: &Mesh, usage: wgpu::BufferUsages) -> GpuMesh {
    GpuMesh {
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
    }
}

/// The shadow map and its comparison sampler.
fn shadow_map(device: &wgpu::Device) -> (wgpu::TextureView, wgpu::Sampler) {
    let tex = device.create_texture(&wgpu::TextureDescriptor {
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
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("shadow"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..Default::default()
    });
    (tex.create_view(&Default::default()), sampler)
}

/// The sea grid (its vertices rewritten every frame) and the open sea beyond
/// it: flat, below the troughs, lost in the haze.
fn sea_meshes(device: &wgpu::Device, sea: &SeaGrid) -> (GpuMesh, GpuMesh) {
    let n = sea.n * sea.n;
    let grid = Mesh {
        positions: vec![[0.0; 3]; n],
        normals: vec![[0.0, 0.0, 1.0]; n],
        indices: sea.indices.clone(),
    };
    let z = (STILL_WATER_Z_M - 3.0) as f32;
    let r = 20_000.0f32;
    let far = Mesh {
        positions: vec![[-r, -r, z], [r, -r, z], [r, r, z], [-r, r, z]],
        normals: vec![[0.0, 0.0, 1.0]; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
    };
    (
        upload(device, &grid, wgpu::BufferUsages::COPY_DST),
        upload(device, &far, wgpu::BufferUsages::empty()),
    )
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
        let pipelines = Pipelines::new(&device, format, msaa);
        let globals_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let (shadow_view, shadow_sampler) = shadow_map(&device);
        let globals_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &pipelines.globals_layout,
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
            layout: &pipelines.globals_only_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals_buf.as_entire_binding(),
            }],
        });
        let meshes = geometry
            .meshes
            .iter()
            .map(|m| upload(&device, m, wgpu::BufferUsages::empty()))
            .collect();
        let (sea_gpu, far_sea) = sea_meshes(&device, sea);
        let objects = ObjectSlots::new(&device, &pipelines.object_layout, INITIAL_OBJECT_SLOTS);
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
            pipelines,
            globals_buf,
            globals_bg,
            globals_only_bg,
            objects,
            meshes,
            sea: sea_gpu,
            far_sea,
            shadow_view,
            targets: None,
            egui,
        }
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

    /// The frame's globals: the camera for a view of `aspect`, the sun's shadow
    /// camera over `frame.shadow_centre`.
    fn globals(frame: &FrameInput, aspect: f32) -> Globals {
        let vp = frame.camera.view_projection(aspect);
        let sun = Vec3::new(-0.45, -0.55, 0.70).normalize();
        let c = frame.shadow_centre;
        let light_view = Mat4::look_at_rh(c + sun * 200.0, c, Vec3::Z);
        let light_vp = orthographic_zo(70.0, 70.0, 1.0, 500.0) * light_view;
        let inv = if vp.determinant().abs() > 0.0 {
            vp.inverse()
        } else {
            Mat4::IDENTITY
        };
        Globals {
            view_proj: vp,
            light_view_proj: light_vp,
            inv_view_proj: inv,
            eye: frame.camera.eye.extend(1.0),
            sun_dir: sun.extend(1.0 / SHADOW_SIZE as f32),
            fog: Vec4::from_array(FOG),
            sky_top: Vec4::from_array(SKY_TOP),
        }
    }

    /// Renders a frame into `target` (size in pixels), the panels on top.
    pub fn render(&mut self, target: &wgpu::TextureView, size: (u32, u32), frame: &FrameInput, ui: Option<UiPaint>) {
        let size = (size.0.max(1), size.1.max(1));
        self.ensure_targets(size);
        let viewport = frame
            .viewport
            .map(|[x, y, w, h]| {
                let x = x.min(size.0 - 1);
                let y = y.min(size.1 - 1);
                [x, y, w.clamp(1, size.0 - x), h.clamp(1, size.1 - y)]
            })
            .unwrap_or([0, 0, size.0, size.1]);
        let globals = Self::globals(frame, viewport[2] as f32 / viewport[3] as f32);
        self.queue
            .write_buffer(&self.globals_buf, 0, bytemuck::bytes_of(&globals));
        // objects: the draw items, then the sea grid, then the far sea
        let mut objects: Vec<Object> = frame
            .items
            .iter()
            .map(|item| Object::shaded(item.world_from_mesh, item.rgba, false, item.emissive))
            .collect();
        let sea_slot = objects.len();
        objects.push(Object::new(Mat4::IDENTITY, SEA_BLUE, true));
        objects.push(Object::new(Mat4::IDENTITY, SEA_BLUE, true));
        self.objects
            .write(&self.device, &self.queue, &self.pipelines.object_layout, &objects);
        if !frame.sea_positions.is_empty() {
            let v = vertices(frame.sea_positions, frame.sea_normals);
            self.queue.write_buffer(&self.sea.vertices, 0, bytemuck::cast_slice(&v));
        }
        let items: Vec<Draw> = frame
            .items
            .iter()
            .enumerate()
            .map(|(slot, item)| Draw {
                slot,
                mesh: &self.meshes[item.mesh],
            })
            .collect();
        let mut encoder = self.device.create_command_encoder(&Default::default());
        passes::shadow_pass(
            &mut encoder,
            &self.shadow_view,
            &self.pipelines.shadow,
            &self.globals_only_bg,
            &self.objects,
            &items,
        );
        let targets = self.targets.as_ref().expect("targets were just made");
        let mut scene = items;
        scene.push(Draw {
            slot: sea_slot,
            mesh: &self.sea,
        });
        scene.push(Draw {
            slot: sea_slot + 1,
            mesh: &self.far_sea,
        });
        passes::scene_pass(
            &mut encoder,
            &SceneTarget {
                output: target,
                msaa_color: (self.msaa > 1).then_some(&targets.color),
                depth: &targets.depth,
                viewport,
            },
            &ScenePipelines {
                mesh: &self.pipelines.mesh,
                sky: &self.pipelines.sky,
                globals: &self.globals_bg,
                globals_only: &self.globals_only_bg,
            },
            &self.objects,
            &scene,
        );
        drop(scene);
        let extra = match ui {
            Some(ui) => passes::ui_pass(
                &mut self.egui,
                &self.device,
                &self.queue,
                &mut encoder,
                target,
                size,
                ui,
            ),
            None => Vec::new(),
        };
        self.queue.submit(extra.into_iter().chain([encoder.finish()]));
    }
}
