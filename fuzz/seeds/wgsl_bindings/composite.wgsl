// Bloom, last step: the scene plus its blurred glow, tone-mapped into the output.
@group(0) @binding(1) var scene_color: texture_2d<f32>;
@group(0) @binding(2) var glow: texture_2d<f32>;
@group(0) @binding(3) var linear: sampler;
@group(0) @binding(4) var<uniform> params: CompositeParams;

struct CompositeParams {
    // How much glow is added.
    strength: f32,
    // Multiplies the scene before tone mapping.
    exposure: f32,
}

struct VsOut {
    @builtin(position) position: vec4f,
    @location(0) uv: vec2f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let clip = tg_fullscreen(i);
    return VsOut(clip, tg_screen_uv(clip));
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let c = textureSample(scene_color, linear, in.uv).rgb + params.strength * textureSample(glow, linear, in.uv).rgb;
    let x = c * params.exposure;
    // Reinhard on luminance keeps hues.
    let lum = dot(x, vec3f(0.2126, 0.7152, 0.0722));
    return vec4f(x / (1.0 + lum), 1.0);
}
