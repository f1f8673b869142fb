//! Measuring a graph: per-pass GPU and CPU times over many frames, the bytes each pass
//! touches, and the fill floor it is compared with.

mod floor;
mod stats;
pub mod stress;

pub use floor::Floors;
pub use stats::{median, percentile};

use serde::Serialize;

use crate::compile::Compiled;
use crate::desc::{Input, LoadColor, LoadDepth, PassDesc};
use crate::gpu::{Frame, GpuContext, GpuError, PassTiming, RenderOptions, Renderer};

/// One pass's figures.
#[derive(Clone, Debug, Serialize)]
pub struct PassStats {
    /// The pass.
    pub name: String,
    /// GPU milliseconds, median over the frames (none without timestamp queries).
    pub gpu_ms_median: Option<f64>,
    /// GPU milliseconds, 95th percentile.
    pub gpu_ms_p95: Option<f64>,
    /// CPU microseconds to record the pass, median.
    pub cpu_us_median: f64,
    /// CPU microseconds to record the pass, 95th percentile.
    pub cpu_us_p95: f64,
    /// Bytes of the textures the pass samples or loads.
    pub bytes_read: u64,
    /// Bytes of the textures the pass writes.
    pub bytes_written: u64,
    /// GPU milliseconds of the pass's own attachments with their own load and store
    /// operations and resolves, on the same textures, with nothing drawn: its floor (render
    /// passes only, median).
    pub floor_ms: Option<f64>,
    /// The floor plus one full-screen triangle writing every attachment: the cost of
    /// touching each pixel once (render passes only, median).
    pub fill_ms: Option<f64>,
}

/// A whole benchmark.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// The adapter's name.
    pub adapter: String,
    /// Its backend.
    pub backend: String,
    /// Output size.
    pub size: (u32, u32),
    /// Frames measured (after the warm-up).
    pub frames: usize,
    /// Per pass, in schedule order.
    pub passes: Vec<PassStats>,
    /// The frame's GPU milliseconds (sum of its passes), median.
    pub frame_gpu_ms_median: Option<f64>,
    /// The frame's GPU milliseconds, 95th percentile.
    pub frame_gpu_ms_p95: Option<f64>,
    /// GPU milliseconds from the first pass's start to the last one's end: the passes and the
    /// gaps between them (barriers, layout transitions), median.
    pub whole_frame_gpu_ms: Option<f64>,
    /// The same, 95th percentile.
    pub whole_frame_gpu_ms_p95: Option<f64>,
    /// CPU microseconds of the whole frame (uniforms, upload, recording), median.
    pub frame_cpu_us_median: f64,
    /// CPU microseconds of the whole frame, 95th percentile.
    pub frame_cpu_us_p95: f64,
    /// Sum of the render passes' floors.
    pub floor_ms: Option<f64>,
    /// Sum of the render passes' fill floors.
    pub fill_ms: Option<f64>,
}

/// The times measured over the kept frames: per pass, and per frame.
struct Samples {
    /// Per pass: GPU milliseconds of each frame that timed it.
    gpu: Vec<Vec<f64>>,
    /// Per pass: CPU microseconds of each frame.
    cpu: Vec<Vec<f64>>,
    /// The frame's GPU milliseconds (sum of its passes), where every pass was timed.
    frame_gpu: Vec<f64>,
    /// GPU milliseconds from the first pass's start to the last one's end.
    whole_gpu: Vec<f64>,
    /// CPU microseconds of the whole frame.
    frame_cpu: Vec<f64>,
}

impl Samples {
    fn new(passes: usize) -> Samples {
        Samples {
            gpu: vec![Vec::new(); passes],
            cpu: vec![Vec::new(); passes],
            frame_gpu: Vec::new(),
            whole_gpu: Vec::new(),
            frame_cpu: Vec::new(),
        }
    }

    /// One frame's times: its passes' (`t`), the whole span on the GPU and its CPU time.
    fn add(&mut self, t: &[PassTiming], whole: Option<f64>, frame_cpu_us: f64) {
        for (k, p) in t.iter().enumerate() {
            if let Some(g) = p.gpu_ms {
                self.gpu[k].push(g);
            }
            self.cpu[k].push(p.cpu_us);
        }
        if t.iter().all(|p| p.gpu_ms.is_some()) {
            self.frame_gpu.push(t.iter().filter_map(|p| p.gpu_ms).sum());
        }
        self.whole_gpu.extend(whole);
        self.frame_cpu.push(frame_cpu_us);
    }
}

/// Renders `warmup` then `frames` frames, waiting for each, and summarises the times. Each
/// frame is paired with a round of its passes' floors on the same textures; which of the two
/// goes first alternates, so that neither always follows the other's wait.
pub fn run(
    ctx: &GpuContext,
    compiled: Compiled,
    size: (u32, u32),
    frames: usize,
    warmup: usize,
    options: RenderOptions,
) -> Result<BenchReport, GpuError> {
    let bytes = pass_bytes(&compiled, size);
    let mut renderer = Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, options)?;
    renderer.enable_gpu_timing(&ctx.device, &ctx.queue);
    let mut floors = Floors::new(ctx, &renderer)?;
    let n = renderer.compiled().plan.order.len();
    let mut samples = Samples::new(n);
    for i in 0..warmup + frames {
        let keep = i >= warmup;
        if i % 2 == 1 {
            if let Some(f) = floors.as_mut() {
                f.measure(ctx, &renderer, keep)?;
            }
        }
        let frame = Frame { time: i as f32 / 60.0, camera: None };
        crate::gpu::scoped(&ctx.device, "rendering a measured frame", || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            renderer.render(&ctx.queue, &mut encoder, &frame, None);
            ctx.queue.submit([encoder.finish()]);
            Ok(())
        })?;
        let (t, whole) = renderer.frame_timings(&ctx.device);
        if i % 2 == 0 {
            if let Some(f) = floors.as_mut() {
                f.measure(ctx, &renderer, keep)?;
            }
        }
        if keep {
            samples.add(&t, whole, renderer.frame_cpu_us());
        }
    }
    // Errors outside any scope (device loss among them) mean the times are of invalid work.
    let reported = ctx.take_uncaptured();
    if !reported.is_empty() {
        return Err(GpuError::Reported { what: "benchmarking".into(), messages: reported });
    }
    let floors = floors.map_or_else(|| vec![(None, None); n], |f| f.medians());
    let passes = pass_stats(renderer.compiled(), &samples, &bytes, &floors);
    let sum = |v: &mut dyn Iterator<Item = Option<f64>>| v.flatten().reduce(|a, b| a + b);
    let s = &samples;
    Ok(BenchReport {
        adapter: ctx.info.name.clone(),
        backend: format!("{:?}", ctx.info.backend),
        size,
        frames,
        frame_gpu_ms_median: median(&s.frame_gpu),
        frame_gpu_ms_p95: percentile(&s.frame_gpu, 95.0),
        whole_frame_gpu_ms: median(&s.whole_gpu),
        whole_frame_gpu_ms_p95: percentile(&s.whole_gpu, 95.0),
        frame_cpu_us_median: median(&s.frame_cpu).unwrap_or(0.0),
        frame_cpu_us_p95: percentile(&s.frame_cpu, 95.0).unwrap_or(0.0),
        floor_ms: sum(&mut floors.iter().map(|f| f.0)),
        fill_ms: sum(&mut floors.iter().map(|f| f.1)),
        passes,
    })
}

/// Each scheduled pass's figures: its times' median and 95th percentile, the bytes it
/// touches (`bytes`, by pass index) and its floors (by schedule position).
fn pass_stats(
    c: &Compiled,
    samples: &Samples,
    bytes: &[(u64, u64)],
    floors: &[(Option<f64>, Option<f64>)],
) -> Vec<PassStats> {
    let (gpu, cpu) = (&samples.gpu, &samples.cpu);
    c.plan
        .order
        .iter()
        .enumerate()
        .map(|(k, &p)| PassStats {
            name: c.graph.desc.passes[p].name().to_owned(),
            gpu_ms_median: median(&gpu[k]),
            gpu_ms_p95: percentile(&gpu[k], 95.0),
            cpu_us_median: median(&cpu[k]).unwrap_or(0.0),
            cpu_us_p95: percentile(&cpu[k], 95.0).unwrap_or(0.0),
            bytes_read: bytes[p].0,
            bytes_written: bytes[p].1,
            floor_ms: floors[k].0,
            fill_ms: floors[k].1,
        })
        .collect()
}

/// Per pass (by pass index): bytes of the textures it reads (samples or loads) and writes.
pub fn pass_bytes(c: &Compiled, size: (u32, u32)) -> Vec<(u64, u64)> {
    let g = &c.graph;
    let b = |name: &str| g.textures.get(name).map_or(0, |&t| c.texture_bytes(t, size));
    g.desc
        .passes
        .iter()
        .map(|pass| {
            let (mut read, mut written) = (0, 0);
            for input in pass.inputs() {
                match input {
                    Input::Texture { texture, .. } => read += b(texture),
                    Input::Storage { texture, .. } => written += b(texture),
                    _ => {}
                }
            }
            if let PassDesc::Render(r) = pass {
                for a in &r.color {
                    written += b(&a.texture) + a.resolve.as_deref().map_or(0, b);
                    if a.load == LoadColor::Load {
                        read += b(&a.texture);
                    }
                }
                if let Some(d) = &r.depth {
                    written += b(&d.texture);
                    if d.load == LoadDepth::Load {
                        read += b(&d.texture);
                    }
                }
            }
            // Built-in passes count whole textures too, as attachments do.
            let (from, to) = match pass {
                PassDesc::Copy(c) => (c.from.texture().unwrap_or(""), c.to.texture().unwrap_or("")),
                PassDesc::GenerateMips(m) => (m.texture.as_str(), m.texture.as_str()),
                _ => ("", ""),
            };
            read += b(from);
            written += b(to);
            (read, written)
        })
        .collect()
}
