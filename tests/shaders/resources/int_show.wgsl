// Red: v / 15 from four unsigned textures (R32Uint v, Rg32Uint 2v in green, Rgba32Uint 3v
// in blue, Rgba16Uint v), their mean; green: a signed texel plus 8, over 15; blue: the mean
// of an R32Float texel sampled through a (non-filtering) sampler and an Rgb10a2Unorm texel;
// alpha: the depth of a depth-stencil texture.
@group(0) @binding(1) var counts: texture_2d<u32>;
@group(0) @binding(2) var signed: texture_2d<i32>;
@group(0) @binding(3) var heights: texture_2d<f32>;
@group(0) @binding(4) var nearest: sampler;
@group(0) @binding(5) var depth: texture_depth_2d;
@group(0) @binding(6) var pairs: texture_2d<u32>;
@group(0) @binding(7) var quads: texture_2d<u32>;
@group(0) @binding(8) var shorts: texture_2d<u32>;
@group(0) @binding(9) var packed: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2i(pos.xy);
    let sum = textureLoad(counts, p, 0).x + textureLoad(pairs, p, 0).y / 2u + textureLoad(quads, p, 0).z / 3u
        + textureLoad(shorts, p, 0).x;
    let c = f32(sum) / 60.0;
    let s = f32(textureLoad(signed, p, 0).x + 8) / 15.0;
    let h = (textureSample(heights, nearest, pos.xy / 4.0).x + textureLoad(packed, p, 0).x) / 2.0;
    let d = textureLoad(depth, p, 0);
    return vec4f(c, s, h, d);
}
