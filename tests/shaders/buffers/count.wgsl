// Counts frames: element i of the history buffer grows by i + 1 a frame, and the red of the
// history texture by one step of 255, each from last frame's copy.
@group(0) @binding(0) var<storage, read> previous: array<u32>;
@group(0) @binding(1) var<storage, read_write> current: array<u32>;
@group(0) @binding(2) var last_tally: texture_2d<f32>;
@group(0) @binding(3) var tally: texture_storage_2d<rgba8unorm, write>;
@group(0) @binding(4) var out_tex: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(1)
fn cs_main() {
    for (var i = 0u; i < arrayLength(&current); i++) {
        current[i] = previous[i] + i + 1u;
    }
    let red = textureLoad(last_tally, vec2i(0, 0), 0).r + 1.0 / 255.0;
    textureStore(tally, vec2i(0, 0), vec4f(red, 0.0, 0.0, 1.0));
    textureStore(out_tex, vec2i(0, 0), vec4f(red, 0.0, 0.0, 1.0));
}
