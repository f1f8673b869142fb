// Two bands: the full-screen triangle from the prelude, the colours from lib/band.wgsl (which
// takes them from its own lib/palette.wgsl).
#import tidegraph::prelude
#import "lib/band.wgsl"

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    return band(p.x * frame_size.z);
}

// 1 / the frame's width, in z, as `TgFrame.target_size` has it: this graph binds no frame block.
const frame_size = vec4f(64.0, 32.0, 1.0 / 64.0, 1.0 / 32.0);
