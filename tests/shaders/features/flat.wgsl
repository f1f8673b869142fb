// Objects in their material's colour, unlit.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;

@vertex
fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4f {
    return object.color;
}
