//! Recording a frame: uniforms written into the arena and uploaded once, then every scheduled
//! pass recorded into the caller's encoder. Nothing is created here.

use super::frame::Frame;
use super::renderer::{PassPipeline, Renderer};
use crate::uniforms::{FrameUniforms, ObjectUniforms};

/// The most colour attachments a pass can have: WebGPU's limit, which validation enforces
/// (`check_targets`), so no pass is cut short here.
const MAX_COLORS: usize = 8;

impl Renderer {
    /// Records one frame into `encoder`. The output goes to `target` if given (an application's
    /// own view, of the output's format and size), else to the graph's output texture.
    pub fn render(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame,
        target: Option<&wgpu::TextureView>,
    ) {
        let frame_start = std::time::Instant::now();
        let scene = &self.compiled.scene;
        for (k, slots) in self.slots.iter().enumerate() {
            let tr = &self.transforms[k];
            let f = tr.frame_uniforms(scene, frame, self.passes[k].target);
            let at = slots.frame as usize;
            self.arena_cpu[at..at + std::mem::size_of::<FrameUniforms>()].copy_from_slice(bytemuck::bytes_of(&f));
            for &(o, offset) in &slots.objects {
                let u = tr.object_uniforms(scene, o);
                let at = offset as usize;
                self.arena_cpu[at..at + std::mem::size_of::<ObjectUniforms>()].copy_from_slice(bytemuck::bytes_of(&u));
            }
        }
        queue.write_buffer(&self.arena, 0, &self.arena_cpu);

        let output = self.compiled.graph.output;
        let (textures, images, white) = (&self.textures, &self.images, &self.materials.white.view);
        let view = |t: usize| -> &wgpu::TextureView {
            match (t == output, target) {
                (true, Some(v)) => v,
                _ => match (&textures[t], &images[t]) {
                    (Some(x), _) | (None, Some(x)) => &x.view,
                    (None, None) => white,
                },
            }
        };
        let timer = self.timer.as_ref();
        // One clock reading per pass boundary: a pass's end is the next one's start.
        let mut started = std::time::Instant::now();
        for (k, gp) in self.passes.iter().enumerate() {
            match &self.pipelines[k] {
                PassPipeline::Render { pipeline, .. } => {
                    let mut colors: [Option<wgpu::RenderPassColorAttachment>; MAX_COLORS] = Default::default();
                    for (slot, &(t, resolve, load, store)) in colors.iter_mut().zip(&gp.colors) {
                        *slot = Some(wgpu::RenderPassColorAttachment {
                            view: view(t),
                            depth_slice: None,
                            resolve_target: resolve.map(view),
                            ops: wgpu::Operations { load, store },
                        });
                    }
                    let depth = gp.depth.map(|(t, load, store)| wgpu::RenderPassDepthStencilAttachment {
                        view: view(t),
                        depth_ops: Some(wgpu::Operations { load, store }),
                        stencil_ops: None,
                    });
                    let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: None,
                        color_attachments: &colors[..gp.colors.len().min(MAX_COLORS)],
                        depth_stencil_attachment: depth,
                        timestamp_writes: timer.map(|t| t.render_writes(k)),
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    rp.set_pipeline(pipeline);
                    rp.set_bind_group(0, &gp.bind0, &[]);
                    if gp.full_screen {
                        if let Some(b) = gp.bind1.first() {
                            rp.set_bind_group(1, b, &[]);
                        }
                        rp.draw(0..3, 0..1);
                    }
                    for d in &gp.draws {
                        let offsets = [d.offset];
                        rp.set_bind_group(1, &gp.bind1[d.bind1], if gp.dynamic { &offsets[..] } else { &[] });
                        let mesh = &self.meshes[d.mesh];
                        rp.set_vertex_buffer(0, mesh.vertices.slice(..));
                        rp.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                        rp.draw_indexed(0..mesh.count, 0, 0..1);
                    }
                }
                PassPipeline::Compute { pipeline, .. } => {
                    let mut cp = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: None,
                        timestamp_writes: timer.map(|t| t.compute_writes(k)),
                    });
                    cp.set_pipeline(pipeline);
                    cp.set_bind_group(0, &gp.bind0, &[]);
                    cp.dispatch_workgroups(gp.dispatch[0], gp.dispatch[1], gp.dispatch[2]);
                }
            }
            let ended = std::time::Instant::now();
            self.cpu_us[k] = (ended - started).as_secs_f64() * 1e6;
            started = ended;
        }
        if let Some(t) = timer {
            t.resolve(encoder);
            started = std::time::Instant::now();
        }
        self.frame_cpu_us = (started - frame_start).as_secs_f64() * 1e6;
    }

    /// Microseconds the last [`Renderer::render`] took on the CPU, uniforms and upload
    /// included.
    pub fn frame_cpu_us(&self) -> f64 {
        self.frame_cpu_us
    }
}
