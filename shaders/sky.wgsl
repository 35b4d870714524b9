// Sky: a full-screen triangle, coloured by the view ray's elevation (gangway-sim).
// `globals.wgsl` is prepended (the Globals uniform).

@group(0) @binding(0) var<uniform> g: Globals;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    let ndc = uv * 2.0 - 1.0;
    var out: VsOut;
    out.clip = vec4<f32>(ndc, 1.0, 1.0);
    out.ndc = ndc;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let far = g.inv_view_proj * vec4<f32>(in.ndc, 1.0, 1.0);
    let near = g.inv_view_proj * vec4<f32>(in.ndc, 0.0, 1.0);
    let dir = normalize(far.xyz / far.w - near.xyz / near.w);
    let up = clamp(dir.z, -1.0, 1.0);
    var color = mix(g.fog.rgb, g.sky_top.rgb, pow(clamp(up, 0.0, 1.0), 0.45));
    if (up < 0.0) {
        // below the horizon (beyond the sea's far edge): deep water fading to the haze
        color = mix(g.fog.rgb, vec3<f32>(0.02, 0.07, 0.12), clamp(-up * 6.0, 0.0, 1.0));
    }
    // in rain or fog the whole sky goes to the haze's colour (clear air: 0.0022/m)
    color = mix(color, g.fog.rgb, clamp((g.fog.w - 0.0022) / 0.02, 0.0, 1.0));
    let disc = pow(max(dot(dir, g.sun_dir.xyz), 0.0), 800.0) * g.sun_color.w;
    color += normalize(g.sun_color.rgb + vec3<f32>(1e-6)) * 1.7 * disc;
    color = color / (1.0 + 0.15 * color);
    return vec4<f32>(color, 1.0);
}
