//! `tidegraph bench`: per-pass GPU and CPU times over many frames, beside the fill floor.

use std::path::Path;

use tidegraph::bench::{run, BenchReport};
use tidegraph::gpu::{GpuContext, RenderOptions};

use crate::{EXIT_GPU, EXIT_USAGE};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: crate::GraphArgs,
    /// Output size.
    #[arg(long, default_value = "1920x1080", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// Frames measured.
    #[arg(long, default_value_t = 60)]
    frames: usize,
    /// Frames rendered first and not measured.
    #[arg(long, default_value_t = 10)]
    warmup: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Give every texture its own memory.
    #[arg(long)]
    no_reuse: bool,
    /// Record one indirect draw per batch instead of one multi-draw per run of batches
    /// (the fallback loop).
    #[arg(long)]
    no_multi_draw: bool,
    /// Alternate graph frames with frames of the hand-written baseline (the showcase only)
    /// and report the ratios graph / hand-written.
    #[arg(long)]
    against_baseline: bool,
    /// Object counts of generated scenes (`1000,5000,100000`): CPU per frame of
    /// graphs/gpu_culling.ron (or `--graph`) drawing each per object, instanced and culled
    /// on the GPU, side by side.
    #[arg(long, value_delimiter = ',', value_name = "COUNTS")]
    stress: Vec<usize>,
}

pub fn run_cli(args: Args) -> u8 {
    if !args.stress.is_empty() {
        let ctx = match crate::open_gpu() {
            Ok(c) => c,
            Err(code) => return code,
        };
        let graph =
            args.input.graph.clone().or(args.input.file.clone()).unwrap_or_else(|| "graphs/gpu_culling.ron".into());
        let options = RenderOptions {
            reuse: !args.no_reuse,
            multi_draw: !args.no_multi_draw,
            ..RenderOptions::for_adapter(&ctx.info)
        };
        return crate::stress::run_stress(
            &ctx,
            &graph,
            &args.stress,
            args.size,
            args.frames.max(1),
            args.warmup,
            options,
            args.json,
        );
    }
    let (_, compiled) = match args.input.open() {
        Ok(g) => g,
        Err(code) => return code,
    };
    if args.against_baseline {
        if let Err(e) = drawn_from_shipped_files(&compiled) {
            eprintln!("error: {e}");
            eprintln!("the hand-written baseline draws the shipped showcase only: run it with the default graph and scene, unchanged");
            return EXIT_USAGE;
        }
    }
    let ctx = match crate::open_gpu() {
        Ok(c) => c,
        Err(code) => return code,
    };
    let options = RenderOptions {
        reuse: !args.no_reuse,
        multi_draw: !args.no_multi_draw,
        ..RenderOptions::for_adapter(&ctx.info)
    };
    let baseline = if args.against_baseline {
        match against_baseline(&ctx, compiled.clone(), args.size, args.frames.max(1), args.warmup, options)
            .and_then(|b| no_device_errors(&ctx, "the frames against the baseline").map(|()| b))
        {
            Ok(b) => Some(b),
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_GPU;
            }
        }
    } else {
        None
    };
    let report = match run(&ctx, compiled, args.size, args.frames.max(1), args.warmup, options)
        .map_err(|e| e.to_string())
        .and_then(|r| no_device_errors(&ctx, "the measured frames").map(|()| r))
    {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_GPU;
        }
    };
    if args.json {
        let mut value = serde_json::to_value(&report).unwrap_or_default();
        if let Some(b) = &baseline {
            value["baseline"] = serde_json::to_value(b).unwrap_or_default();
        }
        println!("{}", serde_json::to_string_pretty(&value).unwrap_or_default());
    } else {
        print_table(&report);
        if let Some(b) = &baseline {
            println!(
                "against the hand-written baseline ({} alternating frames): CPU per frame (uniforms, upload, recording) {:.1} / {:.1} us = {:.3}; GPU {} / {} ms = {}",
                b.frames,
                b.graph_cpu_us,
                b.hand_cpu_us,
                b.cpu_ratio,
                ms(b.graph_gpu_ms),
                ms(b.hand_gpu_ms),
                b.gpu_ratio.map_or("-".into(), |r| format!("{r:.3}"))
            );
        }
    }
    0
}

/// Medians of graph and hand-written frames rendered alternately in one run.
#[derive(serde::Serialize)]
struct Baseline {
    frames: usize,
    graph_cpu_us: f64,
    hand_cpu_us: f64,
    cpu_ratio: f64,
    graph_gpu_ms: Option<f64>,
    hand_gpu_ms: Option<f64>,
    gpu_ratio: Option<f64>,
}

/// Errors wgpu reported outside any error scope since the last call: frames with any are
/// invalid work, and their times mean nothing.
fn no_device_errors(ctx: &GpuContext, what: &str) -> Result<(), String> {
    let errors = ctx.take_uncaptured();
    if errors.is_empty() {
        Ok(())
    } else {
        Err(format!("wgpu reported errors during {what}, so they were not timed:\n{}", errors.join("\n")))
    }
}

/// Whether every file the graph is drawn from (graph, scene, shaders, images) has the
/// contents of the shipped file the hand-written baseline was written for; the error names
/// the first that differs.
fn drawn_from_shipped_files(compiled: &tidegraph::Compiled) -> Result<(), String> {
    use crate::handwritten::written_for::{GRAPH, IMAGES, SCENE, SHADERS};
    let same = |path: &Path, shipped: &[u8]| std::fs::read(path).is_ok_and(|bytes| bytes == shipped);
    let differs = |path: &Path, shipped: &str| format!("`{}` is not the shipped `{shipped}`", path.display());
    let (graph, scene) = (&compiled.graph.path, &compiled.scene.path);
    if !same(graph, GRAPH.1.as_bytes()) {
        return Err(differs(graph, GRAPH.0));
    }
    if !same(scene, SCENE.1.as_bytes()) {
        return Err(differs(scene, SCENE.0));
    }
    // The baseline draws the graph's default configuration only, without the sun's shadow
    // map (which it predates).
    let drawn = |o: &&tidegraph::compose::OptionState| {
        if o.decl.name == "shadows" {
            o.value.to_string() == "false"
        } else {
            o.value == o.decl.default
        }
    };
    if let Some(o) = compiled.composition.options.iter().find(|o| !drawn(o)) {
        let wanted = if o.decl.name == "shadows" { "false".to_string() } else { o.decl.default.to_string() };
        return Err(format!(
            "option `{name}` is {value}, but the hand-written baseline draws the showcase's default configuration \
             without the sun's shadow map: add `--set {name}={wanted}`",
            name = o.decl.name,
            value = o.value
        ));
    }
    // With the graph and scene unchanged, the files they name are known by name (a module by
    // its folder too: `modules/shadow.wgsl` is not `shadow.wgsl`).
    let shipped: Vec<(&str, &[u8])> = SHADERS
        .iter()
        .map(|(name, text)| (*name, text.as_bytes()))
        .chain(IMAGES.iter().map(|(name, png)| (*name, png.bytes())))
        .collect();
    for path in compiled.files() {
        if path == *graph || path == *scene {
            continue;
        }
        let named =
            shipped.iter().filter(|(n, _)| path.ends_with(n)).max_by_key(|(n, _)| Path::new(n).components().count());
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        match named {
            Some((_, bytes)) if same(&path, bytes) => {}
            Some((n, _)) => return Err(differs(&path, n)),
            None => return Err(differs(&path, name)),
        }
    }
    Ok(())
}

fn against_baseline(
    ctx: &GpuContext,
    compiled: tidegraph::Compiled,
    size: (u32, u32),
    frames: usize,
    warmup: usize,
    options: RenderOptions,
) -> Result<Baseline, String> {
    use tidegraph::bench::median;
    if !options.depth_load {
        return Err("the hand-written baseline reads depth textures, which this backend cannot".into());
    }
    let mut graph = tidegraph::Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, options)
        .map_err(|e| e.to_string())?;
    let mut hand = crate::handwritten::HandWritten::new(&ctx.device, &ctx.queue, size, graph.uses_clip_distances())?;
    graph.enable_gpu_timing(&ctx.device, &ctx.queue);
    hand.enable_gpu_timing(&ctx.device, &ctx.queue);
    let (mut gc, mut hc, mut gg, mut hg) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    // The two alternate, and which goes first alternates too: neither always follows the
    // other's wait for its timestamps (which leaves caches and clocks in another state).
    for i in 0..warmup + frames {
        let time = i as f32 / 60.0;
        let mut graph_frame = || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            graph.render(&ctx.queue, &mut encoder, &tidegraph::Frame { time, camera: None }, None);
            ctx.queue.submit([encoder.finish()]);
            let t = graph.timings(&ctx.device);
            (graph.frame_cpu_us(), t.iter().map(|p| p.gpu_ms).sum::<Option<f64>>())
        };
        let mut hand_frame = || {
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            hand.render(&ctx.queue, &mut encoder, time);
            ctx.queue.submit([encoder.finish()]);
            (hand.cpu_us, hand.gpu_ms(&ctx.device))
        };
        let (g, h) = if i % 2 == 0 {
            let g = graph_frame();
            (g, hand_frame())
        } else {
            let h = hand_frame();
            (graph_frame(), h)
        };
        if i < warmup {
            continue;
        }
        gc.push(g.0);
        hc.push(h.0);
        if let (Some(g), Some(h)) = (g.1, h.1) {
            gg.push(g);
            hg.push(h);
        }
    }
    let (graph_cpu_us, hand_cpu_us) = (median(&gc).unwrap_or(0.0), median(&hc).unwrap_or(0.0));
    let (graph_gpu_ms, hand_gpu_ms) = (median(&gg), median(&hg));
    Ok(Baseline {
        frames,
        graph_cpu_us,
        hand_cpu_us,
        cpu_ratio: graph_cpu_us / hand_cpu_us.max(1e-9),
        graph_gpu_ms,
        hand_gpu_ms,
        gpu_ratio: graph_gpu_ms.zip(hand_gpu_ms).map(|(g, h)| g / h),
    })
}

fn ms(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.3}"))
}

fn mib(b: u64) -> String {
    format!("{:.1}", b as f64 / f64::from(1 << 20))
}

fn print_table(r: &BenchReport) {
    println!("adapter: {} ({}), {}x{}, {} frames", r.adapter, r.backend, r.size.0, r.size.1, r.frames);
    println!(
        "{:<14} {:>9} {:>9} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9}",
        "pass", "gpu ms", "p95", "cpu us", "p95", "read MiB", "write MiB", "floor ms", "fill ms"
    );
    for p in &r.passes {
        println!(
            "{:<14} {:>9} {:>9} {:>10.1} {:>10.1} {:>9} {:>9} {:>9} {:>9}",
            p.name,
            ms(p.gpu_ms_median),
            ms(p.gpu_ms_p95),
            p.cpu_us_median,
            p.cpu_us_p95,
            mib(p.bytes_read),
            mib(p.bytes_written),
            ms(p.floor_ms),
            ms(p.fill_ms)
        );
    }
    println!(
        "{:<14} {:>9} {:>9} {:>10.1} {:>10.1} {:>9} {:>9} {:>9} {:>9}",
        "passes",
        ms(r.frame_gpu_ms_median),
        ms(r.frame_gpu_ms_p95),
        r.frame_cpu_us_median,
        r.frame_cpu_us_p95,
        "",
        "",
        ms(r.floor_ms),
        ms(r.fill_ms)
    );
    println!(
        "{:<14} {:>9} {:>9}   (first pass's start to last pass's end)",
        "whole frame",
        ms(r.whole_frame_gpu_ms),
        ms(r.whole_frame_gpu_ms_p95)
    );
    if let (Some(f), Some(floor), Some(fill)) = (r.whole_frame_gpu_ms, r.floor_ms, r.fill_ms) {
        println!("whole frame / floors: {:.2}; / fill floors: {:.2}", f / floor, f / fill);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
    fn an_error_wgpu_reports_outside_a_scope_fails_the_bench() {
        let ctx = match GpuContext::headless() {
            Ok(c) => c,
            Err(e) if std::env::var("TIDEGRAPH_SKIP_GPU_TESTS").as_deref() == Ok("1") => {
                eprintln!("SKIPPED (no GPU adapter): {e}");
                return;
            }
            Err(e) => panic!("no GPU adapter: {e}"),
        };
        assert_eq!(no_device_errors(&ctx, "nothing"), Ok(()));
        // Invalid work outside any error scope, as a frame with a bad command would be: a
        // mappable buffer cannot also be a vertex buffer.
        let _ = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("invalid"),
            size: 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::VERTEX,
            mapped_at_creation: false,
        });
        let _ = ctx.device.poll(wgpu::PollType::wait_indefinitely());
        let err = no_device_errors(&ctx, "the measured frames").unwrap_err();
        assert!(err.contains("the measured frames") && err.contains("invalid"), "{err}");
        assert_eq!(no_device_errors(&ctx, "nothing"), Ok(()), "the errors are taken once");
    }
}
