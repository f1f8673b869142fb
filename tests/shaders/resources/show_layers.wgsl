// The layers of a 4x4 array side by side: x / 4 picks the layer.
@group(0) @binding(1) var layers: texture_2d_array<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2i(pos.xy);
    return textureLoad(layers, vec2i(p.x % 4, p.y), p.x / 4, 0);
}
