// Every texel of a 4x4x4 volume gets its coordinates: (x, y, z) / 3.
@group(0) @binding(1) var vol: texture_storage_3d<rgba8unorm, write>;

@compute @workgroup_size(4, 4, 4)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    textureStore(vol, id, vec4f(vec3f(id) / 3.0, 1.0));
}
