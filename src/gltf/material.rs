//! glTF materials to scene materials: factors, textures by slot (`base_color`,
//! `metallic_roughness`, `normal`, `occlusion`, `emissive`), each with its coordinate set,
//! `KHR_texture_transform` (on every slot) and sampler; `KHR_materials_unlit`. A texture
//! without an image (glTF lets an extension give it) leaves its slot untextured.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::desc::{Address, AlphaMode, Filter};
use crate::scene::{Material, Pbr, SamplerInfo, TextureInfo};

/// The key a material names an image of this file by.
pub fn image_key(path: &Path, image: usize) -> PathBuf {
    PathBuf::from(format!("{}#images[{image}]", path.display()))
}

/// The file's materials, then glTF's default material.
pub fn materials(doc: &gltf::Document, raw: &serde_json::Value, path: &Path) -> Vec<Material> {
    let mut out: Vec<Material> = doc.materials().map(|m| material(doc, &m, raw, path)).collect();
    out.push(Material {
        name: "default".into(),
        textures: BTreeMap::new(),
        color: [1.0; 4],
        shininess: 32.0,
        specular: 0.5,
        uv_scale: 1.0,
        emissive: 0.0,
        pbr: Pbr::default(),
        texture_info: BTreeMap::new(),
    });
    out
}

/// The image a texture shows, where it has one (a texture's `source` is optional).
fn image_of(doc: &gltf::Document, t: &gltf::Texture) -> Option<usize> {
    let source = doc.as_json().textures.get(t.index())?.source.value();
    (source < doc.images().len()).then_some(source)
}

fn material(doc: &gltf::Document, m: &gltf::Material, raw: &serde_json::Value, path: &Path) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let strength = m.emissive_strength().unwrap_or(1.0);
    let e = m.emissive_factor();
    let mut textures = BTreeMap::new();
    let mut info = BTreeMap::new();
    let index = m.index().unwrap_or(usize::MAX);
    let mut add = |slot: &str, t: gltf::Texture, tex_coord: u32, transform: Option<Transform>| {
        if let Some(image) = image_of(doc, &t) {
            textures.insert(slot.to_owned(), image_key(path, image));
            info.insert(slot.to_owned(), texture_info(&t, tex_coord, transform));
        }
    };
    let crate_transform = |t: &gltf::texture::Info| {
        t.texture_transform().map(|tt| (tt.offset(), tt.rotation(), tt.scale(), tt.tex_coord()))
    };
    if let Some(t) = pbr.base_color_texture() {
        add("base_color", t.texture(), t.tex_coord(), crate_transform(&t));
    }
    if let Some(t) = pbr.metallic_roughness_texture() {
        add("metallic_roughness", t.texture(), t.tex_coord(), crate_transform(&t));
    }
    if let Some(t) = m.emissive_texture() {
        add("emissive", t.texture(), t.tex_coord(), crate_transform(&t));
    }
    let mut normal_scale = 1.0;
    if let Some(n) = m.normal_texture() {
        normal_scale = n.scale();
        let tt = super::extensions::texture_transform(raw, index, "normalTexture");
        add("normal", n.texture(), n.tex_coord(), tt);
    }
    let mut occlusion_strength = 1.0;
    if let Some(o) = m.occlusion_texture() {
        occlusion_strength = o.strength();
        let tt = super::extensions::texture_transform(raw, index, "occlusionTexture");
        add("occlusion", o.texture(), o.tex_coord(), tt);
    }
    let base = pbr.base_color_factor();
    Material {
        name: m.name().map_or_else(|| format!("material{}", m.index().unwrap_or(0)), str::to_owned),
        textures,
        color: base,
        shininess: 32.0,
        specular: 0.5,
        uv_scale: 1.0,
        emissive: 0.0,
        pbr: Pbr {
            base_color: base,
            metallic: pbr.metallic_factor(),
            roughness: pbr.roughness_factor(),
            normal_scale,
            occlusion_strength,
            emissive: [e[0] * strength, e[1] * strength, e[2] * strength],
            alpha: match m.alpha_mode() {
                gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
                gltf::material::AlphaMode::Mask => AlphaMode::Mask,
                gltf::material::AlphaMode::Blend => AlphaMode::Blend,
            },
            alpha_cutoff: m.alpha_cutoff().unwrap_or(0.5),
            double_sided: m.double_sided(),
            unlit: super::extensions::unlit(raw, index),
        },
        texture_info: info,
    }
}

/// `KHR_texture_transform`: offset, rotation (radians), scale, and the coordinate set it
/// overrides.
type Transform = ([f32; 2], f32, [f32; 2], Option<u32>);

fn texture_info(t: &gltf::Texture, texcoord: u32, transform: Option<Transform>) -> TextureInfo {
    let s = t.sampler();
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Address::ClampToEdge,
        WrappingMode::MirroredRepeat => Address::MirrorRepeat,
        WrappingMode::Repeat => Address::Repeat,
    };
    let sampler = SamplerInfo {
        mag: match s.mag_filter() {
            Some(MagFilter::Nearest) => Filter::Nearest,
            _ => Filter::Linear,
        },
        min: match s.min_filter() {
            Some(MinFilter::Nearest | MinFilter::NearestMipmapNearest | MinFilter::NearestMipmapLinear) => {
                Filter::Nearest
            }
            _ => Filter::Linear,
        },
        wrap: [wrap(s.wrap_s()), wrap(s.wrap_t())],
        // glTF's default (no filter given) is the implementation's: blend levels.
        mipmap: match s.min_filter() {
            Some(MinFilter::Nearest | MinFilter::Linear) => None,
            Some(MinFilter::NearestMipmapNearest | MinFilter::LinearMipmapNearest) => Some(Filter::Nearest),
            _ => Some(Filter::Linear),
        },
    };
    let mut info = TextureInfo { texcoord, sampler, ..Default::default() };
    if let Some(([ox, oy], r, [sx, sy], tex_coord)) = transform {
        // uv' = T * R * S * uv, as KHR_texture_transform defines it.
        let (sin, cos) = r.sin_cos();
        info.transform = [[cos * sx, sin * sy, ox], [-sin * sx, cos * sy, oy]];
        if let Some(tc) = tex_coord {
            info.texcoord = tc;
        }
    }
    info
}
