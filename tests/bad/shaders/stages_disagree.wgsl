// The fragment stage reads location 1 as a vec3f; the vertex stage writes a vec2f there.
struct VsOut { @builtin(position) p: vec4f, @location(1) uv: vec2f }
struct FsIn { @builtin(position) p: vec4f, @location(1) uv: vec3f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i), vec2f(0.0)); }
@fragment fn fs_main(v: FsIn) -> @location(0) vec4f { return vec4f(v.uv, 1.0); }
