//! The render pipelines and their bind-group layouts: the lit meshes and water
//! (`shaders/mesh.wgsl`), the shadow map from the sun (same shader, depth only)
//! and the sky (`shaders/sky.wgsl`, drawn where nothing else was).

use super::uniforms::Vertex;
use super::DEPTH;

pub(super) struct Pipelines {
    /// The mesh pipeline specialised for (floodlights, ripples): `mesh.wgsl`'s
    /// override constants `LAMPS` and `RIPPLES` fold the unused code away, which
    /// a software rasteriser would otherwise run for every pixel (measured on
    /// lavapipe: 2 FPS of 13). Made when first needed.
    mesh: [Option<wgpu::RenderPipeline>; 4],
    mesh_layout: wgpu::PipelineLayout,
    mesh_shader: wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    msaa: u32,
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
    let globals = include_str!("../../../../shaders/globals.wgsl");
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
    /// Values of the shader's override constants.
    constants: &'a [(&'a str, f64)],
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
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.constants,
                ..Default::default()
            },
            targets: spec.targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &VERTEX_ATTRIBUTES,
    }
}

/// Two-sided: the shader turns a back face's normal to the viewer.
const PRIMITIVE: wgpu::PrimitiveState = wgpu::PrimitiveState {
    topology: wgpu::PrimitiveTopology::TriangleList,
    strip_index_format: None,
    front_face: wgpu::FrontFace::Ccw,
    cull_mode: None,
    unclipped_depth: false,
    polygon_mode: wgpu::PolygonMode::Fill,
    conservative: false,
};

fn color_targets(format: wgpu::TextureFormat) -> [Option<wgpu::ColorTargetState>; 1] {
    [Some(wgpu::ColorTargetState {
        format,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    })]
}

fn mesh_variant(lamps: bool, ripples: bool) -> usize {
    usize::from(lamps) | (usize::from(ripples) << 1)
}

impl Pipelines {
    /// The mesh pipeline with the floodlights summed (`lamps`) and the water's
    /// ripples drawn (`ripples`), made on first use.
    pub fn prepare_mesh(&mut self, device: &wgpu::Device, lamps: bool, ripples: bool) {
        let k = mesh_variant(lamps, ripples);
        let (layout, module, format, msaa) = (&self.mesh_layout, &self.mesh_shader, self.format, self.msaa);
        self.mesh[k].get_or_insert_with(|| {
            let constants = [
                ("LAMPS", f64::from(u8::from(lamps))),
                ("RIPPLES", f64::from(u8::from(ripples))),
            ];
            pipeline(
                device,
                &Spec {
                    label: "mesh",
                    layout,
                    module,
                    vertex_entry: "vs_main",
                    fragment_entry: Some("fs_main"),
                    vertex_layout: Some(vertex_layout()),
                    constants: &constants,
                    primitive: PRIMITIVE,
                    depth: depth(true, wgpu::CompareFunction::Less, Default::default()),
                    multisample: wgpu::MultisampleState {
                        count: msaa,
                        ..Default::default()
                    },
                    targets: &color_targets(format),
                },
            )
        });
    }

    /// The mesh pipeline [`Self::prepare_mesh`] made.
    pub fn mesh(&self, lamps: bool, ripples: bool) -> &wgpu::RenderPipeline {
        self.mesh[mesh_variant(lamps, ripples)]
            .as_ref()
            .expect("prepare_mesh runs before the pass")
    }

    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, msaa: u32) -> Self {
        let mesh_shader = shader(device, "mesh.wgsl", include_str!("../../../../shaders/mesh.wgsl"));
        let sky_shader = shader(device, "sky.wgsl", include_str!("../../../../shaders/sky.wgsl"));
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
        let vertex_layout = vertex_layout();
        let primitive = PRIMITIVE;
        let color_targets = color_targets(format);
        let multisample = wgpu::MultisampleState {
            count: msaa,
            ..Default::default()
        };
        let mesh_layout = layout(device, "mesh", &[&globals_layout, &object_layout]);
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
                constants: &[],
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
                constants: &[],
                primitive: Default::default(),
                depth: depth(false, wgpu::CompareFunction::LessEqual, Default::default()),
                multisample,
                targets: &color_targets,
            },
        );
        Self {
            mesh: Default::default(),
            mesh_layout,
            mesh_shader,
            format,
            msaa,
            shadow,
            sky,
            globals_layout,
            globals_only_layout,
            object_layout,
        }
    }
}
