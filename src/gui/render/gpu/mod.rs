//! The wgpu renderer: a shadow pass from the sun, the sky, the lit meshes and the
//! sea with 4× MSAA (or none), resolved into the target, then the egui panels on top.
//! The same code draws into the window's surface and into an offscreen texture.
//!
//! `uniforms.rs` holds what the shaders read, `pipelines.rs` builds the
//! pipelines, `passes.rs` records the passes; this file owns the GPU resources
//! and puts a frame together.

mod passes;
mod pipelines;
mod resources;
mod uniforms;
use resources::*;

use super::camera::{orthographic_zo, Camera};
use super::frame::{DrawItem, SceneGeometry, SeaGrid, STILL_WATER_Z_M};
use super::lighting::Lighting;
use super::mesh::Mesh;
use glam::{Mat4, Vec3, Vec4};
use passes::{Draw, ScenePipelines, SceneTarget};
use pipelines::Pipelines;
use uniforms::{vertices, Globals, Light, Object, ObjectSlots, MAX_LAMPS};
use wgpu::util::DeviceExt;

/// Samples per pixel of the 3-D pass by default (1 or 4 are supported).
pub const MSAA: u32 = 4;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Shadow map side, texels (70 m × 70 m: 7 cm a texel, enough for the booms).
const SHADOW_SIZE: u32 = 1024;
/// Object slots allocated at first (the built-in scene draws about 40).
const INITIAL_OBJECT_SLOTS: u64 = 64;

const SEA_BLUE: [f32; 4] = [0.015, 0.09, 0.13, 1.0];

fn scene_pipelines<'a>(p: &'a Pipelines, lamps: bool, ripples: bool, g: &'a GlobalsBinding) -> ScenePipelines<'a> {
    ScenePipelines {
        mesh: p.mesh(lamps, ripples),
        sky: &p.sky,
        globals: &g.with_shadow,
        globals_only: &g.alone,
    }
}

/// A globals buffer and its two bind groups (with and without the shadow map).
struct GlobalsBinding {
    buffer: wgpu::Buffer,
    with_shadow: wgpu::BindGroup,
    alone: wgpu::BindGroup,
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

impl InsetTarget {
    fn views(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        msaa: u32,
        size: (u32, u32),
    ) -> (wgpu::TextureView, wgpu::TextureView, wgpu::TextureView) {
        (
            target_view(device, size, format, 1, wgpu::TextureUsages::TEXTURE_BINDING, "inset"),
            target_view(device, size, format, msaa, wgpu::TextureUsages::empty(), "inset msaa"),
            target_view(device, size, DEPTH, msaa, wgpu::TextureUsages::empty(), "inset depth"),
        )
    }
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
    pub lighting: &'a Lighting,
    /// Where the sea grid is centred (x, y), m: the open sea beyond it is a ring around it.
    pub sea_centre: [f32; 2],
    /// A second view, drawn into its own image (the panels show it): the CCTV
    /// inset's camera and the image's width and height, pixels.
    pub inset: Option<(Camera, (u32, u32))>,
}

/// egui's output for this frame.
pub struct UiPaint<'a> {
    pub primitives: &'a [egui::ClippedPrimitive],
    /// Texture changes, applied and then cleared by the renderer.
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
    /// The panels' ground (`ui::backdrop`): the target is cleared to it, and
    /// the panels are drawn without a fill of their own.
    pub backdrop: egui::Color32,
}

pub struct Renderer {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub format: wgpu::TextureFormat,
    msaa: u32,
    pipelines: Pipelines,
    /// The frame's globals (camera, light) for the main view and for the inset's camera.
    globals: GlobalsBinding,
    inset_globals: GlobalsBinding,
    objects: ObjectSlots,
    meshes: Vec<GpuMesh>,
    sea: GpuMesh,
    far_sea: GpuMesh,
    shadow_view: wgpu::TextureView,
    targets: Option<Targets>,
    /// The CCTV inset's own image, shown by the panels (an egui texture).
    inset: InsetTarget,
    pub egui: egui_wgpu::Renderer,
}

/// The inset's targets: its image (resolved, sampled by egui), the
/// multisampled colour and the depth, all of the inset's size.
struct InsetTarget {
    size: (u32, u32),
    image: wgpu::TextureView,
    msaa_color: wgpu::TextureView,
    depth: wgpu::TextureView,
    texture_id: egui::TextureId,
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
        let (shadow_view, shadow_sampler) = shadow_map(&device);
        let globals = globals_binding(&device, &pipelines, &shadow_view, &shadow_sampler);
        let inset_globals = globals_binding(&device, &pipelines, &shadow_view, &shadow_sampler);
        let meshes = geometry
            .meshes
            .iter()
            .map(|m| upload(&device, m, wgpu::BufferUsages::empty()))
            .collect();
        let (sea_gpu, far_sea) = sea_meshes(&device, sea);
        let objects = ObjectSlots::new(&device, &pipelines.object_layout, INITIAL_OBJECT_SLOTS);
        let mut egui = egui_wgpu::Renderer::new(
            &device,
            format,
            egui_wgpu::RendererOptions {
                msaa_samples: 1,
                depth_stencil_format: None,
                dithering: false,
                predictable_texture_filtering: true,
            },
        );
        let inset = {
            let size = (16, 9);
            let (image, msaa_color, depth) = InsetTarget::views(&device, format, msaa, size);
            let texture_id = egui.register_native_texture(&device, &image, wgpu::FilterMode::Linear);
            InsetTarget {
                size,
                image,
                msaa_color,
                depth,
                texture_id,
            }
        };
        Self {
            device,
            queue,
            format,
            msaa,
            pipelines,
            globals,
            inset_globals,
            objects,
            meshes,
            sea: sea_gpu,
            far_sea,
            shadow_view,
            targets: None,
            inset,
            egui,
        }
    }

    fn ensure_targets(&mut self, size: (u32, u32)) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let make = |format, label| {
            target_view(
                &self.device,
                size,
                format,
                self.msaa,
                wgpu::TextureUsages::empty(),
                label,
            )
        };
        self.targets = Some(Targets {
            size,
            color: make(self.format, "msaa colour"),
            depth: make(DEPTH, "depth"),
        });
    }

    /// The egui texture the CCTV inset is drawn into (show it with `egui::Image`).
    pub fn inset_texture(&self) -> egui::TextureId {
        self.inset.texture_id
    }

    fn ensure_inset(&mut self, size: (u32, u32)) {
        if self.inset.size == size {
            return;
        }
        let (image, msaa_color, depth) = InsetTarget::views(&self.device, self.format, self.msaa, size);
        self.egui.update_egui_texture_from_wgpu_texture(
            &self.device,
            &image,
            wgpu::FilterMode::Linear,
            self.inset.texture_id,
        );
        self.inset = InsetTarget {
            size,
            image,
            msaa_color,
            depth,
            texture_id: self.inset.texture_id,
        };
    }

    /// The frame's globals: the camera for a view of `aspect`, the sun's shadow
    /// camera over `frame.shadow_centre`.
    fn globals(frame: &FrameInput, camera: &Camera, aspect: f32) -> Globals {
        let vp = camera.view_projection(aspect);
        let l = frame.lighting;
        let sky = &l.sky;
        let sun = sky.sun_dir;
        let c = frame.shadow_centre;
        let light_view = Mat4::look_at_rh(c + sun * 200.0, c, Vec3::Z);
        let light_vp = orthographic_zo(70.0, 70.0, 1.0, 500.0) * light_view;
        let inv = if vp.determinant().abs() > 0.0 {
            vp.inverse()
        } else {
            Mat4::IDENTITY
        };
        let e = sky.exposure;
        let mut lights = [Light::default(); MAX_LAMPS];
        for (slot, lamp) in lights.iter_mut().zip(&l.lamps) {
            let p = lamp.position;
            let d = lamp.direction;
            let i = lamp.intensity_cd as f32 * e;
            *slot = Light {
                position: Vec4::new(p.x as f32, p.y as f32, p.z as f32, 1.0),
                direction: Vec4::new(d.x as f32, d.y as f32, d.z as f32, lamp.cos_outer as f32),
                // warm white LED floodlights
                color: Vec4::new(i, i * 0.93, i * 0.82, lamp.cos_inner as f32),
            };
        }
        let swell = l.swell_dir.map_or(Vec4::ZERO, |[x, y]| Vec4::new(x, y, l.time_s, 0.0));
        Globals {
            view_proj: vp,
            light_view_proj: light_vp,
            inv_view_proj: inv,
            eye: camera.eye.extend(1.0),
            sun_dir: sun.extend(1.0 / SHADOW_SIZE as f32),
            fog: sky.horizon_rgb.extend(l.fog_density_per_m),
            sky_top: sky.zenith_rgb.extend(1.0),
            sun_color: (sky.sun_rgb * sky.sun_lux * e).extend(sky.disc),
            ambient_sky: (sky.sky_ambient_lux * e).extend(0.0),
            ambient_ground: (sky.ground_ambient_lux * e).extend(0.0),
            swell,
            light_count: Vec4::new(l.lamps.len().min(MAX_LAMPS) as f32, 0.0, 0.0, 0.0),
            lights,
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
        let globals = Self::globals(frame, &frame.camera, viewport[2] as f32 / viewport[3] as f32);
        self.queue
            .write_buffer(&self.globals.buffer, 0, bytemuck::bytes_of(&globals));
        let inset = frame
            .inset
            .map(|(camera, (w, h))| (camera, (w.clamp(1, 4096), h.clamp(1, 4096))));
        if let Some((camera, inset_size)) = &inset {
            self.ensure_inset(*inset_size);
            let g = Self::globals(frame, camera, inset_size.0 as f32 / inset_size.1 as f32);
            self.queue
                .write_buffer(&self.inset_globals.buffer, 0, bytemuck::bytes_of(&g));
        }
        // objects: the draw items, then the sea grid, then the far sea
        let mut objects: Vec<Object> = frame
            .items
            .iter()
            .map(|item| Object::shaded(item.world_from_mesh, item.rgba, false, item.emissive))
            .collect();
        let sea_slot = objects.len();
        objects.push(Object::new(Mat4::IDENTITY, SEA_BLUE, true));
        let [cx, cy] = frame.sea_centre;
        objects.push(Object::new(
            Mat4::from_translation(Vec3::new(cx, cy, 0.0)),
            SEA_BLUE,
            true,
        ));
        self.objects
            .write(&self.device, &self.queue, &self.pipelines.object_layout, &objects);
        if !frame.sea_positions.is_empty() {
            let v = vertices(frame.sea_positions, frame.sea_normals);
            self.queue.write_buffer(&self.sea.vertices, 0, bytemuck::cast_slice(&v));
        }
        // nearest first, so that the depth test spares the shading of what lies
        // behind (the scene is opaque: the order changes no pixel's colour)
        let eye = frame.camera.eye;
        let mut order: Vec<(f32, usize)> = frame
            .items
            .iter()
            .enumerate()
            .map(|(slot, item)| (item.world_from_mesh.w_axis.truncate().distance_squared(eye), slot))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let items: Vec<Draw> = order
            .into_iter()
            .map(|(_, slot)| Draw {
                slot,
                mesh: &self.meshes[frame.items[slot].mesh],
            })
            .collect();
        let mut encoder = self.device.create_command_encoder(&Default::default());
        passes::shadow_pass(
            &mut encoder,
            &self.shadow_view,
            &self.pipelines.shadow,
            &self.globals.alone,
            &self.objects,
            &items,
        );
        let (lamps, ripples) = (!frame.lighting.lamps.is_empty(), frame.lighting.swell_dir.is_some());
        self.pipelines.prepare_mesh(&self.device, lamps, ripples);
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
        // the inset first, into its own image (the panels show it)
        if let Some((_, (w, h))) = inset {
            let t = &self.inset;
            passes::scene_pass(
                &mut encoder,
                &SceneTarget {
                    output: &t.image,
                    msaa_color: (self.msaa > 1).then_some(&t.msaa_color),
                    depth: &t.depth,
                    viewport: [0, 0, w, h],
                    clear: wgpu::Color::BLACK,
                },
                &scene_pipelines(&self.pipelines, lamps, ripples, &self.inset_globals),
                &self.objects,
                &scene,
            );
        }
        passes::scene_pass(
            &mut encoder,
            &SceneTarget {
                output: target,
                msaa_color: (self.msaa > 1).then_some(&targets.color),
                depth: &targets.depth,
                viewport,
                clear: ui
                    .as_ref()
                    .map_or(wgpu::Color::BLACK, |u| clear_colour(u.backdrop, self.format)),
            },
            &scene_pipelines(&self.pipelines, lamps, ripples, &self.globals),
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

/// `colour` (egui's sRGB-encoded bytes) as the clear value of a target of
/// `format`: linear for an sRGB format (the hardware encodes it on write), the
/// encoded values as they are for a plain one.
fn clear_colour(colour: egui::Color32, format: wgpu::TextureFormat) -> wgpu::Color {
    let [r, g, b, a] = if format.is_srgb() {
        egui::Rgba::from(colour).to_array()
    } else {
        colour.to_normalized_gamma_f32()
    };
    wgpu::Color {
        r: r as f64,
        g: g as f64,
        b: b as f64,
        a: a as f64,
    }
}
