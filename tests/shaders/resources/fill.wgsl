// Mip 0 of the pyramid: red and green ramps along x and y, blue from a checkerboard.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2u(pos.xy);
    let checker = f32((p.x + p.y) % 2u);
    return vec4f(pos.x / 16.0, pos.y / 16.0, checker, 1.0);
}
