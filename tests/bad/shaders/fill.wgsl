struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(0.2, 0.4, 0.8, 1.0); }
