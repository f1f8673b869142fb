// An environment as a cube map, mip level 0 of each face, written as a 2D array (one layer
// per face, dispatched with z = 6): `from_image` from an equirectangular image (longitude
// along x, the centre column looking down -z; latitude along y, the top row straight up),
// `from_sky` from a procedural sky: a gradient from the horizon to the zenith, the ground
// below, and a soft glow around the first light (its disc left out: the light itself is a
// punctual light, and counting it twice would light everything twice).

@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var source: texture_2d<f32>;
@group(0) @binding(2) var source_sampler: sampler;
@group(0) @binding(3) var cube: texture_storage_2d_array<rgba16float, write>;
@group(0) @binding(4) var<uniform> sky: SkyParams;

struct SkyParams {
    zenith: vec3f,
    horizon: vec3f,
    ground: vec3f,
    // The glow around the first light, as a multiple of its colour.
    glow: f32,
}

const PI: f32 = 3.14159265;

// The direction of this invocation's texel, or nothing past the face's edge.
fn texel_dir(id: vec3u) -> vec4f {
    let size = textureDimensions(cube);
    if id.x >= size.x || id.y >= size.y || id.z >= 6u {
        return vec4f(0.0);
    }
    let uv = (vec2f(id.xy) + 0.5) / vec2f(size);
    return vec4f(tg_cube_dir(id.z, uv), 1.0);
}

// Where a direction lands in an equirectangular image.
fn equirect_uv(d: vec3f) -> vec2f {
    let longitude = atan2(d.x, -d.z);
    let latitude = acos(clamp(d.y, -1.0, 1.0));
    return vec2f(0.5 + longitude / (2.0 * PI), latitude / PI);
}

@compute @workgroup_size(8, 8, 1)
fn from_image(@builtin(global_invocation_id) id: vec3u) {
    let d = texel_dir(id);
    if d.w == 0.0 {
        return;
    }
    let c = textureSampleLevel(source, source_sampler, equirect_uv(d.xyz), 0.0).rgb;
    textureStore(cube, id.xy, id.z, vec4f(c, 1.0));
}

// The sky along direction `d`: shaders/sky.wgsl's gradient, without the sun's disc.
fn sky_color(d: vec3f) -> vec3f {
    let up = clamp(d.y, 0.0, 1.0);
    var color = mix(sky.horizon, sky.zenith, 1.0 - exp(-up * 7.0));
    color = mix(color, sky.ground, smoothstep(0.0, -0.08, d.y));
    if frame.light_count.x > 0u && frame.lights[0].position.w == 0.0 {
        let sun = frame.lights[0];
        let c = max(dot(d, normalize(sun.position.xyz)), 0.0);
        color += sun.color.rgb * sky.glow * (pow(c, 400.0) * 0.3 + pow(c, 12.0) * 0.04);
    }
    return color;
}

@compute @workgroup_size(8, 8, 1)
fn from_sky(@builtin(global_invocation_id) id: vec3u) {
    let d = texel_dir(id);
    if d.w == 0.0 {
        return;
    }
    textureStore(cube, id.xy, id.z, vec4f(sky_color(d.xyz), 1.0));
}
