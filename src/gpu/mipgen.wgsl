// One mip level from the level above it: each texel the mean of the 2x2 texels above it,
// clamped at the last row and column of odd sizes. Texels are loaded, not filtered, so any
// float format works, and an sRGB view averages linear values.
@group(0) @binding(0) var above: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let last = vec2i(textureDimensions(above)) - 1;
    let p = vec2i(pos.xy) * 2;
    let a = textureLoad(above, min(p, last), 0);
    let b = textureLoad(above, min(p + vec2i(1, 0), last), 0);
    let c = textureLoad(above, min(p + vec2i(0, 1), last), 0);
    let d = textureLoad(above, min(p + vec2i(1, 1), last), 0);
    return (a + b + c + d) * 0.25;
}
