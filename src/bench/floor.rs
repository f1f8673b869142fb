//! The fill floor of each render pass: the GPU time of a bare full-screen pass that clears and
//! writes the same attachments (formats, sample counts, size), measured on the same device.

use super::median;
use crate::compile::Compiled;
use crate::desc::PassDesc;
use crate::gpu::{GpuContext, GpuError};

/// Per scheduled pass: its floor in milliseconds (`None` for compute passes, or without
/// timestamp queries).
pub fn floor_times(
    ctx: &GpuContext,
    c: &Compiled,
    size: (u32, u32),
    repeats: usize,
) -> Result<Vec<Option<f64>>, GpuError> {
    let device = &ctx.device;
    if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
        return Ok(vec![None; c.plan.order.len()]);
    }
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("fill floor"),
        source: wgpu::ShaderSource::Wgsl(include_str!("floor.wgsl").into()),
    });
    let set = device.create_query_set(&wgpu::QuerySetDescriptor {
        label: Some("floor"),
        ty: wgpu::QueryType::Timestamp,
        count: 2,
    });
    let resolve = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("floor resolve"),
        size: 16,
        usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("floor readback"),
        size: 16,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let period = f64::from(ctx.queue.get_timestamp_period());
    let g = &c.graph;
    let mut out = Vec::new();
    for &p in &c.plan.order {
        let PassDesc::Render(r) = &g.desc.passes[p] else {
            out.push(None);
            continue;
        };
        let tex = |name: &str| &g.desc.textures[g.textures[name]];
        let make = |name: &str| {
            let t = tex(name);
            let (w, h) = c.texture_extent(g.textures[name], size);
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("floor target"),
                    size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: t.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: t.format.to_wgpu(),
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let colors: Vec<wgpu::TextureView> = r.color.iter().take(4).map(|a| make(&a.texture)).collect();
        let depth = r.depth.as_ref().map(|d| make(&d.texture));
        let samples = r
            .color
            .first()
            .map(|a| tex(&a.texture).samples)
            .or(r.depth.as_ref().map(|d| tex(&d.texture).samples))
            .unwrap_or(1);
        let targets: Vec<Option<wgpu::ColorTargetState>> =
            r.color.iter().take(4).map(|a| Some(tex(&a.texture).format.to_wgpu().into())).collect();
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("fill floor"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: r.depth.as_ref().map(|d| wgpu::DepthStencilState {
                format: tex(&d.texture).format.to_wgpu(),
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        let mut times = Vec::with_capacity(repeats);
        for _ in 0..repeats + 2 {
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = colors
                    .iter()
                    .map(|v| {
                        Some(wgpu::RenderPassColorAttachment {
                            view: v,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                                store: wgpu::StoreOp::Store,
                            },
                        })
                    })
                    .collect();
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("fill floor"),
                    color_attachments: &attachments,
                    depth_stencil_attachment: depth.as_ref().map(|v| wgpu::RenderPassDepthStencilAttachment {
                        view: v,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Store,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: Some(wgpu::RenderPassTimestampWrites {
                        query_set: &set,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }),
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&pipeline);
                pass.draw(0..3, 0..1);
            }
            encoder.resolve_query_set(&set, 0..2, &resolve, 0);
            encoder.copy_buffer_to_buffer(&resolve, 0, &readback, 0, 16);
            ctx.queue.submit([encoder.finish()]);
            let slice = readback.slice(..);
            let (tx, rx) = std::sync::mpsc::channel();
            slice.map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| GpuError::Wgpu { what: "measuring the fill floor".into(), message: e.to_string() })?;
            if let Ok(Ok(())) = rx.recv() {
                if let Ok(data) = slice.get_mapped_range() {
                    let t: &[u64] = bytemuck::cast_slice(&data);
                    times.push(t[1].saturating_sub(t[0]) as f64 * period / 1e6);
                }
                readback.unmap();
            }
        }
        // The first two warm the pipeline up.
        out.push(median(&times[2.min(times.len())..]));
    }
    Ok(out)
}
