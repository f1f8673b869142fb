// Bloom, last step up: the top of the up chain tent-filtered (3x3, weights over 16) to the
// target's size. The weights sum to one: the light is kept, only spread.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var src: texture_2d<f32>;
@group(0) @binding(2) var linear: sampler;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let uv = pos.xy / frame.target_size.xy;
    let d = 1.0 / vec2f(textureDimensions(src));
    var sum = vec3f(0.0);
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            let w = f32((2 - abs(x)) * (2 - abs(y)));
            sum += w * textureSampleLevel(src, linear, uv + vec2f(f32(x), f32(y)) * d, 0.0).rgb;
        }
    }
    return vec4f(sum / 16.0, 1.0);
}
