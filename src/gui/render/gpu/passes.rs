//! The frame's passes, in order: the shadow map from the sun, the scene (meshes,
//! sea, then the sky where nothing was drawn) into the MSAA target resolved into
//! the output, and the egui panels on top.

use super::uniforms::ObjectSlots;
use super::GpuMesh;

/// One mesh at one object slot.
pub(super) struct Draw<'a> {
    pub slot: usize,
    pub mesh: &'a GpuMesh,
}

fn draw_all(pass: &mut wgpu::RenderPass<'_>, objects: &ObjectSlots, draws: &[Draw<'_>]) {
    for d in draws {
        pass.set_bind_group(1, &objects.bind_group, &[objects.offset(d.slot)]);
        pass.set_vertex_buffer(0, d.mesh.vertices.slice(..));
        pass.set_index_buffer(d.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..d.mesh.count, 0, 0..1);
    }
}

/// Depth from the sun of every draw item (not the sea: it receives shadows only).
pub(super) fn shadow_pass(
    encoder: &mut wgpu::CommandEncoder,
    shadow_map: &wgpu::TextureView,
    pipeline: &wgpu::RenderPipeline,
    globals_only: &wgpu::BindGroup,
    objects: &ObjectSlots,
    draws: &[Draw<'_>],
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("shadow"),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: shadow_map,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        ..Default::default()
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, globals_only, &[]);
    draw_all(&mut pass, objects, draws);
}

/// Where the scene pass draws.
pub(super) struct SceneTarget<'a> {
    /// The output (the window's surface or the offscreen texture).
    pub output: &'a wgpu::TextureView,
    /// The multisampled colour target, resolved into `output` (`None`: draw straight into it).
    pub msaa_color: Option<&'a wgpu::TextureView>,
    pub depth: &'a wgpu::TextureView,
    /// x, y, width, height in pixels.
    pub viewport: [u32; 4],
    /// What the whole target is cleared to first (the panels' ground where
    /// the UI is drawn over it).
    pub clear: wgpu::Color,
}

/// What the scene pass binds.
pub(super) struct ScenePipelines<'a> {
    pub mesh: &'a wgpu::RenderPipeline,
    pub sky: &'a wgpu::RenderPipeline,
    pub globals: &'a wgpu::BindGroup,
    pub globals_only: &'a wgpu::BindGroup,
}

/// The lit meshes and the sea, then the sky behind them.
pub(super) fn scene_pass(
    encoder: &mut wgpu::CommandEncoder,
    target: &SceneTarget<'_>,
    p: &ScenePipelines<'_>,
    objects: &ObjectSlots,
    draws: &[Draw<'_>],
) {
    let clear = wgpu::LoadOp::Clear(target.clear);
    let color = match target.msaa_color {
        Some(ms) => wgpu::RenderPassColorAttachment {
            view: ms,
            depth_slice: None,
            resolve_target: Some(target.output),
            ops: wgpu::Operations {
                load: clear,
                store: wgpu::StoreOp::Discard,
            },
        },
        None => wgpu::RenderPassColorAttachment {
            view: target.output,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: clear,
                store: wgpu::StoreOp::Store,
            },
        },
    };
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("scene"),
        color_attachments: &[Some(color)],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: target.depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }),
        ..Default::default()
    });
    let [vx, vy, vw, vh] = target.viewport;
    pass.set_viewport(vx as f32, vy as f32, vw as f32, vh as f32, 0.0, 1.0);
    pass.set_scissor_rect(vx, vy, vw, vh);
    pass.set_pipeline(p.mesh);
    pass.set_bind_group(0, p.globals, &[]);
    draw_all(&mut pass, objects, draws);
    // the sky last, only where nothing was drawn (depth still at the far plane)
    pass.set_pipeline(p.sky);
    pass.set_bind_group(0, p.globals_only, &[]);
    pass.draw(0..3, 0..1);
}

/// The egui panels over the whole output; returns egui's own command buffers
/// (submitted before the frame's).
pub(super) fn ui_pass(
    egui: &mut egui_wgpu::Renderer,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    encoder: &mut wgpu::CommandEncoder,
    output: &wgpu::TextureView,
    size: (u32, u32),
    mut ui: super::UiPaint<'_>,
) -> Vec<wgpu::CommandBuffer> {
    for (id, deltas) in &ui.textures.set {
        for delta in deltas.iter() {
            egui.update_texture(device, queue, *id, delta);
        }
    }
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: [size.0, size.1],
        pixels_per_point: ui.pixels_per_point,
    };
    let extra = egui.update_buffers(device, queue, encoder, ui.primitives, &screen);
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: output,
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
        egui.render(&mut pass, ui.primitives, &screen);
    }
    for id in &ui.textures.free {
        egui.free_texture(id);
    }
    ui.textures.clear();
    extra
}
