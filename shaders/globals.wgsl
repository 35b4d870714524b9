// The per-frame uniform shared by mesh.wgsl and sky.wgsl (gangway-sim); the
// renderer prepends this file to each. Layout matches `Globals` in src/render/gpu.rs.

struct Light {
    position: vec4<f32>,
    // xyz: unit beam axis; w: cos of the outer half-angle
    direction: vec4<f32>,
    // rgb: intensity x exposure; w: cos of the inner half-angle
    color: vec4<f32>,
};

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
    // rgb: sun (or moon) on a surface facing it; w: its disc's brightness
    sun_color: vec4<f32>,
    ambient_sky: vec4<f32>,
    ambient_ground: vec4<f32>,
    // xy: swell direction; z: time, s (the RIPPLES pipeline reads it)
    swell: vec4<f32>,
    // x: lights in use
    light_count: vec4<f32>,
    lights: array<Light, 8>,
};
