// Copies the scene's lights as a render pass sees them, from `SceneLights` and from
// `TgFrame.lights`, into a buffer the test reads back: one fragment writes them all.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(0) @binding(1) var<storage, read> lights: array<TgLight>;
@group(0) @binding(2) var<storage, read_write> grabbed: array<TgLight>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    let n = arrayLength(&lights);
    for (var i = 0u; i < n; i++) {
        grabbed[i] = lights[i];
        grabbed[n + i] = frame.lights[i];
    }
    return vec4f(1.0);
}
