// The baseline's copy of shaders/lit.wgsl, as the framework compiles it where the device has
// clip distances: lit, textured objects, every light of the frame, the frame's clip plane
// as a hardware clip distance.
enable clip_distances;

@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var diffuse_map: texture_2d<f32>;
@group(1) @binding(2) var specular_map: texture_2d<f32>;
@group(1) @binding(3) var material_sampler: sampler;

struct VsIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
}

struct VsOut {
    @builtin(position) clip: vec4f,
    @builtin(clip_distances) clip_distances: array<f32, 1>,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) plane_distance: f32,
}

// The fragment stage sees the same varyings, without the clip distances.
struct FsIn {
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) plane_distance: f32,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    let world = object.world * vec4f(v.position, 1.0);
    var out: VsOut;
    out.clip = frame.view_proj * world;
    out.world = world.xyz;
    out.normal = (object.normal_world * vec4f(v.normal, 0.0)).xyz;
    out.uv = v.uv * object.material.z;
    out.plane_distance = tg_plane_distance(frame.clip_plane, world.xyz);
    out.clip_distances[0] = out.plane_distance;
    return out;
}

@fragment
fn fs_main(in: FsIn) -> @location(0) vec4f {
    // Sample first: derivatives need uniform control flow, and the discard below is not.
    let albedo = textureSample(diffuse_map, material_sampler, in.uv) * object.color;
    let spec_mask = textureSample(specular_map, material_sampler, in.uv).r;
    let n = normalize(in.normal);
    let v = normalize(frame.camera_pos.xyz - in.world);
    var color = albedo.rgb * (vec3f(0.16, 0.18, 0.22) + object.material.w);
    for (var i = 0u; i < frame.light_count.x; i++) {
        let light = frame.lights[i];
        let l = tg_light_dir(light, in.world);
        let ndl = max(dot(n, l.xyz), 0.0);
        let h = normalize(l.xyz + v);
        let spec = pow(max(dot(n, h), 0.0), object.material.x) * object.material.y * spec_mask * select(0.0, 1.0, ndl > 0.0);
        color += (albedo.rgb * ndl + vec3f(spec)) * light.color.rgb * l.w;
    }
    return vec4f(color, 1.0);
}

// The framework prelude (src/shader/prelude.wgsl), pasted in.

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
