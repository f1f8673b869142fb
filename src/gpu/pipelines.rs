//! Bind group layouts from the shader's reflected bindings, and pipelines from descriptions.

use std::num::NonZeroU64;

use crate::desc::{Blend, Cull, FrontFace, RenderPipelineDesc, StateOverrides, Topology};
use crate::shader::{BindingKind, SampleKind, ShaderInfo};

/// The layout of one bind group, as the shader declares it. Binding 0 of group 1 (the object
/// uniforms) takes a dynamic offset. Float textures at the `unfilterable` bindings, and the
/// samplers that sample them, are non-filtering (validation made those samplers `Nearest`).
pub fn group_layout(
    device: &wgpu::Device,
    shader: &ShaderInfo,
    group: u32,
    visibility: wgpu::ShaderStages,
    unfilterable: &[u32],
) -> wgpu::BindGroupLayout {
    let non_filtering = |b: u32| {
        shader
            .sampled_with
            .iter()
            .any(|&((tg, tb), (sg, sb))| tg == group && sg == group && sb == b && unfilterable.contains(&tb))
    };
    let entries: Vec<wgpu::BindGroupLayoutEntry> = shader
        .bindings
        .iter()
        .filter(|((g, _), _)| *g == group)
        .filter_map(|(&(g, b), decl)| {
            let ty = match &decl.kind {
                BindingKind::Uniform { size, .. } => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: g == 1 && b == 0,
                    min_binding_size: NonZeroU64::new(u64::from(*size)),
                },
                BindingKind::StorageBuffer { read_write, size, stride, .. } => {
                    let ty = wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: !read_write },
                        has_dynamic_offset: false,
                        // At least one element of a runtime-sized array.
                        min_binding_size: NonZeroU64::new(u64::from(*size) + u64::from(*stride)),
                    };
                    // Vertex shaders cannot write storage buffers.
                    let visibility = if *read_write { visibility - wgpu::ShaderStages::VERTEX } else { visibility };
                    return Some(wgpu::BindGroupLayoutEntry { binding: b, visibility, ty, count: None });
                }
                BindingKind::Texture { sample, multisampled, dim, arrayed } => wgpu::BindingType::Texture {
                    sample_type: match sample {
                        SampleKind::Float => {
                            wgpu::TextureSampleType::Float { filterable: !multisampled && !unfilterable.contains(&b) }
                        }
                        SampleKind::Depth => wgpu::TextureSampleType::Depth,
                        SampleKind::Sint => wgpu::TextureSampleType::Sint,
                        SampleKind::Uint => wgpu::TextureSampleType::Uint,
                    },
                    view_dimension: view_dimension(*dim, *arrayed),
                    multisampled: *multisampled,
                },
                BindingKind::StorageTexture { format, access, dim, arrayed } => wgpu::BindingType::StorageTexture {
                    access: if access.contains(naga::StorageAccess::LOAD | naga::StorageAccess::STORE) {
                        wgpu::StorageTextureAccess::ReadWrite
                    } else if access.contains(naga::StorageAccess::STORE) {
                        wgpu::StorageTextureAccess::WriteOnly
                    } else {
                        wgpu::StorageTextureAccess::ReadOnly
                    },
                    format: storage_format(*format)?,
                    view_dimension: view_dimension(*dim, *arrayed),
                },
                BindingKind::Sampler { comparison: true } => {
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison)
                }
                BindingKind::Sampler { comparison: false } if non_filtering(b) => {
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering)
                }
                BindingKind::Sampler { comparison: false } => {
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)
                }
            };
            Some(wgpu::BindGroupLayoutEntry { binding: b, visibility, ty, count: None })
        })
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: None, entries: &entries })
}

/// The wgpu view dimension of a WGSL declaration.
fn view_dimension(dim: naga::ImageDimension, arrayed: bool) -> wgpu::TextureViewDimension {
    use naga::ImageDimension as I;
    use wgpu::TextureViewDimension as V;
    match (dim, arrayed) {
        (I::D1, _) => V::D1,
        (I::D2, false) => V::D2,
        (I::D2, true) => V::D2Array,
        (I::Cube, false) => V::Cube,
        (I::Cube, true) => V::CubeArray,
        (I::D3, _) => V::D3,
    }
}

fn storage_format(f: naga::StorageFormat) -> Option<wgpu::TextureFormat> {
    use naga::StorageFormat as S;
    Some(match f {
        S::Rgba8Unorm => wgpu::TextureFormat::Rgba8Unorm,
        S::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
        S::R32Float => wgpu::TextureFormat::R32Float,
        S::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
        S::R32Uint => wgpu::TextureFormat::R32Uint,
        S::Rg32Uint => wgpu::TextureFormat::Rg32Uint,
        S::Rgba32Uint => wgpu::TextureFormat::Rgba32Uint,
        S::R32Sint => wgpu::TextureFormat::R32Sint,
        S::Rgba16Uint => wgpu::TextureFormat::Rgba16Uint,
        _ => return None,
    })
}

/// A render pipeline with this pass's state overrides applied.
pub fn render_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    desc: &RenderPipelineDesc,
    overrides: StateOverrides,
) -> wgpu::RenderPipeline {
    let slots = super::vertex::slots(&desc.vertex_layout);
    let buffers = super::vertex::buffer_layouts(&slots);
    let targets: Vec<Option<wgpu::ColorTargetState>> = desc
        .targets
        .iter()
        .map(|t| {
            Some(wgpu::ColorTargetState {
                format: t.format.to_wgpu(),
                blend: match t.blend {
                    Blend::Replace => None,
                    Blend::Alpha => Some(wgpu::BlendState::ALPHA_BLENDING),
                    Blend::Additive => Some(wgpu::BlendState {
                        color: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::One,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                        alpha: wgpu::BlendComponent::OVER,
                    }),
                },
                write_mask: wgpu::ColorWrites::ALL,
            })
        })
        .collect();
    let cull = overrides.cull.unwrap_or(desc.cull);
    let front = overrides.front_face.unwrap_or(desc.front_face);
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(&desc.name),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(&desc.vertex),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: match desc.topology {
                Topology::TriangleList => wgpu::PrimitiveTopology::TriangleList,
                Topology::TriangleStrip => wgpu::PrimitiveTopology::TriangleStrip,
                Topology::LineList => wgpu::PrimitiveTopology::LineList,
                Topology::PointList => wgpu::PrimitiveTopology::PointList,
            },
            // Objects draw indexed (u32); a strip pipeline must name the index format.
            strip_index_format: (desc.topology == Topology::TriangleStrip).then_some(wgpu::IndexFormat::Uint32),
            front_face: match front {
                FrontFace::Ccw => wgpu::FrontFace::Ccw,
                FrontFace::Cw => wgpu::FrontFace::Cw,
            },
            cull_mode: match cull {
                Cull::None => None,
                Cull::Front => Some(wgpu::Face::Front),
                Cull::Back => Some(wgpu::Face::Back),
            },
            ..Default::default()
        },
        depth_stencil: desc.depth.map(|d| wgpu::DepthStencilState {
            format: d.format.to_wgpu(),
            depth_write_enabled: Some(d.write),
            depth_compare: Some(super::resources::compare(d.compare)),
            stencil: Default::default(),
            bias: {
                let b = overrides.depth_bias.unwrap_or(d.bias);
                wgpu::DepthBiasState { constant: b.constant, slope_scale: b.slope, clamp: b.clamp }
            },
        }),
        multisample: wgpu::MultisampleState { count: desc.samples, ..Default::default() },
        fragment: desc.fragment.as_ref().map(|f| wgpu::FragmentState {
            module,
            entry_point: Some(f),
            compilation_options: Default::default(),
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A pipeline drawing one full-screen triangle without vertex buffers: `vs_main` of `module`,
/// and `fs_main` where there are colour targets. The blitter, the depth copy and the bench's
/// fill floors share it.
pub(crate) fn fullscreen_pipeline(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    layout: Option<&wgpu::PipelineLayout>,
    targets: &[Option<wgpu::ColorTargetState>],
    depth_stencil: Option<wgpu::DepthStencilState>,
    samples: u32,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout,
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil,
        multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
        fragment: (!targets.is_empty()).then(|| wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}
