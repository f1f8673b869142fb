// A flat colour over the pixels whose x lies in [x_range.x, x_range.y), for blend tests.
@group(0) @binding(1) var<uniform> params: BandParams;

struct BandParams {
    color: vec4f,
    x_range: vec2f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    if p.x < params.x_range.x || p.x >= params.x_range.y {
        discard;
    }
    return params.color;
}
