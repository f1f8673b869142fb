// Bloom, up the pyramid: this level of the down chain plus a 3x3 tent filter (weights
// 1 2 1 / 2 4 2 / 1 2 1, over 16) of the level below, at one texel of the level below's
// spacing. The tent's weights sum to one, so each level adds its light once: the top of the
// up chain holds the sum of every level's.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var current: texture_2d<f32>;
@group(0) @binding(2) var below: texture_2d<f32>;
@group(0) @binding(3) var linear: sampler;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let here = textureLoad(current, vec2i(pos.xy), 0).rgb;
    return vec4f(here + tg_tent(below, linear, pos.xy / frame.target_size.xy), 1.0);
}

fn tg_tent(src: texture_2d<f32>, s: sampler, uv: vec2f) -> vec3f {
    let d = 1.0 / vec2f(textureDimensions(src));
    var sum = vec3f(0.0);
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            let w = f32((2 - abs(x)) * (2 - abs(y)));
            sum += w * textureSampleLevel(src, s, uv + vec2f(f32(x), f32(y)) * d, 0.0).rgb;
        }
    }
    return sum / 16.0;
}
