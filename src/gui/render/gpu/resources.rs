//! The renderer's GPU resources, made once or when the size changes: the
//! globals' binding, the render targets, the meshes' buffers, the shadow map
//! and the sea's meshes.

use super::*;

pub(super) fn globals_binding(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    shadow_view: &wgpu::TextureView,
    shadow_sampler: &wgpu::Sampler,
) -> GlobalsBinding {
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("globals"),
        size: std::mem::size_of::<Globals>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let with_shadow = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("globals"),
        layout: &pipelines.globals_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(shadow_view),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(shadow_sampler),
            },
        ],
    });
    let alone = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("globals only"),
        layout: &pipelines.globals_only_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    });
    GlobalsBinding {
        buffer,
        with_shadow,
        alone,
    }
}

/// A render target texture of `size` with `samples` per pixel.
pub(super) fn target_view(
    device: &wgpu::Device,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    samples: u32,
    usage: wgpu::TextureUsages,
    label: &str,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | usage,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

pub(super) fn upload(device: &wgpu::Device, m: &Mesh, usage: wgpu::BufferUsages) -> GpuMesh {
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
pub(super) fn shadow_map(device: &wgpu::Device) -> (wgpu::TextureView, wgpu::Sampler) {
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
pub(super) fn sea_meshes(device: &wgpu::Device, sea: &SeaGrid) -> (GpuMesh, GpuMesh) {
    let n = sea.n * sea.n;
    let grid = Mesh {
        positions: vec![[0.0; 3]; n],
        normals: vec![[0.0, 0.0, 1.0]; n],
        indices: sea.indices.clone(),
    };
    // a square ring at still-water level from just inside the grid's edge (where
    // the grid's waves have faded out) to far beyond the horizon; the grid's
    // centre moves it (its object's placement)
    let z = STILL_WATER_Z_M as f32;
    let (a, r) = (
        0.5 * sea.extent_m as f32 * (1.0 - 1.5 / (sea.n as f32 - 1.0)),
        20_000.0f32,
    );
    let far = Mesh {
        positions: vec![
            [-a, -a, z],
            [a, -a, z],
            [a, a, z],
            [-a, a, z],
            [-r, -r, z],
            [r, -r, z],
            [r, r, z],
            [-r, r, z],
        ],
        normals: vec![[0.0, 0.0, 1.0]; 8],
        indices: vec![0, 4, 5, 0, 5, 1, 1, 5, 6, 1, 6, 2, 2, 6, 7, 2, 7, 3, 3, 7, 4, 3, 4, 0],
    };
    (
        upload(device, &grid, wgpu::BufferUsages::COPY_DST),
        upload(device, &far, wgpu::BufferUsages::empty()),
    )
}
