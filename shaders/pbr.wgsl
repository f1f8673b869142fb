// Metallic-roughness PBR for glTF materials: GGX distribution, Smith-Schlick geometry,
// Schlick Fresnel; base colour, metallic-roughness, normal (tangent space), occlusion and
// emissive textures; every light of the frame; alpha mask and blend; double-sided materials;
// unlit materials (KHR_materials_unlit) in their base colour;
// the frame's clip plane (hardware clip distances where the adapter has them, a discard
// otherwise), so that reflection and refraction passes can draw with it; with `SHADOWS` and
// `SHADOW_CUBE` defined, light views' shadow maps as shaders/lit.wgsl reads them. With `HDR`
// defined (by a graph's option) it writes linear light for a later tone map instead of its
// own curve. Its ambient light comes from an environment's prefiltered cube maps (group 0,
// bindings 13 to 16), or with `AMBIENT_FLAT` defined from the sky and ground colours of its
// parameters.
#ifdef CLIP_DISTANCES
enable clip_distances;
#endif

@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var<uniform> params: PbrParams;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var<uniform> material: TgMaterial;
@group(1) @binding(2) var base_color_map: texture_2d<f32>;
@group(1) @binding(3) var base_color_sampler: sampler;
@group(1) @binding(4) var metallic_roughness_map: texture_2d<f32>;
@group(1) @binding(5) var metallic_roughness_sampler: sampler;
@group(1) @binding(6) var normal_map: texture_2d<f32>;
@group(1) @binding(7) var normal_sampler: sampler;
@group(1) @binding(8) var occlusion_map: texture_2d<f32>;
@group(1) @binding(9) var occlusion_sampler: sampler;
@group(1) @binding(10) var emissive_map: texture_2d<f32>;
@group(1) @binding(11) var emissive_sampler: sampler;
#ifdef SHADOWS
// Every directional and spot light view's shadow map, one layer per `TgShadows` matrix, as
// shaders/lit.wgsl binds them.
@group(0) @binding(10) var shadow_map: texture_depth_2d_array;
#endif
#ifdef SHADOW_CUBE
// A point light's cube shadow map.
@group(0) @binding(12) var shadow_cube: texture_depth_cube;
#endif
#ifndef AMBIENT_FLAT
// Image-based lighting (graphs/pbr.ron's `image_based_lighting` template): the diffuse
// irradiance cube, the specular cube prefiltered per roughness along its mip levels, and the
// split sum's scale and bias by n.v and roughness.
@group(0) @binding(13) var irradiance_map: texture_cube<f32>;
@group(0) @binding(14) var specular_map: texture_cube<f32>;
@group(0) @binding(15) var brdf_lut: texture_2d<f32>;
@group(0) @binding(16) var ibl_sampler: sampler;
#endif
#ifdef SHADOWS
@group(0) @binding(11) var shadow_sampler: sampler_comparison;
#else
#ifdef SHADOW_CUBE
@group(0) @binding(11) var shadow_sampler: sampler_comparison;
#endif
#endif

struct PbrParams {
    // Multiplies the light reaching the camera before the tone curve.
    exposure: f32,
    // Light from the sky (above) and the ground (below), for what no light reaches.
    sky: vec3f,
    ground: vec3f,
}

struct VsIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) tangent: vec4f,
    @location(3) uv0: vec2f,
    @location(4) uv1: vec2f,
    @location(5) color: vec4f,
}

struct VsOut {
    @builtin(position) clip: vec4f,
#ifdef CLIP_DISTANCES
    @builtin(clip_distances) clip_distances: array<f32, 1>,
#endif
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) tangent: vec4f,
    @location(3) uv0: vec2f,
    @location(4) uv1: vec2f,
    @location(5) color: vec4f,
    @location(6) plane_distance: f32,
}

// The fragment stage sees the same varyings, without the clip distances.
struct FsIn {
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) tangent: vec4f,
    @location(3) uv0: vec2f,
    @location(4) uv1: vec2f,
    @location(5) color: vec4f,
    @location(6) plane_distance: f32,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    let world = object.world * vec4f(v.position, 1.0);
    let m = mat3x3f(object.world[0].xyz, object.world[1].xyz, object.world[2].xyz);
    // A mirroring world matrix turns the tangent frame's handedness.
    let handed = select(1.0, -1.0, determinant(m) < 0.0);
    var out: VsOut;
    out.clip = frame.view_proj * world;
    out.world = world.xyz;
    out.normal = (object.normal_world * vec4f(v.normal, 0.0)).xyz;
    out.tangent = vec4f(m * v.tangent.xyz, v.tangent.w * handed);
    out.uv0 = v.uv0;
    out.uv1 = v.uv1;
    out.color = v.color;
    out.plane_distance = tg_plane_distance(frame.clip_plane, world.xyz);
#ifdef CLIP_DISTANCES
    out.clip_distances[0] = out.plane_distance;
#endif
    return out;
}

const PI: f32 = 3.14159265;

fn ggx(n_h: f32, a: f32) -> f32 {
    let a2 = a * a;
    let d = n_h * n_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

fn smith_schlick(n_v: f32, n_l: f32, roughness: f32) -> f32 {
    let k = (roughness + 1.0) * (roughness + 1.0) / 8.0;
    return n_v / (n_v * (1.0 - k) + k) * n_l / (n_l * (1.0 - k) + k);
}

fn fresnel_schlick(v_h: f32, f0: vec3f) -> vec3f {
    return f0 + (1.0 - f0) * pow(1.0 - v_h, 5.0);
}

#ifndef AMBIENT_FLAT
// The environment's light on a surface: the irradiance by the normal for the diffuse part,
// the prefiltered cube along the reflection at the roughness's level for the specular part,
// scaled by the split sum's F0 scale and bias; the Fresnel of the rough surface (Fdez-Aguera's
// roughness-aware Schlick) sets how much is left for the diffuse part.
fn environment_light(n: vec3f, r: vec3f, n_v: f32, f0: vec3f, albedo: vec3f, metallic: f32, roughness: f32) -> vec3f {
    let ab = textureSampleLevel(brdf_lut, ibl_sampler, vec2f(n_v, roughness), 0.0).rg;
    let top = f32(textureNumLevels(specular_map) - 1u);
    let prefiltered = textureSampleLevel(specular_map, ibl_sampler, r, roughness * top).rgb;
    let specular = prefiltered * (f0 * ab.x + ab.y);
    let fr = max(vec3f(1.0 - roughness), f0) - f0;
    let ks = f0 + fr * pow(1.0 - n_v, 5.0);
    let irradiance = textureSampleLevel(irradiance_map, ibl_sampler, n, 0.0).rgb;
    let diffuse = irradiance * albedo * (1.0 - ks) * (1.0 - metallic);
    return diffuse + specular;
}
#endif

// `shadow(light, p, n)`: how much of a light reaches a point, through its light views.
#import "modules/shadow.wgsl"

@fragment
fn fs_main(in: FsIn, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    let t = material.textures;
    // Sample first: derivatives need uniform control flow, and the discards below are not.
    let base_tex = textureSample(base_color_map, base_color_sampler, tg_material_uv(t[0], in.uv0, in.uv1));
    let mr = textureSample(metallic_roughness_map, metallic_roughness_sampler, tg_material_uv(t[1], in.uv0, in.uv1));
    let nt = textureSample(normal_map, normal_sampler, tg_material_uv(t[2], in.uv0, in.uv1)).xyz;
    let ao = textureSample(occlusion_map, occlusion_sampler, tg_material_uv(t[3], in.uv0, in.uv1)).r;
    let em = textureSample(emissive_map, emissive_sampler, tg_material_uv(t[4], in.uv0, in.uv1)).rgb;

#ifndef CLIP_DISTANCES
    if in.plane_distance < 0.0 {
        discard;
    }
#endif
    // Single-sided materials show no back faces.
    if !front && material.alpha.z < 0.5 {
        discard;
    }
    let base = material.base_color * in.color * base_tex;
    if material.alpha.y == 1.0 && base.a < material.alpha.x {
        discard;
    }
    let alpha = select(1.0, base.a, material.alpha.y == 2.0);
    // KHR_materials_unlit: the base colour as it is, no light and no tone curve.
    if material.alpha.w > 0.5 {
        return vec4f(base.rgb, alpha);
    }
    let metallic = clamp(material.params.x * mr.b, 0.0, 1.0);
    let roughness = clamp(material.params.y * mr.g, 0.04, 1.0);

    var n = normalize(in.normal);
    var tangent = in.tangent.xyz;
    if !front {
        n = -n;
    }
    // The surface's own normal, facing the viewer, for the shadow lookup's offset.
    let geometric = n;
    if t[2].v.w > 0.5 {
        let tg = normalize(tangent - n * dot(n, tangent));
        let b = cross(n, tg) * in.tangent.w;
        let s = vec3f((nt.xy * 2.0 - 1.0) * material.params.z, nt.z * 2.0 - 1.0);
        n = normalize(tg * s.x + b * s.y + n * s.z);
    }
    let v = tg_view_dir(frame, in.world);
    let n_v = max(dot(n, v), 1e-4);
    let f0 = mix(vec3f(0.04), base.rgb, metallic);
    let a = roughness * roughness;

    var lit = vec3f(0.0);
    for (var i = 0u; i < frame.light_count.x; i++) {
        let light = frame.lights[i];
        var l = light.position.xyz;
        var radiance = light.color.rgb;
        if light.position.w == 1.0 {
            let to = light.position.xyz - in.world;
            let d2 = max(dot(to, to), 1e-4);
            l = to * inverseSqrt(d2);
            // Inverse square, windowed to reach zero at the range (KHR_lights_punctual).
            let w = clamp(1.0 - pow(sqrt(d2) / max(light.color.a, 1e-4), 4.0), 0.0, 1.0);
            radiance = radiance * w * w / d2;
        }
        let n_l = dot(n, l);
        if n_l <= 0.0 {
            continue;
        }
        let h = normalize(l + v);
        let f = fresnel_schlick(max(dot(v, h), 0.0), f0);
        let spec = ggx(max(dot(n, h), 0.0), a) * smith_schlick(n_v, n_l, roughness) * f / (4.0 * n_v * n_l);
        let diffuse = (1.0 - f) * (1.0 - metallic) * base.rgb / PI;
        lit += (diffuse + spec) * radiance * n_l * shadow(i, in.world, geometric);
    }
    let occlusion = mix(1.0, ao, material.params.w * t[3].v.w);
    let r = reflect(-v, n);
#ifndef AMBIENT_FLAT
    let ambient = environment_light(n, r, n_v, f0, base.rgb, metallic, roughness) * occlusion;
#else
    // Light from the sky and the ground: diffuse by the normal, specular by the reflection.
    let diffuse_env = mix(params.ground, params.sky, n.y * 0.5 + 0.5) * base.rgb * (1.0 - metallic);
    let specular_env = mix(params.ground, params.sky, smoothstep(-0.2, 0.2, r.y)) * fresnel_schlick(n_v, f0) * (1.0 - 0.7 * roughness);
    let ambient = (diffuse_env + specular_env) * occlusion;
#endif
    let emitted = material.emissive.rgb * em;
#ifdef HDR
    let c = (lit + ambient + emitted) * params.exposure;
#else
    // A gentle tone curve: linear near black, rolling off towards white.
    let c = 1.0 - exp(-(lit + ambient + emitted) * params.exposure);
#endif
    return vec4f(c, alpha);
}
