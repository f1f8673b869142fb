// Fills a buffer of words: byte j holds j % 251 (little-endian words), so every byte differs
// from its neighbours and misplaced copies show.
@group(0) @binding(0) var<storage, read_write> words: array<u32>;

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&words) {
        return;
    }
    var w = 0u;
    for (var k = 0u; k < 4u; k++) {
        w |= ((4u * i + k) % 251u) << (8u * k);
    }
    words[i] = w;
}
