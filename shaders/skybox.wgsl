// The environment behind everything: one full-screen triangle at the far plane (drawn with
// `compare: LessEqual` over the scene's depth, so only where nothing was drawn), the cube
// looked up along each pixel's view direction, through shaders/pbr.wgsl's tone curve (or
// linear light with `HDR`), so that the sky looks as what metals reflect of it.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var<uniform> params: SkyboxParams;
@group(0) @binding(2) var environment: texture_cube<f32>;
@group(0) @binding(3) var env_sampler: sampler;

struct SkyboxParams {
    exposure: f32,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let p = tg_fullscreen(i);
    return vec4f(p.xy, 1.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let uv = pos.xy * frame.target_size.zw;
    let far = frame.inv_view_proj * vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
    // Away from the viewer: from the eye, or along the view under an orthographic camera.
    let dir = -tg_view_dir(frame, far.xyz / far.w);
    let c = textureSampleLevel(environment, env_sampler, dir, 0.0).rgb * params.exposure;
#ifdef HDR
    return vec4f(c, 1.0);
#else
    return vec4f(1.0 - exp(-c), 1.0);
#endif
}
