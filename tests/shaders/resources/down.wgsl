// One level down: each texel the mean of the 2x2 texels above it. `src` is a view of one
// mip level, so its own level 0 is that level.
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2i(pos.xy) * 2;
    let sum = textureLoad(src, p, 0) + textureLoad(src, p + vec2i(1, 0), 0) + textureLoad(src, p + vec2i(0, 1), 0)
        + textureLoad(src, p + vec2i(1, 1), 0);
    return sum / 4.0;
}
