// The fill floor: a full-screen triangle writing a constant to every attachment.
struct VsOut {
    @builtin(position) position: vec4f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return VsOut(vec4f(uv * 2.0 - 1.0, 0.5, 1.0));
}

struct Targets {
    @location(0) a: vec4f,
    @location(1) b: vec4f,
    @location(2) c: vec4f,
    @location(3) d: vec4f,
}

@fragment
fn fs_main() -> Targets {
    let v = vec4f(0.25, 0.5, 0.75, 1.0);
    return Targets(v, v, v, v);
}
