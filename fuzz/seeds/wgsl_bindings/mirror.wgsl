// A polished floor: its own texture blended with the reflection texture, sampled at each
// fragment's projective coordinates.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var reflection_tex: texture_2d<f32>;
@group(0) @binding(2) var screen_sampler: sampler;
@group(0) @binding(3) var<uniform> params: MirrorParams;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var diffuse_map: texture_2d<f32>;
@group(1) @binding(2) var material_sampler: sampler;

struct MirrorParams {
    // How much of the reflection shows, 0..1.
    reflectivity: f32,
}

struct VsIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
}

struct VsOut {
    @builtin(position) position: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) projected: vec4f,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    let world = object.world * vec4f(v.position, 1.0);
    let clip = frame.view_proj * world;
    return VsOut(clip, world.xyz, (object.normal_world * vec4f(v.normal, 0.0)).xyz, v.uv * object.material.z, clip);
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let albedo = textureSample(diffuse_map, material_sampler, in.uv).rgb * object.color.rgb;
    let reflection = textureSample(reflection_tex, screen_sampler, tg_screen_uv(in.projected)).rgb;
    let n = normalize(in.normal);
    var lit = albedo * 0.15;
    for (var i = 0u; i < frame.light_count.x; i++) {
        let l = tg_light_dir(frame.lights[i], in.world);
        lit += albedo * max(dot(n, l.xyz), 0.0) * frame.lights[i].color.rgb * l.w;
    }
    return vec4f(mix(lit, reflection, params.reflectivity), 1.0);
}
