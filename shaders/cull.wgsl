// Frustum culling: each object whose world box reaches into the camera's view joins its
// batch's instances, at the batch's place in the visible list.

struct DrawArgs {
    index_count: u32,
    instance_count: atomic<u32>,
    first_index: u32,
    base_vertex: i32,
    first_instance: u32,
}

@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var<storage, read> objects: array<TgInstance>;
@group(0) @binding(2) var<storage, read> batches: array<TgBatch>;
@group(0) @binding(3) var<storage, read_write> args: array<DrawArgs>;
@group(0) @binding(4) var<storage, read_write> visible: array<u32>;

// Whether the box reaches the inside of plane p (xyz . x + w >= 0): its corner farthest
// along the normal does.
fn reaches(p: vec4f, lo: vec3f, hi: vec3f) -> bool {
    let corner = select(lo, hi, p.xyz >= vec3f(0.0));
    return dot(p.xyz, corner) + p.w >= 0.0;
}

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&objects) {
        return;
    }
    let o = objects[i];
    // The frustum's planes from the rows of view_proj (clip z from 0 to w).
    let m = transpose(frame.view_proj);
    let planes = array<vec4f, 6>(m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[2], m[3] - m[2]);
    for (var k = 0; k < 6; k++) {
        if !reaches(planes[k], o.bounds_min.xyz, o.bounds_max.xyz) {
            return;
        }
    }
    let b = o.ids.z;
    let slot = atomicAdd(&args[b].instance_count, 1u);
    visible[batches[b].first + slot] = i;
}
