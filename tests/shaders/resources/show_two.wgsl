// Half of one texel of each input, so that both reach the output.
@group(0) @binding(1) var a: texture_2d<f32>;
@group(0) @binding(2) var b: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    return (textureLoad(a, vec2i(0), 0) + textureLoad(b, vec2i(0), 0)) * 0.5;
}
