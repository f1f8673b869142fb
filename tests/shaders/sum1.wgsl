// Memory-reuse test pass with 1 input(s): writes (own + the sum of its inputs' red values)
// mod 256 to red and `own` to green, as 8-bit levels, so that a texture overwritten by
// another pass that shares its memory shows a wrong value. Exact in every 8-bit format.
@group(0) @binding(0) var<uniform> params: SumParams;
@group(0) @binding(1) var a: texture_2d<f32>;

struct SumParams {
    // This pass's own level, 0 to 255.
    own: f32,
}

struct VsOut {
    @builtin(position) position: vec4f,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    return VsOut(tg_fullscreen(i));
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let at = vec2i(in.position.xy);
    let sum = params.own + round(textureLoad(a, at, 0).r * 255.0);
    return vec4f((sum % 256.0) / 255.0, params.own / 255.0, 0.0, 1.0);
}
