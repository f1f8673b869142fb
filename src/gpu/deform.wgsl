// Deforming meshes (gpu/deform.rs): each vertex of a mesh as loaded, moved by its morph
// targets' displacements at this frame's weights, then skinned by its joints' matrices,
// written into the vertex buffers every pass draws from (position and normal of the
// interleaved stream, the tangent stream).

struct Params {
    // Vertices, morph targets, joints; the fourth is padding.
    counts: vec4u,
    // The weights of targets 0..3 and 4..7.
    weights: array<vec4f, 2>,
}

@group(0) @binding(0) var<uniform> params: Params;
// Five per vertex: position and uv.x, normal and uv.y, tangent, joints (bits), joint weights.
@group(0) @binding(1) var<storage, read> rest: array<vec4f>;
// Two per target and vertex: position and normal displacements.
@group(0) @binding(2) var<storage, read> deltas: array<vec4f>;
@group(0) @binding(3) var<storage, read> joints: array<mat4x4f>;
// The interleaved stream, eight floats a vertex: position, normal, uv.
@group(0) @binding(4) var<storage, read_write> vertices: array<f32>;
@group(0) @binding(5) var<storage, read_write> tangents: array<vec4f>;

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let v = id.x;
    let count = params.counts.x;
    if v >= count {
        return;
    }
    var p = rest[5u * v].xyz;
    var n = rest[5u * v + 1u].xyz;
    let t = rest[5u * v + 2u];
    for (var k = 0u; k < params.counts.y; k++) {
        let w = params.weights[k / 4u][k % 4u];
        p += deltas[2u * (k * count + v)].xyz * w;
        n += deltas[2u * (k * count + v) + 1u].xyz * w;
    }
    var tangent = t.xyz;
    if params.counts.z > 0u {
        let j = bitcast<vec4u>(rest[5u * v + 3u]);
        let jw = rest[5u * v + 4u];
        let last = params.counts.z - 1u;
        let m = joints[min(j.x, last)] * jw.x + joints[min(j.y, last)] * jw.y + joints[min(j.z, last)] * jw.z
            + joints[min(j.w, last)] * jw.w;
        p = (m * vec4f(p, 1.0)).xyz;
        let m3 = mat3x3f(m[0].xyz, m[1].xyz, m[2].xyz);
        n = m3 * n;
        tangent = m3 * tangent;
    }
    let at = 8u * v;
    vertices[at] = p.x;
    vertices[at + 1u] = p.y;
    vertices[at + 2u] = p.z;
    let nn = normalize(n + vec3f(0.0, 1e-12, 0.0));
    vertices[at + 3u] = nn.x;
    vertices[at + 4u] = nn.y;
    vertices[at + 5u] = nn.z;
    tangents[v] = vec4f(normalize(tangent + vec3f(1e-12, 0.0, 0.0)), t.w);
}
