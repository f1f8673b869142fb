// A full-screen gradient in linear values: x left to right in red, a constant in green.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    return vec4f(p.x / 32.0, 0.5, 0.25, 1.0);
}
