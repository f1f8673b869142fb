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

// The vertex stage (`VsIn`, `VsOut`, `vs_main`), shared by the passes that sample pictures of
// the scene at projective coordinates.
#import "modules/projected.wgsl"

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
