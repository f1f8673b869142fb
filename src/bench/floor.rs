//! The floors of each render pass, measured on the renderer's own textures: the pass's exact
//! attachments, load and store operations, resolves and sample counts, with nothing drawn
//! (`bare`: no pass with those attachments can take less), and with one full-screen triangle
//! writing every attachment once (`fill`: what touching every pixel costs). A pass that draws
//! less than a full screen can take less than its fill, never less than its bare floor.

use super::median;
use crate::gpu::{fullscreen_pipeline, GpuContext, GpuError, GpuTimer, Renderer};

/// The floors' pipelines and timer for one renderer.
pub struct Floors {
    /// Per scheduled pass: the fill pipeline (render passes only).
    fill: Vec<Option<wgpu::RenderPipeline>>,
    timer: GpuTimer,
    /// Per scheduled pass: bare and fill milliseconds of each measured round.
    bare_ms: Vec<Vec<f64>>,
    fill_ms: Vec<Vec<f64>>,
}

impl Floors {
    /// Floors for `renderer`'s render passes; `None` without timestamp queries.
    pub fn new(ctx: &GpuContext, renderer: &Renderer) -> Result<Option<Floors>, GpuError> {
        let n = renderer.compiled().plan.order.len();
        let Some(timer) = GpuTimer::new(&ctx.device, &ctx.queue, 2 * n) else { return Ok(None) };
        let fill = crate::gpu::scoped(&ctx.device, "building the fill floors' pipelines", || {
            Ok((0..n).map(|k| fill_pipeline(&ctx.device, renderer, k)).collect())
        })?;
        Ok(Some(Floors { fill, timer, bare_ms: vec![Vec::new(); n], fill_ms: vec![Vec::new(); n] }))
    }

    /// Records every render pass's bare and fill floor in one submission, waits for it and
    /// keeps the times; `keep` false for warm-up rounds.
    pub fn measure(&mut self, ctx: &GpuContext, renderer: &Renderer, keep: bool) -> Result<(), GpuError> {
        crate::gpu::scoped(&ctx.device, "recording the floors", || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            for (k, fill) in self.fill.iter().enumerate() {
                if let Some(fill) = fill {
                    renderer.record_bare(&mut encoder, k, None, Some(self.timer.render_writes(2 * k)));
                    renderer.record_bare(&mut encoder, k, Some(fill), Some(self.timer.render_writes(2 * k + 1)));
                }
            }
            self.timer.resolve(&mut encoder);
            ctx.queue.submit([encoder.finish()]);
            Ok(())
        })?;
        let times = self.timer.read(&ctx.device).ok_or_else(|| GpuError::Reported {
            what: "reading the floors' timestamps".into(),
            messages: vec!["the query results could not be mapped".into()],
        })?;
        if keep {
            for (k, fill) in self.fill.iter().enumerate() {
                if fill.is_some() {
                    self.bare_ms[k].push(times[2 * k]);
                    self.fill_ms[k].push(times[2 * k + 1]);
                }
            }
        }
        Ok(())
    }

    /// Per scheduled pass: the median bare floor and fill floor (`None` for compute passes).
    pub fn medians(&self) -> Vec<(Option<f64>, Option<f64>)> {
        self.bare_ms.iter().zip(&self.fill_ms).map(|(b, f)| (median(b), median(f))).collect()
    }
}

/// A pipeline drawing one full-screen triangle into pass `k`'s attachments: a constant to
/// every colour target, the far plane's depth (always passing) to the depth attachment.
fn fill_pipeline(device: &wgpu::Device, renderer: &Renderer, k: usize) -> Option<wgpu::RenderPipeline> {
    let (colors, depth, samples) = renderer.attachment_formats(k)?;
    let outputs: String = (0..colors.len()).map(|i| format!("@location({i}) o{i}: vec4f, ")).collect();
    let values: String = (0..colors.len()).map(|_| "v, ").collect();
    let fragment = if colors.is_empty() {
        String::new()
    } else {
        format!(
            "struct Out {{ {outputs} }}\n@fragment fn fs_main() -> Out {{ let v = vec4f(0.25, 0.5, 0.75, 1.0); return Out({values}); }}\n"
        )
    };
    let source = format!(
        "@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {{\n\
         let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));\n\
         return vec4f(uv * 2.0 - 1.0, 0.5, 1.0);\n}}\n{fragment}"
    );
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("fill floor"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let targets: Vec<Option<wgpu::ColorTargetState>> = colors.iter().map(|f| Some((*f).into())).collect();
    let depth = depth.map(|format| wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::Always),
        stencil: Default::default(),
        bias: Default::default(),
    });
    Some(fullscreen_pipeline(device, "fill floor", &module, None, &targets, depth, samples))
}
