struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
struct Two { @location(0) a: vec4f, @location(0) b: vec4f }
@fragment fn fs_main() -> Two { return Two(vec4f(1.0), vec4f(0.0)); }
