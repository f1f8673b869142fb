// A hash of the texel's position in every channel, alpha too: levels below it have no
// pattern to hide a wrong filter in.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let p = vec2u(pos.xy);
    var h = (p.x * 73856093u) ^ (p.y * 19349663u) ^ 0x9e3779b9u;
    h = (h ^ (h >> 13u)) * 1274126177u;
    h = h ^ (h >> 16u);
    let c = vec4u(h, h >> 8u, h >> 16u, h >> 24u) & vec4u(255u);
    return vec4f(c) / 255.0;
}
