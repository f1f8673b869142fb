// Reads a position although its pipeline says `vertex_layout: None`.
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@location(0) position: vec3f) -> VsOut { return VsOut(vec4f(position, 1.0)); }
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(1.0); }
