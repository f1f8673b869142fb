// Integer texels from the pixel: v = x + 4y (0 to 15 on a 4x4 target); unsigned targets get
// (v, 2v, 3v, 1), signed ones v - 8.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

fn index(pos: vec4f) -> u32 {
    let p = vec2u(pos.xy);
    return p.x + 4u * p.y;
}

@fragment
fn fs_uint(@builtin(position) pos: vec4f) -> @location(0) vec4u {
    let v = index(pos);
    return vec4u(v, 2u * v, 3u * v, 1u);
}

@fragment
fn fs_sint(@builtin(position) pos: vec4f) -> @location(0) vec4i {
    return vec4i(i32(index(pos)) - 8);
}

@fragment
fn fs_float(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    return vec4f(f32(index(pos)) / 15.0);
}
