//! `tidegraph render`

use std::path::PathBuf;

use tidegraph::gpu::RenderOptions;
use tidegraph::headless::{dump_textures, render_image, write_png};
use tidegraph::{Frame, GpuContext};

use crate::{EXIT_GPU, EXIT_USAGE};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: crate::GraphArgs,
    /// Output size.
    #[arg(long, default_value = "1280x720", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// Time in seconds.
    #[arg(long, default_value_t = 0.0)]
    time: f32,
    /// The PNG to write.
    #[arg(long, default_value = "frame.png")]
    out: PathBuf,
    /// Also write every texture of the graph as DIR/<name>.png.
    #[arg(long)]
    dump: Option<PathBuf>,
    /// Use the shaders' discard fallback even where the adapter has hardware clip distances.
    #[arg(long)]
    no_clip_distances: bool,
    /// Give every texture its own memory (no sharing between transient textures).
    #[arg(long)]
    no_reuse: bool,
    /// Refuse graphs whose textures would need more than this many bytes at this size.
    #[arg(long)]
    max_memory: Option<u64>,
    /// Keep running: re-render the PNG after every successful reload of the graph's files.
    #[arg(long)]
    watch: bool,
    /// Print each pass's GPU time (where the adapter has timestamp queries) and CPU time.
    #[arg(long)]
    timings: bool,
}

pub fn run(args: Args) -> u8 {
    let (graph, compiled) = match args.input.open() {
        Ok(g) => g,
        Err(code) => return code,
    };
    let planned = compiled.memory_plan(args.size, !args.no_reuse && args.dump.is_none()).planned_bytes;
    if let Some(max) = args.max_memory {
        if planned > max {
            eprintln!(
                "error: `{}` at {}x{} needs {planned} bytes of textures (see `tidegraph plan`), over --max-memory {max}",
                graph.display(),
                args.size.0,
                args.size.1
            );
            return crate::EXIT_INVALID;
        }
    }
    let ctx = match crate::open_gpu() {
        Ok(c) => c,
        Err(code) => return code,
    };
    println!("adapter: {}", ctx.describe());
    if args.watch {
        let options = RenderOptions {
            hardware_clip_distances: !args.no_clip_distances,
            reuse: !args.no_reuse,
            ..RenderOptions::for_adapter(&ctx.info)
        };
        return crate::watch::run(&ctx, &graph, args.input.scene.as_deref(), args.size, args.time, &args.out, options);
    }
    let frame = Frame { time: args.time, camera: None };
    // A dump reads every texture after the frame, so each needs memory of its own.
    let reuse = !args.no_reuse && args.dump.is_none();
    let options = RenderOptions {
        hardware_clip_distances: !args.no_clip_distances,
        reuse,
        ..RenderOptions::for_adapter(&ctx.info)
    };
    let (renderer, image) = match render_image(&ctx, compiled, args.size, &frame, options) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_GPU;
        }
    };
    if args.timings {
        print_timings(&ctx, renderer, &frame);
        return 0;
    }
    if !renderer.uses_clip_distances() {
        println!("clip planes: discard fallback (no hardware clip distances)");
    }
    if !options.depth_load {
        println!("shaders: no depth-texture reads on this backend (DEPTH_LOAD undefined)");
    }
    if let Err(e) = write_png(&args.out, &image) {
        eprintln!("error: cannot write `{}`: {e}", args.out.display());
        return EXIT_USAGE;
    }
    println!("wrote {} ({}x{})", args.out.display(), args.size.0, args.size.1);
    if let Some(dir) = &args.dump {
        match dump_textures(&ctx, &renderer, dir) {
            Ok(files) => {
                for f in files {
                    println!("wrote {}", f.display());
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_USAGE;
            }
        }
    }
    for e in ctx.take_uncaptured() {
        eprintln!("warning: wgpu reported: {e}");
    }
    0
}

/// Renders the frame twice more with timing on (the first warms the pipelines up) and prints
/// the second's per-pass times.
fn print_timings(ctx: &GpuContext, mut renderer: tidegraph::Renderer, frame: &Frame) {
    let gpu = renderer.enable_gpu_timing(&ctx.device, &ctx.queue);
    let mut timings = Vec::new();
    for _ in 0..2 {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(&ctx.queue, &mut encoder, frame, None);
        ctx.queue.submit([encoder.finish()]);
        timings = renderer.timings(&ctx.device);
    }
    if !gpu {
        println!("(this adapter has no timestamp queries: CPU times only)");
    }
    println!("{:<16} {:>10} {:>12}", "pass", "gpu ms", "cpu record us");
    for t in &timings {
        println!("{:<16} {:>10} {:>12.1}", t.name, t.gpu_ms.map_or("-".into(), |g| format!("{g:.3}")), t.cpu_us);
    }
    let gpu_total: Option<f64> = timings.iter().map(|t| t.gpu_ms).sum();
    println!(
        "{:<16} {:>10} {:>12.1}",
        "frame",
        gpu_total.map_or("-".into(), |g| format!("{g:.3}")),
        timings.iter().map(|t| t.cpu_us).sum::<f64>()
    );
}
