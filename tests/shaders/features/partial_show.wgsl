// The partly written texture as it is, texel for texel; `first` is read so that its writer
// stays, and weighs nothing.
@group(0) @binding(1) var partial: texture_2d<f32>;
@group(0) @binding(2) var first: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2i(pos.xy);
    return textureLoad(partial, p, 0) + 0.0 * textureLoad(first, p, 0);
}
