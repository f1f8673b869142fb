// Draws a texture over the whole target: colour as is, depth as greyscale. A red border
// marks a failed reload while the last good frame is shown.
@group(0) @binding(0) var color_tex: texture_2d<f32>;
@group(0) @binding(1) var depth_tex: texture_depth_2d;
@group(0) @binding(2) var smp: sampler;
@group(0) @binding(3) var<uniform> mode: vec4u;

struct VsOut {
    @builtin(position) position: vec4f,
    @location(0) uv: vec2f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return VsOut(vec4f(uv * 2.0 - 1.0, 0.0, 1.0), vec2f(uv.x, 1.0 - uv.y));
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    var c = textureSample(color_tex, smp, in.uv);
    let size = vec2f(textureDimensions(depth_tex));
    let d = textureLoad(depth_tex, vec2i(clamp(in.uv * size, vec2f(0.0), size - 1.0)), 0);
    if mode.x == 1u {
        // Depth: near is dark; pow spreads the values that crowd near 1.
        let g = pow(d, 32.0);
        c = vec4f(g, g, g, 1.0);
    }
    let edge = min(min(in.uv.x, 1.0 - in.uv.x), min(in.uv.y, 1.0 - in.uv.y));
    if mode.y == 1u && edge < 0.012 {
        c = vec4f(0.9, 0.1, 0.1, 1.0);
    }
    return c;
}
