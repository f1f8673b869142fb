#import "modules/cycle.wgsl"
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(0.2, 0.4, 0.8, 1.0); }
