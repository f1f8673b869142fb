// A texture copied texel for texel into a target of the same size (any formats the two
// take): what a graph draws where an option turns its tone map off.
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    return vec4f(textureLoad(src, vec2i(pos.xy), 0).rgb, 1.0);
}
