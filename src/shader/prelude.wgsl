// The tidegraph prelude. The framework appends it after every shader, so that the shader's
// own line numbers stay unchanged in error messages. It declares types and helpers only;
// shaders declare their own bindings, which the graph file checks against.

// A light after this pass's light transform.
struct TgLight {
    // w = 0: the direction towards the light (unit); w = 1: the point light's position.
    position: vec4f,
    // rgb: colour times intensity; a: range (point and spot lights).
    color: vec4f,
    // xyz: the direction a spot light points in; w: 1 for spot lights, 0 for the others.
    spot: vec4f,
    // x: cosine of a spot light's inner half-angle (full strength inside); y: of its outer
    // half-angle (no light outside).
    cone: vec4f,
}

// One shadow-casting light view (a light-view pass declaration), in the graph's order.
struct TgShadowCaster {
    // x: its first matrix in `TgShadows.matrices`; y: how many (cascades; 1 otherwise);
    // z: its light's index in `TgFrame.lights`; w: kind (1 directional, 2 spot, 3 cube).
    index: vec4u,
    // The far distance of each cascade from the camera, in view space (positive).
    splits: vec4f,
    // x: near; y: far of a cube's faces; z: 1 / the shadow map's size in texels; w: a texel's
    // width in world units (of a spot or cube map: at distance 1 from the light).
    params: vec4f,
}

// `TgFrame.shadows`: every light view's matrices, after this pass's light transform, so that a
// reflection with mirrored lights looks its shadows up mirrored. A directional or spot
// caster's matrices take world positions to the shadow map's clip space (one per cascade); a
// cube caster's single matrix takes world positions to the light-centred direction the cube
// is sampled with.
struct TgShadows {
    matrices: array<mat4x4f, 12>,
    casters: array<TgShadowCaster, 4>,
    // x: how many casters are set.
    count: vec4u,
}

// Per pass: `@group(0) @binding(0) var<uniform> frame: TgFrame;`
struct TgFrame {
    view: mat4x4f,
    proj: mat4x4f,
    view_proj: mat4x4f,
    inv_view_proj: mat4x4f,
    // xyz: the camera position (after this pass's camera transform).
    camera_pos: vec4f,
    // Keep where dot(clip_plane.xyz, world) + clip_plane.w >= 0; (0, 0, 0, 1) keeps all.
    clip_plane: vec4f,
    // xy: target size in pixels; zw: its reciprocal.
    target_size: vec4f,
    // x: seconds; y: near plane; z: far plane; w: 1 under an orthographic projection, else 0.
    time: vec4f,
    // x: how many of `lights` are set.
    light_count: vec4u,
    lights: array<TgLight, 8>,
    // The previous frame's view_proj for this pass, without jitter (this frame's where there
    // was none), for motion vectors.
    prev_view_proj: mat4x4f,
    // xy: this frame's jitter, a clip-space offset already in `proj` and `view_proj`
    // (subtract xy * w from a clip position to undo it); zw: the previous frame's.
    jitter: vec4f,
    // x: frames since the history was reset (0 on the first frame, after a resize or a
    // camera cut); y: 1 when history textures hold the previous frame, 0 when they hold
    // their declared clear value; z: frames rendered in all.
    frame: vec4u,
    // The graph's light views (shadow maps).
    shadows: TgShadows,
}

// Per object and pass: `@group(1) @binding(0) var<uniform> object: TgObject;`
struct TgObject {
    // The world matrix, after this pass's world transform.
    world: mat4x4f,
    // The inverse transpose of `world`, for normals.
    normal_world: mat4x4f,
    // The material's base colour.
    color: vec4f,
    // x: shininess; y: specular strength; z: texture coordinate scale; w: emissive.
    material: vec4f,
    // The previous frame's `world` (this frame's on the first).
    prev_world: mat4x4f,
}

// One scene object, as `SceneObjects(binding)` gives them: `var<storage, read> objects:
// array<TgInstance>`, indexed by the object's place in the scene.
struct TgInstance {
    // As in TgObject: after this pass's world transform.
    world: mat4x4f,
    normal_world: mat4x4f,
    color: vec4f,
    material: vec4f,
    prev_world: mat4x4f,
    // The world bounds (after the pass's world transform): min and max corners in xyz; a
    // spinning object's box holds every turn of it.
    bounds_min: vec4f,
    bounds_max: vec4f,
    // x: mesh index; y: material index; z: its batch (in SceneBatches); w: the mesh's
    // index count.
    ids: vec4u,
}

// Objects sharing a mesh and a material, as `SceneBatches(binding)` gives them. The first
// five members are an indexed indirect draw's arguments with `count` instances.
struct TgBatch {
    index_count: u32,
    // Always 0: every mesh has its own index buffer.
    first_index: u32,
    base_vertex: i32,
    // Where the batch's objects start in a list of every object grouped by batch.
    first: u32,
    count: u32,
    mesh: u32,
    material: u32,
    pad: u32,
}

// How one material texture is read: uv' = (dot(u.xyz, (uv, 1)), dot(v.xyz, (uv, 1))), the
// KHR_texture_transform of the slot; `u.w` is the coordinate set (0 or 1); `v.w` is 1 where
// the material has a texture in the slot (the others bind a white texture).
struct TgTextureRef {
    u: vec4f,
    v: vec4f,
}

// Per material: `@group(1) @binding(N) var<uniform> material: TgMaterial;` with
// `Factors(binding: N)` in the pipeline's `material`. The glTF metallic-roughness factors.
struct TgMaterial {
    // Linear RGBA, multiplied with the base colour texture.
    base_color: vec4f,
    // rgb: emitted linear colour (times KHR_materials_emissive_strength).
    emissive: vec4f,
    // x: metallic; y: roughness; z: normal scale; w: occlusion strength.
    params: vec4f,
    // x: alpha cut-off; y: alpha mode (0 opaque, 1 mask, 2 blend); z: 1 if double-sided;
    // w: 1 if unlit (KHR_materials_unlit: shown in its base colour).
    alpha: vec4f,
    // base_color, metallic_roughness, normal, occlusion, emissive.
    textures: array<TgTextureRef, 5>,
}

// The coordinates texture `t` of a material reads, from a vertex's two coordinate sets.
fn tg_material_uv(t: TgTextureRef, uv0: vec2f, uv1: vec2f) -> vec2f {
    let uv = select(uv0, uv1, t.u.w > 0.5);
    return vec2f(dot(t.u.xyz, vec3f(uv, 1.0)), dot(t.v.xyz, vec3f(uv, 1.0)));
}

// Signed distance of a world position to a plane (a, b, c, d).
fn tg_plane_distance(plane: vec4f, p: vec3f) -> f32 {
    return dot(plane.xyz, p) + plane.w;
}

// Unit vector from `p` towards the light, and the light's falloff there (w).
fn tg_light_dir(light: TgLight, p: vec3f) -> vec4f {
    if light.position.w == 0.0 {
        return vec4f(light.position.xyz, 1.0);
    }
    let to = light.position.xyz - p;
    let dist = length(to);
    let l = to / max(dist, 1e-4);
    var fall = clamp(1.0 - dist / max(light.color.a, 1e-4), 0.0, 1.0);
    if light.spot.w > 0.0 {
        fall *= smoothstep(light.cone.y, light.cone.x, dot(-l, light.spot.xyz));
    }
    return vec4f(l, fall * fall);
}

// Which cascade of caster `c` a point at view-space distance `dist` from the camera falls in.
fn tg_cascade(c: TgShadowCaster, dist: f32) -> u32 {
    var i = 0u;
    for (; i + 1u < c.index.y; i++) {
        if dist <= c.splits[i] {
            break;
        }
    }
    return i;
}

// A world position in a shadow map layer: xy its texture coordinates, z its depth there.
// `m` is the layer's matrix, `frame.shadows.matrices[c.index.x + cascade]`. Matrices, not
// the whole `TgShadows`, are passed: a struct argument is a copy, and indexing a copied array
// puts it in the GPU's slow local memory.
fn tg_shadow_coord(m: mat4x4f, p: vec3f) -> vec3f {
    let clip = m * vec4f(p, 1.0);
    let ndc = clip.xyz / clip.w;
    return vec3f(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z);
}

// A world position seen from a cube caster `c`: xyz the direction to sample the cube with, w
// the depth its face stores there. `m` is its matrix, `frame.shadows.matrices[c.index.x]`.
fn tg_cube_coord(m: mat4x4f, c: TgShadowCaster, p: vec3f) -> vec4f {
    let d = (m * vec4f(p, 1.0)).xyz;
    let major = max(max(abs(d.x), abs(d.y)), abs(d.z));
    let near = c.params.x;
    let far = c.params.y;
    return vec4f(d, far / (far - near) - near * far / ((far - near) * max(major, 1e-6)));
}

// 3x3 percentage-closer filtering of layer `layer` of a shadow map at `s` (from
// `tg_shadow_coord`), taps `texel` apart: the fraction of the taps that are lit.
fn tg_pcf(map: texture_depth_2d_array, cmp: sampler_comparison, s: vec3f, layer: u32, texel: f32) -> f32 {
    var sum = 0.0;
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            let at = s.xy + vec2f(f32(x), f32(y)) * texel;
            sum += textureSampleCompareLevel(map, cmp, at, layer, s.z);
        }
    }
    return sum / 9.0;
}

// 3x3 percentage-closer filtering of a cube shadow map at `cube` (from `tg_cube_coord`):
// taps across the direction, `texel` apart at unit distance.
fn tg_pcf_cube(map: texture_depth_cube, cmp: sampler_comparison, cube: vec4f, texel: f32) -> f32 {
    let d = normalize(cube.xyz);
    let t = normalize(cross(d, select(vec3f(0.0, 1.0, 0.0), vec3f(1.0, 0.0, 0.0), abs(d.y) > 0.9)));
    let b = cross(d, t);
    var sum = 0.0;
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            sum += textureSampleCompareLevel(map, cmp, d + (t * f32(x) + b * f32(y)) * texel, cube.w);
        }
    }
    return sum / 9.0;
}

// Position of the full-screen triangle's vertex `i` (0, 1, 2), in clip space.
fn tg_fullscreen(i: u32) -> vec4f {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

// Window coordinates of a clip-space position, as texture coordinates in 0..1.
fn tg_screen_uv(clip: vec4f) -> vec2f {
    let ndc = clip.xy / clip.w;
    return vec2f(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
}

// View-space distance of a depth-buffer value, for the frame's projection (perspective, or
// orthographic where time.w is 1, whose depth is linear).
fn tg_linear_depth(frame: TgFrame, depth: f32) -> f32 {
    let near = frame.time.y;
    let far = frame.time.z;
    return select(near * far / (far - depth * (far - near)), near + depth * (far - near), frame.time.w > 0.5);
}

// Unit vector from a world position towards the viewer: towards the eye under perspective,
// against the view direction (the same everywhere) under an orthographic projection.
fn tg_view_dir(frame: TgFrame, p: vec3f) -> vec3f {
    let back = vec3f(frame.view[0].z, frame.view[1].z, frame.view[2].z);
    return normalize(select(frame.camera_pos.xyz - p, back, frame.time.w > 0.5));
}

// The unit direction through texture coordinates `uv` (0..1, v down) of cube face `face`
// (layers +x, -x, +y, -y, +z, -z): what sampling the cube with that direction reads there.
// A compute pass writing a cube as a 2D array (`view: (dimension: D2Array)`) finds its
// texel's direction so, from its invocation's layer.
fn tg_cube_dir(face: u32, uv: vec2f) -> vec3f {
    let s = uv.x * 2.0 - 1.0;
    let t = uv.y * 2.0 - 1.0;
    var d: vec3f;
    switch face {
        case 0u: { d = vec3f(1.0, -t, -s); }
        case 1u: { d = vec3f(-1.0, -t, s); }
        case 2u: { d = vec3f(s, 1.0, t); }
        case 3u: { d = vec3f(s, -1.0, -t); }
        case 4u: { d = vec3f(s, -t, 1.0); }
        default: { d = vec3f(-s, -t, -1.0); }
    }
    return normalize(d);
}
