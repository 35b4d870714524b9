//! The render pipelines and their bind-group layouts: the lit meshes and water
//! (`shaders/mesh.wgsl`), the shadow map from the sun (same shader, depth only)
//! and the sky (`shaders/sky.wgsl`, drawn where nothing else was).

use super::uniforms::Vertex;
use super::DEPTH;

pub(super) struct Pipelines {
    pub mesh: wgpu::RenderPipeline,
    pub shadow: wgpu::RenderPipeline,
    pub sky: wgpu::RenderPipeline,
    /// Globals, shadow map and its sampler (the mesh pass).
    pub globals_layout: wgpu::BindGroupLayout,
    /// The globals alone (the shadow and sky passes sample no shadow map).
    pub globals_only_layout: wgpu::BindGroupLayout,
    /// One object, at a dynamic offset.
    pub object_layout: wgpu::BindGroupLayout,
}

fn shader(device: &wgpu::Device, label: &str, body: &str) -> wgpu::ShaderModule {
    let globals = include_str!("../../../shaders/globals.wgsl");
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(format!("{globals}{body}").into()),
    })
}

fn uniform(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

fn depth(write: bool, compare: wgpu::CompareFunction, bias: wgpu::DepthBiasState) -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: DEPTH,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: Default::default(),
        bias,
    })
}

fn layout(device: &wgpu::Device, label: &str, groups: &[&wgpu::BindGroupLayout]) -> wgpu::PipelineLayout {
    let groups: Vec<Option<&wgpu::BindGroupLayout>> = groups.iter().map(|g| Some(*g)).collect();
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &groups,
        immediate_size: 0,
    })
}

/// One pipeline's description.
struct Spec<'a> {
    label: &'a str,
    layout: &'a wgpu::PipelineLayout,
    module: &'a wgpu::ShaderModule,
    vertex_entry: &'a str,
    /// `None`: depth only.
    fragment_entry: Option<&'a str>,
    /// `None`: no vertex buffer (the sky's full-screen triangle).
    vertex_layout: Option<wgpu::VertexBufferLayout<'a>>,
    primitive: wgpu::PrimitiveState,
    depth: Option<wgpu::DepthStencilState>,
    multisample: wgpu::MultisampleState,
    targets: &'a [Option<wgpu::ColorTargetState>],
}

fn pipeline(device: &wgpu::Device, spec: &Spec<'_>) -> wgpu::RenderPipeline {
    let buffers: Vec<Option<wgpu::VertexBufferLayout>> = spec.vertex_layout.iter().cloned().map(Some).collect();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(spec.layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some(spec.vertex_entry),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: spec.primitive,
        depth_stencil: spec.depth.clone(),
        multisample: spec.multisample,
        fragment: spec.fragment_entry.map(|entry| wgpu::FragmentState {
            module: spec.module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            targets: spec.targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl Pipelines {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, msaa: u32) -> Self {
        let mesh_shader = shader(device, "mesh.wgsl", include_str!("../../../shaders/mesh.wgsl"));
        let sky_shader = shader(device, "sky.wgsl", include_str!("../../../shaders/sky.wgsl"));
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[
                uniform(0, false),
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
            entries: &[uniform(0, false)],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[uniform(0, true)],
        });
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
        };
        let primitive = wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        };
        let color_targets = [Some(wgpu::ColorTargetState {
            format,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let multisample = wgpu::MultisampleState {
            count: msaa,
            ..Default::default()
        };
        let mesh = pipeline(
            device,
            &Spec {
                label: "mesh",
                layout: &layout(device, "mesh", &[&globals_layout, &object_layout]),
                module: &mesh_shader,
                vertex_entry: "vs_main",
                fragment_entry: Some("fs_main"),
                vertex_layout: Some(vertex_layout.clone()),
                primitive,
                depth: depth(true, wgpu::CompareFunction::Less, Default::default()),
                multisample,
                targets: &color_targets,
            },
        );
        // depth bias against shadow acne on the lit faces
        let shadow_bias = wgpu::DepthBiasState {
            constant: 2,
            slope_scale: 2.0,
            clamp: 0.0,
        };
        let shadow = pipeline(
            device,
            &Spec {
                label: "shadow",
                layout: &layout(device, "shadow", &[&globals_only_layout, &object_layout]),
                module: &mesh_shader,
                vertex_entry: "vs_shadow",
                fragment_entry: None,
                vertex_layout: Some(vertex_layout),
                primitive,
                depth: depth(true, wgpu::CompareFunction::Less, shadow_bias),
                multisample: Default::default(),
                targets: &[],
            },
        );
        let sky = pipeline(
            device,
            &Spec {
                label: "sky",
                layout: &layout(device, "sky", &[&globals_only_layout]),
                module: &sky_shader,
                vertex_entry: "vs_main",
                fragment_entry: Some("fs_main"),
                vertex_layout: None,
                primitive: Default::default(),
                depth: depth(false, wgpu::CompareFunction::LessEqual, Default::default()),
                multisample,
                targets: &color_targets,
            },
        );
        Self {
            mesh,
            shadow,
            sky,
            globals_layout,
            globals_only_layout,
            object_layout,
        }
    }
}
