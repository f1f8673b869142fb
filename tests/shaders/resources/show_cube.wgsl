// Pixel i of the row samples the cube towards axis i: +x, -x, +y, -y, +z, -z.
@group(0) @binding(1) var sky: texture_cube<f32>;
@group(0) @binding(2) var nearest: sampler;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    var dirs = array<vec3f, 6>(
        vec3f(1.0, 0.0, 0.0), vec3f(-1.0, 0.0, 0.0), vec3f(0.0, 1.0, 0.0),
        vec3f(0.0, -1.0, 0.0), vec3f(0.0, 0.0, 1.0), vec3f(0.0, 0.0, -1.0),
    );
    return textureSampleLevel(sky, nearest, dirs[u32(pos.x) % 6u], 0.0);
}
