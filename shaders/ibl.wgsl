// Image-based lighting from an environment cube (with its mip levels), each map a compute
// pass writing a 2D array (one layer per cube face; z = 6) or a 2D texture:
//
// irradiance   the light a diffuse surface facing each direction receives, over pi: the
//              environment averaged over the hemisphere with a cosine weight
// prefilter    one mip level of the specular map: the environment seen through a GGX lobe
//              of the level's roughness (`params.roughness`), around each direction (the
//              split-sum approximation's first half, with n = v = r)
// brdf         the split sum's second half: for n.v along x and roughness along y, the
//              scale (r) and bias (g) a surface's F0 takes, F0 * r + g
//
// Samples are Hammersley points, importance-sampled (cosine; GGX), each read from the
// environment's mip level whose texel covers the sample's solid angle (filtered importance
// sampling), so few samples give smooth maps.

@group(0) @binding(1) var environment: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;
@group(0) @binding(3) var cube: texture_storage_2d_array<rgba16float, write>;
@group(0) @binding(4) var<uniform> params: FilterParams;
@group(0) @binding(5) var lut: texture_storage_2d<rgba16float, write>;

struct FilterParams {
    // The GGX roughness of the level written (prefilter).
    roughness: f32,
    // How many samples each texel takes.
    samples: u32,
}

const PI: f32 = 3.14159265;

fn hammersley(i: u32, n: u32) -> vec2f {
    return vec2f(f32(i) / f32(n), f32(reverseBits(i)) * 2.3283064365386963e-10);
}

// A frame around `n`: tangent and bitangent.
fn basis(n: vec3f) -> mat3x3f {
    let up = select(vec3f(1.0, 0.0, 0.0), vec3f(0.0, 0.0, 1.0), abs(n.z) < 0.999);
    let t = normalize(cross(up, n));
    return mat3x3f(t, cross(n, t), n);
}

// A GGX-distributed half vector around +z for roughness `a` (alpha = roughness squared).
fn ggx_half(xi: vec2f, a: f32) -> vec3f {
    let phi = 2.0 * PI * xi.x;
    let cos_t = sqrt((1.0 - xi.y) / (1.0 + (a * a - 1.0) * xi.y));
    let sin_t = sqrt(1.0 - cos_t * cos_t);
    return vec3f(cos(phi) * sin_t, sin(phi) * sin_t, cos_t);
}

fn ggx(n_h: f32, a: f32) -> f32 {
    let a2 = a * a;
    let d = n_h * n_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

// The environment level whose texels are as large as a sample of density `pdf` of `n`.
fn sample_lod(pdf: f32, n: u32) -> f32 {
    let size = f32(textureDimensions(environment).x);
    let texel = 4.0 * PI / (6.0 * size * size);
    let sample = 1.0 / (f32(n) * max(pdf, 1e-6));
    let top = f32(textureNumLevels(environment) - 1u);
    return clamp(0.5 * log2(sample / texel) + 1.0, 0.0, top);
}

// This invocation's cube texel direction, or nothing past the face's edge.
fn texel_dir(id: vec3u) -> vec4f {
    let size = textureDimensions(cube);
    if id.x >= size.x || id.y >= size.y || id.z >= 6u {
        return vec4f(0.0);
    }
    return vec4f(tg_cube_dir(id.z, (vec2f(id.xy) + 0.5) / vec2f(size)), 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn irradiance(@builtin(global_invocation_id) id: vec3u) {
    let d = texel_dir(id);
    if d.w == 0.0 {
        return;
    }
    let frame = basis(d.xyz);
    let n = max(params.samples, 1u);
    var sum = vec3f(0.0);
    for (var i = 0u; i < n; i++) {
        // Cosine-weighted: the average of these is the irradiance over pi.
        let xi = hammersley(i, n);
        let r = sqrt(xi.y);
        let phi = 2.0 * PI * xi.x;
        let local = vec3f(r * cos(phi), r * sin(phi), sqrt(max(1.0 - xi.y, 0.0)));
        let pdf = local.z / PI;
        sum += textureSampleLevel(environment, env_sampler, frame * local, sample_lod(pdf, n)).rgb;
    }
    textureStore(cube, id.xy, id.z, vec4f(sum / f32(n), 1.0));
}

@compute @workgroup_size(8, 8, 1)
fn prefilter(@builtin(global_invocation_id) id: vec3u) {
    let d = texel_dir(id);
    if d.w == 0.0 {
        return;
    }
    let nrm = d.xyz;
    // A mirror: the environment itself.
    if params.roughness <= 0.0 {
        textureStore(cube, id.xy, id.z, vec4f(textureSampleLevel(environment, env_sampler, nrm, 0.0).rgb, 1.0));
        return;
    }
    let frame = basis(nrm);
    let a = params.roughness * params.roughness;
    let n = max(params.samples, 1u);
    var sum = vec3f(0.0);
    var weight = 0.0;
    for (var i = 0u; i < n; i++) {
        let h = frame * ggx_half(hammersley(i, n), a);
        let l = reflect(-nrm, h);
        let n_l = dot(nrm, l);
        if n_l > 0.0 {
            // With n = v, the pdf of l is D(h) / 4.
            let pdf = ggx(max(dot(nrm, h), 0.0), a) / 4.0;
            sum += textureSampleLevel(environment, env_sampler, l, sample_lod(pdf, n)).rgb * n_l;
            weight += n_l;
        }
    }
    textureStore(cube, id.xy, id.z, vec4f(sum / max(weight, 1e-4), 1.0));
}

// Smith-Schlick visibility for image-based lighting: k = alpha / 2.
fn smith_ibl(n_v: f32, n_l: f32, roughness: f32) -> f32 {
    let k = roughness * roughness / 2.0;
    return n_v / (n_v * (1.0 - k) + k) * n_l / (n_l * (1.0 - k) + k);
}

@compute @workgroup_size(8, 8, 1)
fn brdf(@builtin(global_invocation_id) id: vec3u) {
    let size = textureDimensions(lut);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let n_v = (f32(id.x) + 0.5) / f32(size.x);
    let roughness = (f32(id.y) + 0.5) / f32(size.y);
    let v = vec3f(sqrt(1.0 - n_v * n_v), 0.0, n_v);
    let a = roughness * roughness;
    let n = max(params.samples, 1u);
    var ab = vec2f(0.0);
    for (var i = 0u; i < n; i++) {
        let h = ggx_half(hammersley(i, n), a);
        let l = reflect(-v, h);
        let n_l = max(l.z, 0.0);
        let n_h = max(h.z, 0.0);
        let v_h = max(dot(v, h), 0.0);
        if n_l > 0.0 {
            let g = smith_ibl(n_v, n_l, roughness) * v_h / max(n_h * n_v, 1e-4);
            let fc = pow(1.0 - v_h, 5.0);
            ab += vec2f((1.0 - fc) * g, fc * g);
        }
    }
    textureStore(lut, id.xy, vec4f(ab / f32(n), 0.0, 1.0));
}
