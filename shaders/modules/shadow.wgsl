// The light views' shadow look-up shared by shaders/lit.wgsl and shaders/pbr.wgsl.
//
// The importing shader declares what it reads: `frame: TgFrame`, and with `SHADOWS` defined
// `shadow_map: texture_depth_2d_array` (every directional and spot light view's map, one layer
// per `TgShadows` matrix), with `SHADOW_CUBE` defined `shadow_cube: texture_depth_cube` (a
// point light's), and with either `shadow_sampler: sampler_comparison`.
#import tidegraph::prelude

// How much of light `light` reaches `p` (normal `n`): 1 where no light view of it casts a
// shadow there. 3x3 percentage-closer filtering on the comparison sampler (the prelude's
// `tg_pcf` and `tg_pcf_cube`).
fn shadow(light: u32, p: vec3f, n: vec3f) -> f32 {
    var lit = 1.0;
    for (var k = 0u; k < frame.shadows.count.x; k++) {
        let c = frame.shadows.casters[k];
        if c.index.z != light {
            continue;
        }
        let texel = c.params.z;
        // Pushed out along the normal by a texel and a half, against self-shadowing; a spot or
        // cube texel widens with the distance from the light.
        var offset = c.params.w * 1.5;
        if c.index.w != 1u {
            offset *= distance(p, frame.lights[light].position.xyz);
        }
        let q = p + n * offset;
#ifdef SHADOWS
        if c.index.w == 1u || c.index.w == 2u {
            let dist = -(frame.view * vec4f(p, 1.0)).z;
            let i = tg_cascade(c, dist);
            let s = tg_shadow_coord(frame.shadows.matrices[c.index.x + i], q);
            if all(s.xy > vec2f(0.0)) && all(s.xy < vec2f(1.0)) && s.z < 1.0 {
                lit *= tg_pcf(shadow_map, shadow_sampler, s, c.index.x + i, texel);
            }
        }
#endif
#ifdef SHADOW_CUBE
        if c.index.w == 3u {
            let cube = tg_cube_coord(frame.shadows.matrices[c.index.x], c, q);
            lit *= tg_pcf_cube(shadow_cube, shadow_sampler, cube, texel * 2.0);
        }
#endif
    }
    return lit;
}
