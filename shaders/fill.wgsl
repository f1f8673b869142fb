// One colour over the whole target: what a graph draws in place of a texture whose pass an
// option turned off (the water's sky-only reflection).
@group(0) @binding(0) var<uniform> params: FillParams;

struct FillParams {
    color: vec4f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    return params.color;
}
