// The pass's colour, everywhere.
@group(0) @binding(1) var<uniform> params: Solid;
struct Solid { color: vec4f }

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    return params.color;
}
