// A sky behind everything: a gradient from the horizon to the zenith and the first light's
// disc, looked up along each pixel's view direction. With `mirror` set, the direction is
// reflected across a horizontal plane first: the sky as a reflection pass sees it.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var<uniform> params: SkyParams;

struct SkyParams {
    zenith: vec3f,
    horizon: vec3f,
    // Below the horizon (hidden by the ground, but reached by distortion).
    ground: vec3f,
    // The sun disc's radiance as a multiple of the first light's colour, and its angular
    // radius in degrees.
    sun_strength: f32,
    sun_radius: f32,
    // 1: the view direction mirrored across a horizontal plane.
    mirror: u32,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let uv = pos.xy * frame.target_size.zw;
    let far = frame.inv_view_proj * vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
    var dir = normalize(far.xyz / far.w - frame.camera_pos.xyz);
    if params.mirror != 0u {
        dir.y = -dir.y;
    }
    let up = clamp(dir.y, 0.0, 1.0);
    // Most of the change happens in the first few degrees above the horizon.
    var color = mix(params.horizon, params.zenith, 1.0 - exp(-up * 7.0));
    color = mix(color, params.ground, smoothstep(0.0, -0.08, dir.y));
    if frame.light_count.x > 0u && frame.lights[0].position.w == 0.0 {
        let sun = frame.lights[0];
        let cos_angle = dot(dir, normalize(sun.position.xyz));
        let r = cos(radians(params.sun_radius));
        // A hard disc with a soft halo around it.
        let disc = smoothstep(r - 0.00005, r + 0.00005, cos_angle);
        let halo = pow(max(cos_angle, 0.0), 400.0) * 0.3 + pow(max(cos_angle, 0.0), 12.0) * 0.04;
        color += sun.color.rgb * (disc * params.sun_strength + halo);
    }
    return vec4f(color, 1.0);
}
