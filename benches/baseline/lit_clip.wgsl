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
