// Reads the second texture coordinate set.
struct VsOut { @builtin(position) p: vec4f, @location(0) uv: vec2f }
@vertex fn vs_main(@location(0) position: vec3f, @location(5) uv1: vec2f) -> VsOut {
    return VsOut(vec4f(position, 1.0), uv1);
}
@fragment fn fs_main(v: VsOut) -> @location(0) vec4f { return vec4f(v.uv, 0.0, 1.0); }
