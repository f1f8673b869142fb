//! `tidegraph bench`: per-pass GPU and CPU times over many frames, beside the fill floor.

use std::path::PathBuf;

use tidegraph::bench::{run, BenchReport};
use tidegraph::gpu::{GpuContext, RenderOptions};

use crate::{EXIT_GPU, EXIT_USAGE};

#[derive(clap::Args)]
pub struct Args {
    /// The graph file (default: the one `tidegraph.ron` names).
    #[arg(long)]
    graph: Option<PathBuf>,
    /// The scene file (default: the one the graph names).
    #[arg(long)]
    scene: Option<PathBuf>,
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
}

pub fn run_cli(args: Args) -> u8 {
    let graph = match crate::project::graph_or_default(args.graph) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_USAGE;
        }
    };
    let compiled = match crate::compile_or_report(&graph, args.scene.as_deref()) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let ctx = match GpuContext::headless() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_GPU;
        }
    };
    let options = RenderOptions { reuse: !args.no_reuse, ..RenderOptions::for_adapter(&ctx.info) };
    let report = match run(&ctx, compiled, args.size, args.frames.max(1), args.warmup, options) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_GPU;
        }
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
    } else {
        print_table(&report);
    }
    0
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
        "{:<14} {:>9} {:>9} {:>10} {:>10} {:>9} {:>9} {:>9}",
        "pass", "gpu ms", "p95", "cpu us", "p95", "read MiB", "write MiB", "floor ms"
    );
    for p in &r.passes {
        println!(
            "{:<14} {:>9} {:>9} {:>10.1} {:>10.1} {:>9} {:>9} {:>9}",
            p.name,
            ms(p.gpu_ms_median),
            ms(p.gpu_ms_p95),
            p.cpu_us_median,
            p.cpu_us_p95,
            mib(p.bytes_read),
            mib(p.bytes_written),
            ms(p.floor_ms)
        );
    }
    println!(
        "{:<14} {:>9} {:>9} {:>10.1} {:>10.1} {:>9} {:>9} {:>9}",
        "frame",
        ms(r.frame_gpu_ms_median),
        ms(r.frame_gpu_ms_p95),
        r.frame_cpu_us_median,
        r.frame_cpu_us_p95,
        "",
        "",
        ms(r.floor_ms)
    );
    if let (Some(f), Some(floor)) = (r.frame_gpu_ms_median, r.floor_ms) {
        println!("frame / fill floor: {:.2}", f / floor);
    }
}
