// Before culling: every batch's draw arguments with no instances yet, and the culling
// dispatch's workgroup count (one thread per object, 64 to a workgroup).

struct DrawArgs {
    index_count: u32,
    instance_count: u32,
    first_index: u32,
    base_vertex: i32,
    first_instance: u32,
}

@group(0) @binding(1) var<storage, read> objects: array<TgInstance>;
@group(0) @binding(2) var<storage, read> batches: array<TgBatch>;
@group(0) @binding(3) var<storage, read_write> args: array<DrawArgs>;
@group(0) @binding(4) var<storage, read_write> dispatch: array<u32, 3>;

@compute @workgroup_size(64)
fn cs_main(@builtin(local_invocation_index) t: u32) {
    // One workgroup walks every batch.
    for (var b = t; b < arrayLength(&batches); b += 64u) {
        let batch = batches[b];
        args[b] = DrawArgs(batch.index_count, 0u, batch.first_index, batch.base_vertex, batch.first);
    }
    if t == 0u {
        dispatch[0] = (arrayLength(&objects) + 63u) / 64u;
        dispatch[1] = 1u;
        dispatch[2] = 1u;
    }
}
