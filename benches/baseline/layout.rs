//! The shaders, their bind group layouts and bind groups, and the three pipelines.

use std::num::NonZeroU64;

use super::scene::WaterParams;
use super::uniforms::{FrameBlock, LightBlock, ObjectBlock};
use super::{COLOR, DEPTH};

// Each shader with the prelude's one copy after it.
const LIT_CLIP: &str = concat!(include_str!("lit_clip.wgsl"), "\n", include_str!("prelude.wgsl"));
const LIT_DISCARD: &str = concat!(include_str!("lit_discard.wgsl"), "\n", include_str!("prelude.wgsl"));
const WATER: &str = concat!(include_str!("water.wgsl"), "\n", include_str!("prelude.wgsl"));

/// Parses and validates the shaders with naga, and checks that the Rust blocks have the
/// sizes naga lays the WGSL structs out with.
pub fn check_shaders(clip_distances: bool) -> Result<(), String> {
    let (lit, caps) = if clip_distances {
        (LIT_CLIP, naga::valid::Capabilities::CLIP_DISTANCES)
    } else {
        (LIT_DISCARD, naga::valid::Capabilities::empty())
    };
    let sizes = [
        ("TgFrame", std::mem::size_of::<FrameBlock>()),
        ("TgObject", std::mem::size_of::<ObjectBlock>()),
        ("TgLight", std::mem::size_of::<LightBlock>()),
        ("WaterParams", std::mem::size_of::<WaterParams>()),
    ];
    for (name, text) in [("lit", lit), ("water", WATER)] {
        let module =
            naga::front::wgsl::parse_str(text).map_err(|e| format!("{name}.wgsl: {}", e.emit_to_string(text)))?;
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps)
            .validate(&module)
            .map_err(|e| format!("{name}.wgsl: {}", e.emit_to_string(text)))?;
        // Each struct's size, as naga lays it out.
        for ty in module.types.iter().map(|(_, ty)| ty) {
            let (Some(found), naga::TypeInner::Struct { span, .. }) = (ty.name.as_deref(), &ty.inner) else {
                continue;
            };
            if let Some((_, rust)) = sizes.iter().find(|(n, _)| *n == found) {
                if *span as usize != *rust {
                    return Err(format!("{name}.wgsl: `{found}` is {span} bytes, its Rust block {rust}"));
                }
            }
        }
    }
    Ok(())
}

fn entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry { binding, visibility: wgpu::ShaderStages::VERTEX_FRAGMENT, ty, count: None }
}

fn uniform<T>(dynamic: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: dynamic,
        min_binding_size: NonZeroU64::new(std::mem::size_of::<T>() as u64),
    }
}

fn texture(sample_type: wgpu::TextureSampleType) -> wgpu::BindingType {
    wgpu::BindingType::Texture { sample_type, view_dimension: wgpu::TextureViewDimension::D2, multisampled: false }
}

const FILTERABLE: wgpu::TextureSampleType = wgpu::TextureSampleType::Float { filterable: true };
const SAMPLER: wgpu::BindingType = wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering);

/// A block of `T` at `offset` of `buffer`.
fn block<T>(buffer: &wgpu::Buffer, offset: usize) -> wgpu::BindingResource<'_> {
    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
        buffer,
        offset: offset as u64,
        size: NonZeroU64::new(std::mem::size_of::<T>() as u64),
    })
}

fn group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    resources: Vec<wgpu::BindingResource<'_>>,
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> =
        resources.into_iter().zip(0..).map(|(resource, binding)| wgpu::BindGroupEntry { binding, resource }).collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout, entries: &entries })
}

/// What the water pass reads.
pub struct WaterInputs<'a> {
    pub frames: &'a wgpu::Buffer,
    pub frame_at: usize,
    pub params_at: usize,
    pub reflection: &'a wgpu::TextureView,
    pub refraction: &'a wgpu::TextureView,
    pub refraction_depth: &'a wgpu::TextureView,
    pub normal_map: &'a wgpu::TextureView,
    pub screen: &'a wgpu::Sampler,
    pub tiling: &'a wgpu::Sampler,
}

pub struct Layouts {
    /// lit.wgsl group 0: the frame block.
    lit_frame: wgpu::BindGroupLayout,
    /// lit.wgsl group 1: the object block, diffuse and specular maps, their sampler.
    lit_material: wgpu::BindGroupLayout,
    /// water.wgsl group 0: frame block, parameters, the two pictures, the refraction's
    /// depth, the normal map and two samplers.
    water_frame: wgpu::BindGroupLayout,
    /// water.wgsl group 1: the object block.
    water_object: wgpu::BindGroupLayout,
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Layouts {
        let layout = |entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: None, entries })
        };
        Layouts {
            lit_frame: layout(&[entry(0, uniform::<FrameBlock>(false))]),
            lit_material: layout(&[
                entry(0, uniform::<ObjectBlock>(true)),
                entry(1, texture(FILTERABLE)),
                entry(2, texture(FILTERABLE)),
                entry(3, SAMPLER),
            ]),
            water_frame: layout(&[
                entry(0, uniform::<FrameBlock>(false)),
                entry(1, uniform::<WaterParams>(false)),
                entry(2, texture(FILTERABLE)),
                entry(3, texture(FILTERABLE)),
                entry(4, texture(wgpu::TextureSampleType::Depth)),
                entry(5, texture(FILTERABLE)),
                entry(6, SAMPLER),
                entry(7, SAMPLER),
            ]),
            water_object: layout(&[entry(0, uniform::<ObjectBlock>(true))]),
        }
    }

    pub fn lit_frame_group(&self, device: &wgpu::Device, frames: &wgpu::Buffer, at: usize) -> wgpu::BindGroup {
        group(device, &self.lit_frame, vec![block::<FrameBlock>(frames, at)])
    }

    pub fn material_group(
        &self,
        device: &wgpu::Device,
        objects: &wgpu::Buffer,
        diffuse: &wgpu::TextureView,
        specular: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        group(
            device,
            &self.lit_material,
            vec![
                block::<ObjectBlock>(objects, 0),
                wgpu::BindingResource::TextureView(diffuse),
                wgpu::BindingResource::TextureView(specular),
                wgpu::BindingResource::Sampler(sampler),
            ],
        )
    }

    pub fn water_frame_group(&self, device: &wgpu::Device, w: &WaterInputs) -> wgpu::BindGroup {
        group(
            device,
            &self.water_frame,
            vec![
                block::<FrameBlock>(w.frames, w.frame_at),
                block::<WaterParams>(w.frames, w.params_at),
                wgpu::BindingResource::TextureView(w.reflection),
                wgpu::BindingResource::TextureView(w.refraction),
                wgpu::BindingResource::TextureView(w.refraction_depth),
                wgpu::BindingResource::TextureView(w.normal_map),
                wgpu::BindingResource::Sampler(w.screen),
                wgpu::BindingResource::Sampler(w.tiling),
            ],
        )
    }

    pub fn water_object_group(&self, device: &wgpu::Device, objects: &wgpu::Buffer) -> wgpu::BindGroup {
        group(device, &self.water_object, vec![block::<ObjectBlock>(objects, 0)])
    }
}

pub struct Pipelines {
    /// Lit, back faces culled.
    pub lit_back: wgpu::RenderPipeline,
    /// Lit, front faces culled (for mirrored matrices).
    pub lit_front: wgpu::RenderPipeline,
    /// The water: no culling, depth tested but not written.
    pub water: wgpu::RenderPipeline,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, clip_distances: bool) -> Pipelines {
        let module = |source: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: None,
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        };
        let lit = module(if clip_distances { LIT_CLIP } else { LIT_DISCARD });
        let water = module(WATER);
        let pipeline_layout = |groups: [&wgpu::BindGroupLayout; 2]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: &groups.map(Some),
                immediate_size: 0,
            })
        };
        let lit_layout = pipeline_layout([&layouts.lit_frame, &layouts.lit_material]);
        let water_layout = pipeline_layout([&layouts.water_frame, &layouts.water_object]);
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
        let vertices = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<super::mesh::Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        let pipeline = |module: &wgpu::ShaderModule, layout: &wgpu::PipelineLayout, cull, depth_write| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &vertices,
                },
                primitive: wgpu::PrimitiveState { cull_mode: cull, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(COLOR.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        Pipelines {
            lit_back: pipeline(&lit, &lit_layout, Some(wgpu::Face::Back), true),
            lit_front: pipeline(&lit, &lit_layout, Some(wgpu::Face::Front), true),
            water: pipeline(&water, &water_layout, None, false),
        }
    }
}
