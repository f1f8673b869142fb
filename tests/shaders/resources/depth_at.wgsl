// A full-screen triangle at depth 0.25, drawing nothing but depth.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let p = tg_fullscreen(i);
    return vec4f(p.xy, 0.25, 1.0);
}
