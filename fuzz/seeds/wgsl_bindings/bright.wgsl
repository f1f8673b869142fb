// Bloom, step 1: the bright parts of the image at half size (a 2x2 average above a threshold).
@group(0) @binding(1) var src: texture_2d<f32>;
@group(0) @binding(2) var dst: texture_storage_2d<rgba16float, write>;
@group(0) @binding(3) var<uniform> params: BrightParams;

struct BrightParams {
    // Luminance below this adds no glow.
    threshold: f32,
}

@compute @workgroup_size(8, 8, 1)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let out_size = textureDimensions(dst);
    if id.x >= out_size.x || id.y >= out_size.y {
        return;
    }
    let in_size = vec2i(textureDimensions(src));
    let base = vec2i(id.xy) * 2;
    var sum = vec3f(0.0);
    for (var i = 0; i < 4; i++) {
        let p = clamp(base + vec2i(i & 1, i >> 1u), vec2i(0), in_size - 1);
        sum += textureLoad(src, p, 0).rgb;
    }
    let c = sum * 0.25;
    let lum = dot(c, vec3f(0.2126, 0.7152, 0.0722));
    let k = max(lum - params.threshold, 0.0) / max(lum, 1e-4);
    textureStore(dst, vec2i(id.xy), vec4f(c * k, 1.0));
}
