//! Textures, samplers, meshes and material images on the device.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use wgpu::util::DeviceExt;

use super::image_texels::image_texels;
use super::mipgen::MipGenerator;
use super::GpuError;
use crate::desc::{full_chain, Address, Compare, Dimension, Filter, Format, SamplerDesc, TextureDesc, TextureKind};
use crate::layouts::{MaterialUniforms, TextureRefUniform, MATERIAL_SLOTS};
use crate::plan::PassNode;
use crate::scene::MeshData;

/// A texture and its default view.
pub struct GpuTexture {
    /// The texture.
    pub texture: wgpu::Texture,
    /// A view of all of it.
    pub view: wgpu::TextureView,
}

/// Usage flags from how the passes use each texture: attachments render, inputs sample,
/// storage inputs store; every single-sampled texture can be copied out (for dumps).
/// `storage`, `attachment` and `copied` say which textures some pass writes as storage,
/// draws into or copies into.
pub fn usages(
    textures: &[TextureDesc],
    passes: &[PassNode],
    storage: &[bool],
    attachment: &[bool],
    copied: &[bool],
) -> Vec<wgpu::TextureUsages> {
    use wgpu::TextureUsages as U;
    let mut out: Vec<U> = textures
        .iter()
        .map(|t| match t.kind {
            TextureKind::Image(_) => U::TEXTURE_BINDING | U::COPY_DST | U::COPY_SRC,
            _ if t.samples == 1 => U::COPY_SRC,
            _ => U::empty(),
        })
        .collect();
    for p in passes {
        for r in &p.reads {
            out[r.texture] |= U::TEXTURE_BINDING;
        }
        for &(w, _) in &p.writes {
            let w = w.texture;
            if storage[w] {
                out[w] |= U::STORAGE_BINDING;
            }
            if copied[w] {
                out[w] |= U::COPY_DST;
            }
            if attachment[w] || !(storage[w] || copied[w]) {
                out[w] |= U::RENDER_ATTACHMENT;
            }
        }
    }
    out
}

/// Creates a graph texture in `format` (its own, or the linear one of a shared slot), checking
/// the device's size limit first.
pub fn create_texture(
    device: &wgpu::Device,
    desc: &TextureDesc,
    format: wgpu::TextureFormat,
    size: (u32, u32),
    usage: wgpu::TextureUsages,
    view_formats: &[wgpu::TextureFormat],
) -> Result<wgpu::Texture, GpuError> {
    let limits = device.limits();
    let limit =
        if desc.dimension == Dimension::D3 { limits.max_texture_dimension_3d } else { limits.max_texture_dimension_2d };
    if size.0 > limit || size.1 > limit {
        return Err(GpuError::TooLarge { texture: desc.name.clone(), width: size.0, height: size.1, limit });
    }
    let mips = desc.mip_count(size);
    let chain = full_chain(desc.max_edge(size));
    if mips > chain {
        return Err(GpuError::Shape {
            texture: desc.name.clone(),
            message: format!(
                "{mips} mip levels were asked for, but at {}x{} its full chain has {chain}",
                size.0, size.1
            ),
        });
    }
    if matches!(desc.dimension, Dimension::Cube | Dimension::CubeArray) && size.0 != size.1 {
        return Err(GpuError::Shape {
            texture: desc.name.clone(),
            message: format!("a cube's faces are square, not {}x{}", size.0, size.1),
        });
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&desc.name),
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: desc.layer_count() },
        mip_level_count: mips,
        sample_count: desc.samples,
        dimension: if desc.dimension == Dimension::D3 {
            wgpu::TextureDimension::D3
        } else {
            wgpu::TextureDimension::D2
        },
        format,
        usage,
        view_formats,
    });
    Ok(texture)
}

/// Decodes an image file.
pub fn decode_image(path: &Path) -> Result<image::DynamicImage, GpuError> {
    crate::source::read_image(path).map_err(|message| GpuError::Image { path: path.display().to_string(), message })
}

/// Uploads a decoded image as a texture of `format`, converted to it (see
/// [`image_texels`](super::image_texels::image_texels)). With `mips`, it has that many
/// levels, generated from the file's.
pub fn upload_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    img: &image::DynamicImage,
    format: Format,
    usage: wgpu::TextureUsages,
    mips: Option<(u32, &MipGenerator)>,
) -> Result<GpuTexture, GpuError> {
    let texels = image_texels(img, format).ok_or_else(|| GpuError::Image {
        path: label.to_owned(),
        message: format!("an image cannot be uploaded as {format:?}"),
    })?;
    let levels = mips.map_or(1, |m| m.0);
    let chain = full_chain(img.width().max(img.height()));
    if levels > chain {
        return Err(GpuError::Shape {
            texture: label.to_owned(),
            message: format!(
                "{levels} mip levels were asked for, but its {}x{} file has {chain}",
                img.width(),
                img.height()
            ),
        });
    }
    // Levels are drawn from the ones above them.
    let usage = if levels > 1 { usage | wgpu::TextureUsages::RENDER_ATTACHMENT } else { usage };
    let size = wgpu::Extent3d { width: img.width(), height: img.height(), depth_or_array_layers: 1 };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: format.to_wgpu(),
        usage: usage | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        &texels,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(texels.len() as u32 / img.height().max(1)),
            rows_per_image: None,
        },
        size,
    );
    if let Some((_, generator)) = mips {
        generator.generate(device, queue, &texture);
    }
    let view = texture.create_view(&Default::default());
    Ok(GpuTexture { texture, view })
}

/// Material images by file, uploaded once, plus a white fallback for missing slots; each
/// material's `TgMaterial` block and its textures' samplers.
pub struct MaterialImages {
    by_path: HashMap<(PathBuf, bool), GpuTexture>,
    /// A 1x1 white texture.
    pub white: GpuTexture,
    /// Per scene material, its factors.
    pub factors: Vec<wgpu::Buffer>,
    /// Material texture samplers by description.
    pub samplers: HashMap<crate::scene::SamplerInfo, wgpu::Sampler>,
}

impl MaterialImages {
    /// An empty cache.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Self, GpuError> {
        let img = image::DynamicImage::ImageRgba8(image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])));
        let white =
            upload_image(device, queue, "white", &img, Format::Rgba8Unorm, wgpu::TextureUsages::TEXTURE_BINDING, None)?;
        Ok(MaterialImages { by_path: HashMap::new(), white, factors: Vec::new(), samplers: HashMap::new() })
    }

    /// Every material's `TgMaterial` buffer and its textures' samplers (and the default one).
    pub fn prepare(&mut self, device: &wgpu::Device, materials: &[crate::scene::Material]) {
        self.factors = materials
            .iter()
            .map(|m| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&m.name),
                    contents: bytemuck::bytes_of(&MaterialUniforms::of(m)),
                    usage: wgpu::BufferUsages::UNIFORM,
                })
            })
            .collect();
        let infos = materials.iter().flat_map(|m| m.texture_info.values().map(|i| i.sampler));
        for info in infos.chain([crate::scene::SamplerInfo::default()]) {
            self.samplers.entry(info).or_insert_with(|| {
                let desc = SamplerDesc {
                    name: "material".into(),
                    filter: info.mag,
                    address: info.wrap[0],
                    compare: None,
                    mipmap: Filter::Nearest,
                };
                let mut s = sampler_descriptor(&desc);
                s.min_filter = filter_mode(info.min);
                match info.mipmap {
                    Some(f) => s.mipmap_filter = mipmap_mode(f),
                    // Level 0 only, as the file asks.
                    None => s.lod_max_clamp = 0.0,
                }
                s.address_mode_v = address_mode(info.wrap[1]);
                device.create_sampler(&s)
            });
        }
    }

    /// The sampler of a material's texture slot (the default where it has none).
    pub fn sampler(&self, m: &crate::scene::Material, slot: &str) -> Option<&wgpu::Sampler> {
        let info = m.texture_info.get(slot).map(|i| i.sampler).unwrap_or_default();
        self.samplers.get(&info)
    }

    /// Takes a texture the application made as the image at `path`, read as sRGB or not.
    pub fn insert_app_texture(&mut self, path: &Path, srgb: bool, texture: &wgpu::Texture) {
        let view = texture.create_view(&Default::default());
        self.by_path.insert((path.to_path_buf(), srgb), GpuTexture { texture: texture.clone(), view });
    }

    /// Loads an image file once; `decoded` is its image where the scene has decoded it
    /// already (glTF textures), which gets its full mip chain. RON materials' images keep
    /// one level, as the showcase's pictures (and its hand-written baseline) were made.
    pub fn load(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: &Path,
        srgb: bool,
        decoded: Option<&image::DynamicImage>,
        mipgen: &MipGenerator,
    ) -> Result<(), GpuError> {
        if let std::collections::hash_map::Entry::Vacant(slot) = self.by_path.entry((path.to_path_buf(), srgb)) {
            let owned;
            let img = match decoded {
                Some(img) => img,
                None => {
                    owned = decode_image(path)?;
                    &owned
                }
            };
            let format = if srgb { Format::Rgba8UnormSrgb } else { Format::Rgba8Unorm };
            let mips = decoded.map(|i| (full_chain(i.width().max(i.height())), mipgen));
            let t = upload_image(
                device,
                queue,
                &path.display().to_string(),
                img,
                format,
                wgpu::TextureUsages::TEXTURE_BINDING,
                mips,
            )?;
            slot.insert(t);
        }
        Ok(())
    }

    /// The view of a loaded image; white for a missing slot.
    pub fn view(&self, path: Option<&Path>, srgb: bool) -> &wgpu::TextureView {
        path.and_then(|p| self.by_path.get(&(p.to_path_buf(), srgb))).map_or(&self.white.view, |t| &t.view)
    }
}

/// A sampler from its description.
pub fn create_sampler(device: &wgpu::Device, s: &SamplerDesc) -> wgpu::Sampler {
    device.create_sampler(&sampler_descriptor(s))
}

fn filter_mode(f: Filter) -> wgpu::FilterMode {
    match f {
        Filter::Linear => wgpu::FilterMode::Linear,
        Filter::Nearest => wgpu::FilterMode::Nearest,
    }
}

fn mipmap_mode(f: Filter) -> wgpu::MipmapFilterMode {
    match f {
        Filter::Linear => wgpu::MipmapFilterMode::Linear,
        Filter::Nearest => wgpu::MipmapFilterMode::Nearest,
    }
}

fn address_mode(a: Address) -> wgpu::AddressMode {
    match a {
        Address::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        Address::Repeat => wgpu::AddressMode::Repeat,
        Address::MirrorRepeat => wgpu::AddressMode::MirrorRepeat,
    }
}

fn sampler_descriptor(s: &SamplerDesc) -> wgpu::SamplerDescriptor<'_> {
    let (filter, address) = (filter_mode(s.filter), address_mode(s.address));
    wgpu::SamplerDescriptor {
        label: Some(&s.name),
        address_mode_u: address,
        address_mode_v: address,
        address_mode_w: address,
        mag_filter: filter,
        min_filter: filter,
        mipmap_filter: mipmap_mode(s.mipmap),
        compare: s.compare.map(compare),
        ..Default::default()
    }
}

/// The wgpu comparison.
pub fn compare(c: Compare) -> wgpu::CompareFunction {
    use wgpu::CompareFunction as F;
    match c {
        Compare::Never => F::Never,
        Compare::Less => F::Less,
        Compare::LessEqual => F::LessEqual,
        Compare::Equal => F::Equal,
        Compare::Greater => F::Greater,
        Compare::GreaterEqual => F::GreaterEqual,
        Compare::NotEqual => F::NotEqual,
        Compare::Always => F::Always,
    }
}

/// A mesh's vertex and index buffers.
pub struct GpuMesh {
    /// Position, normal, uv0, interleaved.
    pub vertices: wgpu::Buffer,
    /// Tangents.
    pub tangents: wgpu::Buffer,
    /// Second texture coordinates (the first where the mesh has none).
    pub uv1: wgpu::Buffer,
    /// Colours (white where the mesh has none).
    pub colors: wgpu::Buffer,
    /// Indices (u32).
    pub indices: wgpu::Buffer,
    /// Index count.
    pub count: u32,
}

impl GpuMesh {
    /// Uploads a mesh. A deforming mesh's vertex and tangent streams are storage buffers
    /// too, which `gpu/deform.rs` writes each frame.
    pub fn new(device: &wgpu::Device, m: &MeshData) -> GpuMesh {
        let posed = if m.deforms { wgpu::BufferUsages::STORAGE } else { wgpu::BufferUsages::empty() };
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&m.name),
            contents: bytemuck::cast_slice(&m.vertices),
            usage: wgpu::BufferUsages::VERTEX | posed,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&m.name),
            contents: bytemuck::cast_slice(&m.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let stream = |bytes: &[u8], label: &str| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                // wgpu refuses empty vertex buffers: a mesh without vertices gets 16 bytes.
                contents: if bytes.is_empty() { &[0; 16] } else { bytes },
                usage: wgpu::BufferUsages::VERTEX,
            })
        };
        let n = m.vertices.len();
        // Without a second set, the first stands in (validation refuses materials that need
        // a set the mesh lacks); without colours, white.
        let uv1 = if m.uv1.len() == n {
            stream(bytemuck::cast_slice(&m.uv1), "uv1")
        } else {
            let uv0: Vec<[f32; 2]> = m.vertices.iter().map(|v| v.uv).collect();
            stream(bytemuck::cast_slice(&uv0), "uv1")
        };
        let colors = if m.colors.len() == n {
            stream(bytemuck::cast_slice(&m.colors), "colours")
        } else {
            stream(bytemuck::cast_slice(&vec![[1.0f32; 4]; n]), "colours")
        };
        let tangents = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("tangents"),
            contents: if m.tangents.is_empty() { &[0; 16] } else { bytemuck::cast_slice(&m.tangents) },
            usage: wgpu::BufferUsages::VERTEX | posed,
        });
        GpuMesh { vertices, tangents, uv1, colors, indices, count: m.indices.len() as u32 }
    }

    /// The buffer of one vertex stream.
    pub(super) fn stream(&self, s: super::vertex::Stream) -> &wgpu::Buffer {
        use super::vertex::Stream;
        match s {
            Stream::Interleaved => &self.vertices,
            Stream::Tangent => &self.tangents,
            Stream::Uv1 => &self.uv1,
            Stream::Color => &self.colors,
        }
    }
}

impl MaterialUniforms {
    /// A scene material's block.
    pub fn of(m: &crate::scene::Material) -> MaterialUniforms {
        let p = &m.pbr;
        let mut textures = [TextureRefUniform::default(); 5];
        for (t, slot) in textures.iter_mut().zip(MATERIAL_SLOTS) {
            let info = m.texture_info.get(slot).copied().unwrap_or_default();
            let [a, b] = info.transform;
            let has = if m.textures.contains_key(slot) { 1.0 } else { 0.0 };
            *t = TextureRefUniform { u: [a[0], a[1], a[2], info.texcoord as f32], v: [b[0], b[1], b[2], has] };
        }
        let mode = match p.alpha {
            crate::desc::AlphaMode::Opaque => 0.0,
            crate::desc::AlphaMode::Mask => 1.0,
            crate::desc::AlphaMode::Blend => 2.0,
        };
        MaterialUniforms {
            base_color: p.base_color,
            emissive: [p.emissive[0], p.emissive[1], p.emissive[2], 0.0],
            params: [p.metallic, p.roughness, p.normal_scale, p.occlusion_strength],
            alpha: [p.alpha_cutoff, mode, if p.double_sided { 1.0 } else { 0.0 }, if p.unlit { 1.0 } else { 0.0 }],
            textures,
        }
    }
}
