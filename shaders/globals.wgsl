// The per-frame uniform shared by mesh.wgsl and sky.wgsl (gangway-sim); the
// renderer prepends this file to each. Layout matches `Globals` in src/render/gpu.rs.

struct Globals {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz: unit vector towards the sun; w: shadow map texel size
    sun_dir: vec4<f32>,
    // rgb: fog / horizon colour; w: fog density (1/m)
    fog: vec4<f32>,
    sky_top: vec4<f32>,
};
