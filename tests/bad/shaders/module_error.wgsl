#import "modules/misspelt.wgsl"
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }
@fragment fn fs_main() -> @location(0) vec4f { return tint(); }
