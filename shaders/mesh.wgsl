// Lit, shadowed meshes and the sea surface (gangway-sim).
// Colours are linear; the target is sRGB, so the hardware encodes on write.
// `globals.wgsl` is prepended (the Globals uniform).

struct Object {
    model: mat4x4<f32>,
    normal_matrix: mat4x4<f32>,
    color: vec4<f32>,
    // x: 1 for the sea (water shading), y: 1 to skip the shadow lookup,
    // z: 1 for a lamp (its colour as it is)
    params: vec4<f32>,
};

// Specialised per pipeline (render::gpu::pipelines): the floodlights' sum and
// the water's ripples are folded away where a frame has none.
override LAMPS: bool = true;
override RIPPLES: bool = true;

@group(0) @binding(0) var<uniform> g: Globals;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
@group(1) @binding(0) var<uniform> obj: Object;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs_main(@location(0) pos: vec3<f32>, @location(1) normal: vec3<f32>) -> VsOut {
    var out: VsOut;
    let world = obj.model * vec4<f32>(pos, 1.0);
    out.world = world.xyz;
    out.normal = normalize((obj.normal_matrix * vec4<f32>(normal, 0.0)).xyz);
    out.clip = g.view_proj * world;
    return out;
}

fn shadow_factor(world: vec3<f32>, n_dot_l: f32) -> f32 {
    let p = g.light_view_proj * vec4<f32>(world, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0 || ndc.z > 1.0) {
        return 1.0;
    }
    let bias = 0.0015 + 0.004 * (1.0 - n_dot_l);
    // one linear comparison tap: the sampler's bilinear filter gives 2x2 PCF
    return textureSampleCompareLevel(shadow_map, shadow_sampler, uv, ndc.z - bias);
}

// The floodlights on a surface: E = I cos(incidence) / d^2 inside a beam with a
// smooth edge (the law of render::lighting::illuminance_lux), times exposure.
fn floodlit(world: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    var sum = vec3<f32>(0.0);
    if (!LAMPS) {
        return sum;
    }
    let count = u32(g.light_count.x);
    for (var i = 0u; i < count; i = i + 1u) {
        let lamp = g.lights[i];
        let to_lamp = lamp.position.xyz - world;
        let d2 = max(dot(to_lamp, to_lamp), 1e-4);
        let l = to_lamp * inverseSqrt(d2);
        let cos_beam = dot(lamp.direction.xyz, -l);
        let t = clamp((cos_beam - lamp.direction.w) / max(lamp.color.w - lamp.direction.w, 1e-6), 0.0, 1.0);
        let beam = t * t * (3.0 - 2.0 * t);
        sum += lamp.color.rgb * (beam * max(dot(n, l), 0.0) / d2);
    }
    return sum;
}

// Wind ripples riding on the model's waves, their crests across the swell
// direction and moving with it (normals only: the elevation stays the model's).
fn ripple_normal(world: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    if (!RIPPLES) {
        return n;
    }
    let d = g.swell.xy;
    let across = vec2<f32>(-d.y, d.x);
    let s = dot(world.xy, d);
    let u = dot(world.xy, across);
    let t = g.swell.z;
    // a 4.2 m wind sea at its deep-water speed (c = sqrt(g L / 2 pi) = 2.56 m/s),
    // its crests bent a little along them; faded with distance before it aliases
    let k = 6.2831853 / 4.2;
    let fade = exp(-length(g.eye.xyz - world) / 70.0);
    let slope = fade * 0.11 * cos(k * (s - 2.56 * t) + 0.35 * sin(0.21 * u));
    return normalize(n - vec3<f32>(d * slope, 0.0));
}

@fragment
fn fs_main(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let l = g.sun_dir.xyz;
    let v = normalize(g.eye.xyz - in.world);
    let n_dot_l = max(dot(n, l), 0.0);
    var lit = 1.0;
    if (obj.params.y < 0.5) {
        lit = shadow_factor(in.world, n_dot_l);
    }
    // the sun's display colour; highlights scale with it against the day's 1.7
    let sun = g.sun_color.rgb;
    // hemisphere ambient: sky from above, sea bounce from below
    let ambient = mix(g.ambient_ground.rgb, g.ambient_sky.rgb, n.z * 0.5 + 0.5);
    var base = obj.color.rgb;
    var color: vec3<f32>;
    if (obj.params.x > 0.5) {
        n = ripple_normal(in.world, n);
        // water: diffuse body colour, Fresnel sky reflection, sun glint
        let fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
        let r = reflect(-v, n);
        let sky = mix(g.fog.rgb, g.sky_top.rgb, clamp(r.z * 2.0, 0.0, 1.0));
        let h = normalize(l + v);
        let glint = pow(max(dot(n, h), 0.0), 180.0) * 3.0 * lit * sun / 1.7;
        let lamps = floodlit(in.world, n);
        color = base * (ambient + sun * n_dot_l * 0.35 * lit + lamps) * (1.0 - fresnel) + sky * fresnel + glint;
    } else if (obj.params.z > 0.5) {
        // a lamp lit from inside, brightest where it faces the eye
        color = base * (0.8 + 0.4 * max(dot(n, v), 0.0));
    } else {
        let h = normalize(l + v);
        let spec = pow(max(dot(n, h), 0.0), 48.0) * 0.25 * lit * n_dot_l * sun / 1.7;
        color = base * (ambient + sun * n_dot_l * lit + floodlit(in.world, n)) + spec;
    }
    // aerial perspective: exponential fog towards the horizon colour
    let dist = length(g.eye.xyz - in.world);
    let fog = 1.0 - exp(-dist * g.fog.w);
    color = mix(color, g.fog.rgb, clamp(fog, 0.0, 1.0));
    // a gentle tone map keeps the sunlit yellow from clipping
    color = color / (1.0 + 0.15 * color);
    return vec4<f32>(color, 1.0);
}

// Depth only, from the sun.
@vertex
fn vs_shadow(@location(0) pos: vec3<f32>, @location(1) normal: vec3<f32>) -> @builtin(position) vec4<f32> {
    return g.light_view_proj * (obj.model * vec4<f32>(pos, 1.0));
}
