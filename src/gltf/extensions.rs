//! glTF extensions: which ones a file may require (checked here, before anything else, so
//! that a file refused for an extension says so first), and the extension data the `gltf`
//! crate does not hand over (`KHR_materials_unlit`, `KHR_texture_transform` on the normal and
//! occlusion textures), read from the file's JSON.

use serde_json::Value;

use super::Fault;
use crate::diag::Code;

/// The extensions tidegraph reads. A file requiring any other is refused (E0113).
pub const SUPPORTED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_unlit",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// One fault per required extension tidegraph does not support, at `extensionsRequired[i]`.
pub fn unsupported_required(root: &Value) -> Vec<Fault> {
    let Some(list) = root.get("extensionsRequired").and_then(Value::as_array) else { return Vec::new() };
    list.iter()
        .enumerate()
        .filter_map(|(i, name)| {
            let name = name.as_str().unwrap_or("(not a string)");
            (!SUPPORTED.contains(&name)).then(|| {
                Fault::new(
                    Code::GltfUnsupported,
                    &format!("extensionsRequired[{i}]"),
                    format!("the file requires extension \"{name}\", which tidegraph does not support"),
                )
            })
        })
        .collect()
}

/// Whether material `m` is `KHR_materials_unlit`.
pub fn unlit(root: &Value, m: usize) -> bool {
    root.pointer(&format!("/materials/{m}/extensions/KHR_materials_unlit")).is_some()
}

/// `KHR_texture_transform`'s offset, rotation, scale and texture coordinate set override.
pub type TextureTransform = ([f32; 2], f32, [f32; 2], Option<u32>);

/// A texture reference's `KHR_texture_transform` (offset, rotation, scale, texCoord), where
/// material `m`'s `slot` (`normalTexture`, `occlusionTexture`) has one.
pub fn texture_transform(root: &Value, m: usize, slot: &str) -> Option<TextureTransform> {
    let t = root.pointer(&format!("/materials/{m}/{slot}/extensions/KHR_texture_transform"))?;
    let pair = |key: &str, default: [f32; 2]| {
        t.get(key)
            .and_then(Value::as_array)
            .map_or(default, |a| [0, 1].map(|i| a.get(i).and_then(Value::as_f64).map_or(default[i], |x| x as f32)))
    };
    let rotation = t.get("rotation").and_then(Value::as_f64).unwrap_or(0.0) as f32;
    let tex_coord = t.get("texCoord").and_then(Value::as_u64).map(|c| c as u32);
    Some((pair("offset", [0.0, 0.0]), rotation, pair("scale", [1.0, 1.0]), tex_coord))
}
