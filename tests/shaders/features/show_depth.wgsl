// A depth texture shown as grey: each pixel is the depth value at that texel.
@group(0) @binding(1) var depth: texture_depth_2d;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let d = textureLoad(depth, vec2i(p.xy), 0);
    return vec4f(d, d, d, 1.0);
}
