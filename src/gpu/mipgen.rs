//! Built-in mip generation: every level below 0 of every layer drawn from the level above
//! it by one full-screen pass (`mipgen.wgsl`). Used by `GenerateMips` passes, and on upload
//! for images that have mip levels (glTF material textures, image textures with `mips`).

use std::collections::HashMap;
use std::sync::Mutex;

/// The shader, its layout, and a pipeline per target format, made when first asked for.
pub struct MipGenerator {
    module: wgpu::ShaderModule,
    group: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    pipelines: Mutex<HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>>,
}

/// One texture's levels, ready to record: a pipeline and, per level of each layer, the
/// level above it bound and the level itself as the target.
pub(super) struct MipSteps {
    pipeline: wgpu::RenderPipeline,
    steps: Vec<(wgpu::BindGroup, wgpu::TextureView)>,
}

impl MipGenerator {
    /// The shader and its layout; pipelines come with the formats.
    pub fn new(device: &wgpu::Device) -> MipGenerator {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mip generation"),
            source: wgpu::ShaderSource::Wgsl(include_str!("mipgen.wgsl").into()),
        });
        // Texels are loaded, never filtered: unfilterable floats bind too.
        let group = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mip generation"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mip generation"),
            bind_group_layouts: &[Some(&group)],
            immediate_size: 0,
        });
        MipGenerator { module, group, layout, pipelines: Mutex::new(HashMap::new()) }
    }

    fn pipeline(&self, device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let mut pipelines = self.pipelines.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        pipelines
            .entry(format)
            .or_insert_with(|| {
                super::pipelines::fullscreen_pipeline(
                    device,
                    "mip generation",
                    &self.module,
                    Some(&self.layout),
                    &[Some(format.into())],
                    None,
                    1,
                )
            })
            .clone()
    }

    /// The steps that fill `texture`'s levels 1 and below from level 0, seen in `format`
    /// (its own, or the sRGB or linear one its view formats allow), for layers `layers`.
    pub(super) fn steps(
        &self,
        device: &wgpu::Device,
        texture: &wgpu::Texture,
        format: wgpu::TextureFormat,
        layers: std::ops::Range<u32>,
    ) -> MipSteps {
        let view = |mip: u32, layer: u32| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some("mip level"),
                format: Some(format),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_mip_level: mip,
                mip_level_count: Some(1),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            })
        };
        let mut steps = Vec::new();
        for layer in layers {
            for mip in 1..texture.mip_level_count() {
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("mip level"),
                    layout: &self.group,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&view(mip - 1, layer)),
                    }],
                });
                steps.push((group, view(mip, layer)));
            }
        }
        MipSteps { pipeline: self.pipeline(device, format), steps }
    }

    /// Fills an uploaded image's levels from its level 0, submitted at once.
    pub(super) fn generate(&self, device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) {
        if texture.mip_level_count() < 2 {
            return;
        }
        let steps = self.steps(device, texture, texture.format(), 0..texture.depth_or_array_layers());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("mips") });
        steps.record(&mut encoder);
        queue.submit([encoder.finish()]);
    }
}

impl MipSteps {
    /// Records every level, in order (each reads the one written before it).
    pub(super) fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        for (group, target) in &self.steps {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("mip level"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    // The triangle covers every texel.
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
