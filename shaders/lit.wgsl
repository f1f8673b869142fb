// Lit, textured objects (the report's LitTex): diffuse and specular maps, every light of the
// frame, and the frame's clip plane (hardware clip distances where the adapter has them, a
// discard otherwise).
#ifdef CLIP_DISTANCES
enable clip_distances;
#endif

@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var diffuse_map: texture_2d<f32>;
@group(1) @binding(2) var specular_map: texture_2d<f32>;
@group(1) @binding(3) var material_sampler: sampler;
#ifdef SHADOWS
// Every directional and spot light view's shadow map, one layer per `TgShadows` matrix (a
// caster's cascade i is layer index.x + i), sampled with a comparison sampler.
@group(0) @binding(10) var shadow_map: texture_depth_2d_array;
#endif
#ifdef SHADOW_CUBE
// A point light's cube shadow map.
@group(0) @binding(12) var shadow_cube: texture_depth_cube;
#endif
#ifdef SHADOWS
@group(0) @binding(11) var shadow_sampler: sampler_comparison;
#else
#ifdef SHADOW_CUBE
@group(0) @binding(11) var shadow_sampler: sampler_comparison;
#endif
#endif

struct VsIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
}

struct VsOut {
    @builtin(position) clip: vec4f,
#ifdef CLIP_DISTANCES
    @builtin(clip_distances) clip_distances: array<f32, 1>,
#endif
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) plane_distance: f32,
}

// The fragment stage sees the same varyings, without the clip distances.
struct FsIn {
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) plane_distance: f32,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    let world = object.world * vec4f(v.position, 1.0);
    var out: VsOut;
    out.clip = frame.view_proj * world;
    out.world = world.xyz;
    out.normal = (object.normal_world * vec4f(v.normal, 0.0)).xyz;
    out.uv = v.uv * object.material.z;
    out.plane_distance = tg_plane_distance(frame.clip_plane, world.xyz);
#ifdef CLIP_DISTANCES
    out.clip_distances[0] = out.plane_distance;
#endif
    return out;
}

// `shadow(light, p, n)`: how much of a light reaches a point, through its light views.
#import "modules/shadow.wgsl"

@fragment
fn fs_main(in: FsIn) -> @location(0) vec4f {
    // Sample first: derivatives need uniform control flow, and the discard below is not.
    let albedo = textureSample(diffuse_map, material_sampler, in.uv) * object.color;
    let spec_mask = textureSample(specular_map, material_sampler, in.uv).r;
#ifndef CLIP_DISTANCES
    if in.plane_distance < 0.0 {
        discard;
    }
#endif
    let n = normalize(in.normal);
    let v = normalize(frame.camera_pos.xyz - in.world);
    var color = albedo.rgb * (vec3f(0.16, 0.18, 0.22) + object.material.w);
    for (var i = 0u; i < frame.light_count.x; i++) {
        let light = frame.lights[i];
        let l = tg_light_dir(light, in.world);
        let ndl = max(dot(n, l.xyz), 0.0);
        let h = normalize(l.xyz + v);
        let spec = pow(max(dot(n, h), 0.0), object.material.x) * object.material.y * spec_mask * select(0.0, 1.0, ndl > 0.0);
        color += (albedo.rgb * ndl + vec3f(spec)) * light.color.rgb * l.w * shadow(i, in.world, n);
    }
    return vec4f(color, 1.0);
}
