// Mip generation, one level per pass: each texel of the target is the mean of the 2x2
// texels above it (a box filter, which keeps the mean of the image: the pyramid's levels
// hold the same energy). Instantiate it once per level, reading a view of mip k and drawing
// into mip k + 1 (see docs/graph-format.md, "Mip chains"). Odd edges repeat their last texel.
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let last = vec2i(textureDimensions(src)) - 1;
    let p = vec2i(pos.xy) * 2;
    var sum = vec4f(0.0);
    for (var i = 0; i < 4; i++) {
        sum += textureLoad(src, min(p + vec2i(i & 1, i >> 1u), last), 0);
    }
    return sum * 0.25;
}
