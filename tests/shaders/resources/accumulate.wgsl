// A running mean of per-frame noise: frame n (since the history was reset) adds its noise
// with weight 1 / (n + 1) to last frame's mean. The noise is a hash of the pixel and the
// frame's total count, uniform in [0, 1).
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var previous: texture_2d<f32>;

fn hash(x: u32) -> u32 {
    let v = x * 747796405u + 2891336453u;
    let w = ((v >> ((v >> 28u) + 4u)) ^ v) * 277803737u;
    return (w >> 22u) ^ w;
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2u(pos.xy);
    let size = vec2u(frame.target_size.xy);
    let noise = f32(hash(p.x + p.y * size.x + frame.frame.z * size.x * size.y) & 0xffffffu) / 16777216.0;
    let n = f32(frame.frame.x);
    let before = textureLoad(previous, vec2i(p), 0).x;
    return vec4f(before * (n / (n + 1.0)) + noise / (n + 1.0), 0.0, 0.0, 1.0);
}
