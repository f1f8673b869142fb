// The water composite: a plane with a scrolling normal map that distorts the reflection and
// refraction textures, sampled at the projective coordinates of each fragment.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var<uniform> params: WaterParams;
@group(0) @binding(2) var reflection_tex: texture_2d<f32>;
@group(0) @binding(3) var refraction_tex: texture_2d<f32>;
@group(0) @binding(4) var refraction_depth: texture_depth_2d;
@group(0) @binding(5) var normal_map: texture_2d<f32>;
@group(0) @binding(6) var screen_sampler: sampler;
@group(0) @binding(7) var tiling_sampler: sampler;
@group(1) @binding(0) var<uniform> object: TgObject;

// Every member is a named parameter of the graph's water pass.
struct WaterParams {
    // Texture coordinates move by `scroll_dir` once every `scroll_period` seconds.
    scroll_dir: vec2f,
    scroll_period: f32,
    // How far the normal map pushes the texture coordinates.
    ripple_scale: f32,
    // Added to the refraction colour.
    tint: vec3f,
    // The weight of refraction in the fixed blend (the report's lerp).
    refraction_weight: f32,
    // 1: Schlick Fresnel instead of the fixed weight.
    fresnel: u32,
    // Reflectance at normal incidence, for Fresnel.
    f0: f32,
    // 1: a sun highlight from the first light, on the normal-mapped surface.
    sun_specular: u32,
    sun_shininess: f32,
    // World depth over which the water fades in at the shore; 0 turns soft shores off.
    shore_softness: f32,
    // 1: fall back to the undistorted coordinate where the distorted one lands in front of
    // the water or on nothing.
    depth_check: u32,
    // How strongly the normal map bends the normal for lighting and Fresnel.
    normal_strength: f32,
    // Deep water fades the refraction toward `deep_color`, by 63% every `clarity` units of
    // depth below the surface; a clarity of 0 turns it off.
    deep_color: vec3f,
    clarity: f32,
}

// The vertex stage (`VsIn`, `VsOut`, `vs_main`), shared by the passes that sample pictures of
// the scene at projective coordinates.
#import "modules/projected.wgsl"

// Reading the refraction's depth needs DEPTH_LOAD (not on GL); without it the soft shore,
// the depth re-check and the absorption are off and the rest of the water stays.
#ifdef DEPTH_LOAD
const HAVE_DEPTH: bool = true;
fn scene_depth(uv: vec2f) -> f32 {
    let size = vec2f(textureDimensions(refraction_depth));
    let texel = clamp(vec2i(uv * size), vec2i(0), vec2i(size) - 1);
    return textureLoad(refraction_depth, texel, 0);
}
#else
const HAVE_DEPTH: bool = false;
fn scene_depth(uv: vec2f) -> f32 {
    return 1.0;
}
#endif

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let scroll = params.scroll_dir * fract(frame.time.x / params.scroll_period);
    let n_map = textureSample(normal_map, tiling_sampler, in.uv + scroll).xyz * 2.0 - 1.0;
    let screen = tg_screen_uv(in.projected);
    let distorted = screen + n_map.xy * params.ripple_scale;

    let surface = tg_linear_depth(frame, in.position.z);
    var refraction_uv = distorted;
    if HAVE_DEPTH && params.depth_check != 0u {
        let raw = scene_depth(distorted);
        if raw >= 1.0 || tg_linear_depth(frame, raw) < surface {
            refraction_uv = screen;
        }
    }
    let refraction_plain = textureSample(refraction_tex, screen_sampler, screen).rgb;
    let refraction_distorted = textureSample(refraction_tex, screen_sampler, distorted).rgb;
    let reflection = textureSample(reflection_tex, screen_sampler, distorted).rgb;
    var refraction = select(refraction_distorted, refraction_plain, all(refraction_uv == screen) && HAVE_DEPTH && params.depth_check != 0u);
    refraction += params.tint;
    if HAVE_DEPTH && params.clarity > 0.0 {
        let below = max(tg_linear_depth(frame, scene_depth(refraction_uv)) - surface, 0.0);
        refraction = mix(refraction, params.deep_color, 1.0 - exp(-below / params.clarity));
    }

    let n = normalize(vec3f(n_map.x * params.normal_strength, 1.0, n_map.y * params.normal_strength));
    let v = normalize(frame.camera_pos.xyz - in.world);
    var weight = params.refraction_weight;
    if params.fresnel != 0u {
        let f = params.f0 + (1.0 - params.f0) * pow(1.0 - max(dot(n, v), 0.0), 5.0);
        weight = 1.0 - f;
    }
    var color = mix(reflection, refraction, weight);

    if params.sun_specular != 0u && frame.light_count.x > 0u {
        let sun = frame.lights[0];
        let l = tg_light_dir(sun, in.world);
        let h = normalize(l.xyz + v);
        color += sun.color.rgb * l.w * pow(max(dot(n, h), 0.0), params.sun_shininess);
    }

    if HAVE_DEPTH && params.shore_softness > 0.0 {
        let below = tg_linear_depth(frame, scene_depth(screen)) - surface;
        let alpha = clamp(below / params.shore_softness, 0.0, 1.0);
        color = mix(refraction_plain, color, alpha);
    }
    return vec4f(color, 1.0);
}
