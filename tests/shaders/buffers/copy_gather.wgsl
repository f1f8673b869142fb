// Reads what the copies wrote, so that they reach the output, and writes one texel of it.
@group(0) @binding(0) var<storage, read> words: array<u32>;
@group(0) @binding(1) var<storage, read> rows: array<u32>;
@group(0) @binding(2) var image: texture_2d<f32>;
@group(0) @binding(3) var out_tex: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(1)
fn cs_main() {
    let t = textureLoad(image, vec2i(0, 0), 0);
    let w = f32((words[1] ^ rows[1]) & 255u) / 255.0;
    textureStore(out_tex, vec2i(0, 0), vec4f(t.rgb, w));
}
