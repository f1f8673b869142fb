// Temporal anti-aliasing: this frame's jittered colour blended into last frame's result,
// fetched where the motion vector says the point was. Last frame's colour is clamped to the
// range of this frame's 3x3 neighbourhood, so what was uncovered or changed does not ghost.
// Where there is no history (the first frame, after a resize or a camera cut) or the point
// came from off screen, this frame's colour is taken alone.
//
// Two entry points of one resolve: `fs_main` for a full-screen render pass, and `cs_main`
// for a compute pass writing `resolved` (binding 6), which skips the raster units.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var current: texture_2d<f32>;
@group(0) @binding(2) var motion: texture_2d<f32>;
@group(0) @binding(3) var history: texture_2d<f32>;
@group(0) @binding(4) var linear: sampler;
@group(0) @binding(5) var<uniform> params: TaaParams;
@group(0) @binding(6) var resolved: texture_storage_2d<rgba16float, write>;

struct TaaParams {
    // The weight of this frame once there is history.
    blend: f32,
}

fn resolve(p: vec2i) -> vec4f {
    let last = vec2i(frame.target_size.xy) - 1;
    let now = textureLoad(current, p, 0).rgb;
    var lo = now;
    var hi = now;
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            let c = textureLoad(current, clamp(p + vec2i(x, y), vec2i(0), last), 0).rgb;
            lo = min(lo, c);
            hi = max(hi, c);
        }
    }
    let uv = (vec2f(p) + 0.5) * frame.target_size.zw;
    let from_uv = uv - textureLoad(motion, p, 0).xy;
    let inside = all(from_uv >= vec2f(0.0)) && all(from_uv <= vec2f(1.0));
    let before = clamp(textureSampleLevel(history, linear, from_uv, 0.0).rgb, lo, hi);
    let w = select(1.0, params.blend, frame.frame.y == 1u && inside);
    return vec4f(mix(before, now, w), 1.0);
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    return resolve(vec2i(pos.xy));
}

@compute @workgroup_size(8, 8, 1)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    if all(id.xy < textureDimensions(resolved)) {
        textureStore(resolved, vec2i(id.xy), resolve(vec2i(id.xy)));
    }
}
