//! glTF materials to scene materials: factors, textures by slot (`base_color`,
//! `metallic_roughness`, `normal`, `occlusion`, `emissive`), each with its coordinate set,
//! `KHR_texture_transform` and sampler.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::desc::{Address, AlphaMode, Filter};
use crate::scene::{Material, Pbr, SamplerInfo, TextureInfo};

/// The key a material names an image of this file by.
pub fn image_key(path: &Path, image: usize) -> PathBuf {
    PathBuf::from(format!("{}#images[{image}]", path.display()))
}

/// The file's materials, then glTF's default material.
pub fn materials(doc: &gltf::Document, path: &Path) -> Vec<Material> {
    let mut out: Vec<Material> = doc.materials().map(|m| material(&m, path)).collect();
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

fn material(m: &gltf::Material, path: &Path) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let strength = m.emissive_strength().unwrap_or(1.0);
    let e = m.emissive_factor();
    let mut textures = BTreeMap::new();
    let mut info = BTreeMap::new();
    let mut add = |slot: &str, t: Option<gltf::texture::Info>| {
        if let Some(t) = t {
            {
                let image = t.texture().source().index();
                textures.insert(slot.to_owned(), image_key(path, image));
                info.insert(slot.to_owned(), texture_info(&t.texture(), t.tex_coord(), t.texture_transform()));
            }
        }
    };
    add("base_color", pbr.base_color_texture());
    add("metallic_roughness", pbr.metallic_roughness_texture());
    add("emissive", m.emissive_texture());
    let mut normal_scale = 1.0;
    if let Some(n) = m.normal_texture() {
        normal_scale = n.scale();
        {
            let image = n.texture().source().index();
            textures.insert("normal".into(), image_key(path, image));
            info.insert("normal".into(), texture_info(&n.texture(), n.tex_coord(), None));
        }
    }
    let mut occlusion_strength = 1.0;
    if let Some(o) = m.occlusion_texture() {
        occlusion_strength = o.strength();
        {
            let image = o.texture().source().index();
            textures.insert("occlusion".into(), image_key(path, image));
            info.insert("occlusion".into(), texture_info(&o.texture(), o.tex_coord(), None));
        }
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
        },
        texture_info: info,
    }
}

fn texture_info(t: &gltf::Texture, texcoord: u32, transform: Option<gltf::texture::TextureTransform>) -> TextureInfo {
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
    if let Some(tt) = transform {
        // uv' = T * R * S * uv, as KHR_texture_transform defines it.
        let ([ox, oy], r, [sx, sy]) = (tt.offset(), tt.rotation(), tt.scale());
        let (sin, cos) = r.sin_cos();
        info.transform = [[cos * sx, sin * sy, ox], [-sin * sx, cos * sy, oy]];
        if let Some(tc) = tt.tex_coord() {
            info.texcoord = tc;
        }
    }
    info
}
