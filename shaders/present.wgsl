// An HDR texture tone-mapped into the output (Reinhard on luminance, which keeps hues).
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let c = textureLoad(src, vec2i(pos.xy), 0).rgb;
    let lum = dot(c, vec3f(0.2126, 0.7152, 0.0722));
    return vec4f(c / (1.0 + lum), 1.0);
}
