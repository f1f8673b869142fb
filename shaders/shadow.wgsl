// Shadow maps: a depth-only pipeline (`fragment: None`) that draws objects from a light's
// view. TgFrame holds the light's view and projection in a light-view pass.

@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;

@vertex
fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}
