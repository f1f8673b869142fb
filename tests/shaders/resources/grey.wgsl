// An R32Float texture shown as grey.
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let v = textureLoad(src, vec2i(pos.xy), 0).x;
    return vec4f(v, v, v, 1.0);
}
