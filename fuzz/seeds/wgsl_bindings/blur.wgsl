// Bloom, steps 2 and 3: a 9-tap Gaussian blur along one direction.
@group(0) @binding(1) var src: texture_2d<f32>;
@group(0) @binding(2) var dst: texture_storage_2d<rgba16float, write>;
@group(0) @binding(3) var<uniform> params: BlurParams;

struct BlurParams {
    // (1, 0) blurs horizontally, (0, 1) vertically; the length scales the taps.
    direction: vec2f,
}

const WEIGHTS = array<f32, 5>(0.227027, 0.1945946, 0.1216216, 0.054054, 0.016216);

@compute @workgroup_size(8, 8, 1)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let size = vec2i(textureDimensions(src));
    if i32(id.x) >= size.x || i32(id.y) >= size.y {
        return;
    }
    let p = vec2i(id.xy);
    var sum = textureLoad(src, p, 0).rgb * WEIGHTS[0];
    for (var i = 1; i < 5; i++) {
        let d = vec2i(params.direction * f32(i) * 1.5);
        sum += textureLoad(src, clamp(p + d, vec2i(0), size - 1), 0).rgb * WEIGHTS[i];
        sum += textureLoad(src, clamp(p - d, vec2i(0), size - 1), 0).rgb * WEIGHTS[i];
    }
    textureStore(dst, p, vec4f(sum, 1.0));
}
