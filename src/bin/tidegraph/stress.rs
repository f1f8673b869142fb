//! `tidegraph bench --stress 1000,5000,100000`: CPU (and, with timestamps, GPU) time per
//! frame of graphs/gpu_culling.ron on generated scenes of that many objects, for each way it
//! draws them, side by side: one draw per object chosen on the CPU, one instanced draw per
//! batch, and culling on the GPU with one indirect draw per batch.

use tidegraph::bench::{run, stress::stress_scene};
use tidegraph::gpu::{GpuContext, RenderOptions};
use tidegraph::Settings;

use crate::{EXIT_GPU, EXIT_USAGE};

const WAYS: [&str; 3] = ["cpu", "instanced", "gpu"];

/// One measured configuration.
#[derive(serde::Serialize)]
struct Row {
    objects: usize,
    selection: &'static str,
    frame_cpu_us_median: f64,
    frame_cpu_us_p95: f64,
    whole_frame_gpu_ms: Option<f64>,
}

#[allow(clippy::too_many_arguments)]
pub fn run_stress(
    ctx: &GpuContext,
    graph: &std::path::Path,
    counts: &[usize],
    size: (u32, u32),
    frames: usize,
    warmup: usize,
    options: RenderOptions,
    json: bool,
) -> u8 {
    let dir = std::env::temp_dir().join(format!("tidegraph-stress-{}", std::process::id()));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("error: cannot create `{}`: {e}", dir.display());
        return EXIT_USAGE;
    }
    let mut rows = Vec::new();
    for &n in counts {
        let scene = dir.join(format!("stress_{n}.ron"));
        if let Err(e) = std::fs::write(&scene, stress_scene(n, 12)) {
            eprintln!("error: cannot write `{}`: {e}", scene.display());
            return EXIT_USAGE;
        }
        for way in WAYS {
            let settings = Settings::none().set("selection", way);
            let compiled = match tidegraph::compile_with(graph, Some(&scene), &settings) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("{e}");
                    return EXIT_USAGE;
                }
            };
            match run(ctx, compiled, size, frames, warmup, options) {
                Ok(r) => rows.push(Row {
                    objects: n,
                    selection: way,
                    frame_cpu_us_median: r.frame_cpu_us_median,
                    frame_cpu_us_p95: r.frame_cpu_us_p95,
                    whole_frame_gpu_ms: r.whole_frame_gpu_ms,
                }),
                Err(e) => {
                    eprintln!("error: {n} objects, selection={way}: {e}");
                    return EXIT_GPU;
                }
            }
        }
        let _ = std::fs::remove_file(&scene);
    }
    let _ = std::fs::remove_dir(&dir);
    if json {
        let value = serde_json::json!({"adapter": ctx.info.name, "backend": format!("{:?}", ctx.info.backend), "size": [size.0, size.1], "frames": frames, "rows": rows});
        println!("{}", serde_json::to_string_pretty(&value).unwrap_or_default());
        return 0;
    }
    println!(
        "{} ({:?}), {}x{}, {frames} frames each; CPU us per frame (median), GPU ms per frame where timed",
        ctx.info.name, ctx.info.backend, size.0, size.1
    );
    println!(
        "{:>8}  {:>22}  {:>22}  {:>22}  {:>9}",
        "objects", "per object (cpu)", "instanced", "culled on GPU (gpu)", "cpu / gpu"
    );
    for n in counts {
        let cell = |way: &str| rows.iter().find(|r| r.objects == *n && r.selection == way);
        let text = |way: &str| {
            cell(way).map_or("-".into(), |r| {
                format!(
                    "{:.0} us {}",
                    r.frame_cpu_us_median,
                    r.whole_frame_gpu_ms.map_or("".into(), |g| format!("{g:.2} ms"))
                )
            })
        };
        let ratio = match (cell("cpu"), cell("gpu")) {
            (Some(a), Some(b)) if b.frame_cpu_us_median > 0.0 => {
                format!("{:.1}x", a.frame_cpu_us_median / b.frame_cpu_us_median)
            }
            _ => "-".into(),
        };
        println!("{n:>8}  {:>22}  {:>22}  {:>22}  {ratio:>9}", text("cpu"), text("instanced"), text("gpu"));
    }
    0
}
