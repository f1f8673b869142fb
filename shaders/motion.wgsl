// Motion vectors: how far each drawn point moved on screen since the last frame, in texture
// coordinates (this frame's minus last frame's), from the previous world and view-projection
// matrices. The sub-pixel jitter is taken out of this frame's position, so a still scene has
// no motion.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;

struct VsOut {
    @builtin(position) clip: vec4f,
    @location(0) now: vec4f,
    @location(1) before: vec4f,
}

@vertex
fn vs_main(@location(0) position: vec3f) -> VsOut {
    let clip = frame.view_proj * object.world * vec4f(position, 1.0);
    let now = vec4f(clip.xy - frame.jitter.xy * clip.w, clip.zw);
    let before = frame.prev_view_proj * object.prev_world * vec4f(position, 1.0);
    return VsOut(clip, now, before);
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let now = in.now.xy / in.now.w;
    let before = in.before.xy / in.before.w;
    // Clip space has y up, texture coordinates y down.
    return vec4f((now - before) * vec2f(0.5, -0.5), 0.0, 1.0);
}
