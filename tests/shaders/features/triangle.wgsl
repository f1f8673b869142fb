// One white triangle at fixed clip positions, for MSAA coverage. On a 32x32 target its
// corners are the pixel positions (4, 4), (28, 4) and (4, 20).

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    var corners = array<vec2f, 3>(vec2f(-0.75, 0.75), vec2f(0.75, 0.75), vec2f(-0.75, -0.25));
    return vec4f(corners[i], 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    return vec4f(1.0);
}
