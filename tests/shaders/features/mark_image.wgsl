// Every invocation writes its own id into its texel (red = x / 255, green = y / 255) and the
// image's width (blue = width / 255). Nothing bounds the writes: the dispatch alone decides
// which texels are written.
@group(0) @binding(1) var dst: texture_storage_2d<rgba8unorm, write>;
@group(0) @binding(2) var image: texture_2d<f32>;

@compute @workgroup_size(4, 4, 1)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let width = f32(textureDimensions(image).x);
    textureStore(dst, id.xy, vec4f(f32(id.x) / 255.0, f32(id.y) / 255.0, width / 255.0, 1.0));
}
