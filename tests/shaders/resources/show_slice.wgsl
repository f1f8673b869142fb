// Slice z = 2 of a 3D texture.
@group(0) @binding(1) var vol: texture_3d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    return textureLoad(vol, vec3i(vec2i(pos.xy), 2), 0);
}
