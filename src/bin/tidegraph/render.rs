//! `tidegraph render`

use std::path::PathBuf;

use tidegraph::gpu::RenderOptions;
use tidegraph::headless::{dump_textures, render_frame, write_png};
use tidegraph::{Frame, GpuContext, Renderer};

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
    /// Render this many frames in a row (history textures carry from each to the next) and
    /// write the last.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    frames: u32,
    /// Frames per second: frame i is at `--time` + i / fps.
    #[arg(long, default_value_t = 30.0, conflicts_with = "dt")]
    fps: f32,
    /// Seconds between frames (instead of `--fps`).
    #[arg(long)]
    dt: Option<f32>,
    /// Also write every frame before the last, as OUT with its number before the extension
    /// (`frame.0.png`, `frame.1.png`, ...).
    #[arg(long)]
    every: bool,
}

pub fn run(args: Args) -> u8 {
    let (graph, compiled) = match args.input.open() {
        Ok(g) => g,
        Err(code) => return code,
    };
    if let Err(d) = compiled.check_size(args.size) {
        eprint!("{d}");
        return crate::EXIT_INVALID;
    }
    // A dump reads every texture after the frame, so each needs memory of its own.
    let reuse = !args.no_reuse && args.dump.is_none();
    let planned = compiled.memory_plan(args.size, reuse).planned_bytes;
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
    let options = RenderOptions {
        hardware_clip_distances: !args.no_clip_distances,
        reuse,
        // Dumps read depth through a shader and every texture as it is.
        inspectable: args.dump.is_some(),
        ..RenderOptions::for_adapter(&ctx.info)
    };
    let outputs = Outputs { png: args.out.clone(), dump: args.dump.clone(), timings: args.timings };
    let frame = Frame { time: args.time, camera: None };
    if args.watch {
        let input = (graph.as_path(), args.input.scene.as_deref(), &compiled.settings);
        return crate::watch::run(&ctx, input, args.size, &frame, &outputs, options);
    }
    let mut renderer = match Renderer::with_options(&ctx.device, &ctx.queue, compiled, args.size, options) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_GPU;
        }
    };
    if !renderer.uses_clip_distances() {
        println!("clip planes: discard fallback (no hardware clip distances)");
    }
    if !options.depth_load {
        println!("shaders: no depth-texture reads on this backend (DEPTH_LOAD undefined)");
    }
    let step = args.dt.unwrap_or(1.0 / args.fps.max(1e-3));
    for i in 0..args.frames - 1 {
        let f = Frame { time: args.time + i as f32 * step, camera: None };
        match render_frame(&ctx, &mut renderer, &f) {
            Ok(img) if args.every => {
                let path = numbered(&args.out, i);
                if let Err(e) = write_png(&path, &img) {
                    eprintln!("error: cannot write `{}`: {e}", path.display());
                    return EXIT_USAGE;
                }
            }
            Ok(_) => {}
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_GPU;
            }
        }
    }
    let frame = Frame { time: args.time + (args.frames - 1) as f32 * step, ..frame };
    let code = match outputs.render(&ctx, &mut renderer, &frame) {
        Ok(()) => 0,
        Err((code, e)) => {
            eprintln!("error: {e}");
            code
        }
    };
    for e in ctx.take_uncaptured() {
        eprintln!("warning: wgpu reported: {e}");
    }
    code
}

/// `frame.png` as `frame.<i>.png`.
fn numbered(out: &std::path::Path, i: u32) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = out.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    out.with_file_name(format!("{stem}.{i}{ext}"))
}

/// What `render` writes after each frame: the PNG, the dump, the timings.
pub struct Outputs {
    /// The frame's PNG.
    pub png: PathBuf,
    /// Where to dump every texture, if anywhere.
    pub dump: Option<PathBuf>,
    /// Print per-pass times.
    pub timings: bool,
}

impl Outputs {
    /// Renders a frame and writes every output; `Err` holds the exit status and the message.
    pub fn render(&self, ctx: &GpuContext, renderer: &mut Renderer, frame: &Frame) -> Result<(), (u8, String)> {
        let gpu_timing = self.timings && renderer.enable_gpu_timing(&ctx.device, &ctx.queue);
        // With timings, a first frame warms the pipelines up; the second is measured.
        if self.timings {
            render_frame(ctx, renderer, frame).map_err(|e| (EXIT_GPU, e.to_string()))?;
        }
        let image = render_frame(ctx, renderer, frame).map_err(|e| (EXIT_GPU, e.to_string()))?;
        let timings = self.timings.then(|| renderer.timings(&ctx.device));
        write_png(&self.png, &image)
            .map_err(|e| (EXIT_USAGE, format!("cannot write `{}`: {e}", self.png.display())))?;
        println!("wrote {} ({}x{})", self.png.display(), image.width(), image.height());
        if let Some(dir) = &self.dump {
            let dump = dump_textures(ctx, renderer, dir).map_err(|e| (EXIT_USAGE, e.to_string()))?;
            for f in &dump.written {
                println!("wrote {}", f.display());
            }
            for (name, why) in &dump.skipped {
                println!("skipped {name}: {why}");
            }
        }
        if let Some(t) = timings {
            print_timings(&t, gpu_timing);
        }
        Ok(())
    }
}

/// Prints per-pass times, and the frame's.
fn print_timings(timings: &[tidegraph::gpu::PassTiming], gpu: bool) {
    if !gpu {
        println!("(this adapter has no timestamp queries: CPU times only)");
    }
    println!("{:<16} {:>10} {:>12}", "pass", "gpu ms", "cpu record us");
    for t in timings {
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
