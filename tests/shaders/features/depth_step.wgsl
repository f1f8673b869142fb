// Depth only: a triangle at depth 0.25 covering exactly the left half of the target (clip x
// from -1 to 0); the rest keeps the cleared depth.

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    var corners = array<vec2f, 3>(vec2f(0.0, -3.0), vec2f(0.0, 3.0), vec2f(-4.0, 0.0));
    return vec4f(corners[i], 0.25, 1.0);
}
