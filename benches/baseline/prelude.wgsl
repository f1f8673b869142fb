// The framework prelude as the baseline was written against it (the blocks and helpers of
// src/shader/prelude.wgsl it uses): one copy, which layout.rs appends to each of the
// baseline's shaders.

// A light after this pass's light transform.
struct TgLight {
    // w = 0: the direction towards the light (unit); w = 1: the point light's position.
    position: vec4f,
    // rgb: colour times intensity; a: range (point lights).
    color: vec4f,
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
    // x: seconds; y: near plane; z: far plane.
    time: vec4f,
    // x: how many of `lights` are set.
    light_count: vec4u,
    lights: array<TgLight, 8>,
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
    let fall = clamp(1.0 - dist / max(light.color.a, 1e-4), 0.0, 1.0);
    return vec4f(to / max(dist, 1e-4), fall * fall);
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

// View-space distance of a depth-buffer value, for the frame's perspective projection.
fn tg_linear_depth(frame: TgFrame, depth: f32) -> f32 {
    let near = frame.time.y;
    let far = frame.time.z;
    return near * far / (far - depth * (far - near));
}
