// A depth texture through a comparison sampler: red compares each texel against 0.5, green
// against 0.1 (1 where the comparison passes, 0 where it fails).
@group(0) @binding(1) var depth: texture_depth_2d;
@group(0) @binding(2) var shadow: sampler_comparison;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let uv = p.xy / vec2f(textureDimensions(depth));
    let half = textureSampleCompare(depth, shadow, uv, 0.5);
    let tenth = textureSampleCompare(depth, shadow, uv, 0.1);
    return vec4f(half, tenth, 0.0, 1.0);
}
