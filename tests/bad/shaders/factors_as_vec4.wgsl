// Declares the material factors as a plain vec4f instead of TgMaterial.
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var<uniform> factors: vec4f;
@vertex fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}
@fragment fn fs_main() -> @location(0) vec4f { return factors; }
