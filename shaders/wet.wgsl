// A wet surface's reflection over what is already drawn of it: the reflection texture at each
// fragment's projective coordinates, rippled a little by a normal map, weighted by Schlick's
// Fresnel (a wet floor mirrors most at grazing angles) and blended over the lit surface.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var reflection_tex: texture_2d<f32>;
@group(0) @binding(2) var screen_sampler: sampler;
@group(0) @binding(3) var<uniform> params: WetParams;
@group(0) @binding(4) var normal_map: texture_2d<f32>;
@group(0) @binding(5) var tiling_sampler: sampler;
@group(1) @binding(0) var<uniform> object: TgObject;

struct WetParams {
    // Reflectance at normal incidence and at most, 0..1.
    f0: f32,
    wetness: f32,
    // How far the normal map pushes the reflection's coordinates.
    ripple_scale: f32,
}

// The vertex stage (`VsIn`, `VsOut`, `vs_main`), shared by the passes that sample pictures of
// the scene at projective coordinates.
#import "modules/projected.wgsl"

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let ripple = (textureSample(normal_map, tiling_sampler, in.uv).xy * 2.0 - 1.0) * params.ripple_scale;
    let reflection = textureSample(reflection_tex, screen_sampler, tg_screen_uv(in.projected) + ripple).rgb;
    let n = normalize(in.normal);
    let v = normalize(frame.camera_pos.xyz - in.world);
    let f = params.f0 + (1.0 - params.f0) * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    return vec4f(reflection, clamp(f * params.wetness, 0.0, 1.0));
}
