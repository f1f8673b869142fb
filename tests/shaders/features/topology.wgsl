// Vertices placed by their index, not the mesh's positions, so that each topology's
// primitives land where a test predicts: indices 0 to 3 are the corners below (pixels of a
// 32x32 target, on pixel centres), every higher index is the one point `params.extra`.
@group(0) @binding(1) var<uniform> params: TopologyParams;

struct TopologyParams {
    extra: vec2f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    var corners = array<vec2f, 4>(vec2f(8.5, 8.5), vec2f(23.5, 8.5), vec2f(8.5, 23.5), vec2f(23.5, 23.5));
    var p = params.extra;
    if i < 4u {
        p = corners[i];
    }
    return vec4f(p.x / 16.0 - 1.0, 1.0 - p.y / 16.0, 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    return vec4f(1.0);
}
