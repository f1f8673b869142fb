//! Compile-time costs per pass, for generated graphs of 10 to 10,000 passes in two shapes:
//! *chain* (pass i samples what pass i-1 wrote; the last writes the output) and *wide* (n-1
//! independent passes each write a texture that one final pass samples). Timed separately:
//! building the graph from its description, schedule + lifetimes + memory plan, and parse +
//! validate of the same graph as RON text. Also the CPU cost of recording a frame of n
//! trivial passes. `cargo bench --bench compile`.

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use tidegraph::desc::GraphDesc;
use tidegraph::diag::Source;
use tidegraph::load::parse_str;

const SIZES: [usize; 4] = [10, 100, 1_000, 10_000];

#[path = "support/graphs.rs"]
mod graphs;

use graphs::project;

fn parse(path: &Path, text: &str) -> tidegraph::load::Parsed<GraphDesc> {
    parse_str(Source::new(path, text.to_owned()), "Graph").unwrap()
}

/// Schedule, lifetimes and memory plan, as a re-plan does: the lifetimes the memory planner
/// sees come from the schedule just made.
fn plan_once(compiled: &tidegraph::Compiled) -> tidegraph::plan::MemoryPlan {
    use tidegraph::plan::{plan_memory, schedule, CompatKey, FormatClass, MemoryNode};
    let g = &compiled.graph;
    let p = schedule(&g.texture_nodes, &g.pass_nodes, g.output, &g.name_order).unwrap();
    let key = CompatKey {
        size: (64, 64),
        samples: 1,
        format: FormatClass::of(tidegraph::desc::Format::Rgba8Unorm),
        shape: Default::default(),
    };
    let nodes: Vec<MemoryNode> = (0..g.texture_nodes.len())
        .map(|t| MemoryNode {
            key: (t != g.output).then_some(key),
            bytes: 64 * 64 * 4,
            lifetime: p.lifetimes[t],
            always: t == g.output,
        })
        .collect();
    plan_memory(&nodes, true)
}

// Setup happens inside each benchmark's closure, so that a filtered run (`-- summary`)
// does none of it.
fn compile_costs(c: &mut Criterion) {
    for shape in ["chain", "wide"] {
        let mut build = c.benchmark_group(format!("build/{shape}"));
        for n in SIZES {
            build.throughput(Throughput::Elements(n as u64));
            build.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
                let (_dir, path, text) = project(shape, n);
                let parsed = parse(&path, &text);
                b.iter(|| tidegraph::validate::build_graph(&parsed));
            });
        }
        build.finish();

        let mut plan = c.benchmark_group(format!("schedule+lifetimes+memory/{shape}"));
        for n in SIZES {
            plan.throughput(Throughput::Elements(n as u64));
            plan.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
                let (_dir, path, _) = project(shape, n);
                let compiled = tidegraph::compile(&path, None).unwrap_or_else(|e| panic!("{e}"));
                b.iter(|| plan_once(&compiled));
            });
        }
        plan.finish();

        let mut pv = c.benchmark_group(format!("parse+validate/{shape}"));
        pv.sample_size(10);
        for n in SIZES {
            pv.throughput(Throughput::Elements(n as u64));
            pv.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
                let (_dir, path, text) = project(shape, n);
                b.iter(|| tidegraph::compile_source(Source::new(&path, text.clone()), None).unwrap());
            });
        }
        pv.finish();
    }
}

/// CPU time to record one frame of n trivial passes (a chain), without submitting it.
fn record_costs(c: &mut Criterion) {
    let mut group = c.benchmark_group("record/chain");
    let mut ctx = None;
    for n in [10, 100, 1_000] {
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            let ctx = ctx.get_or_insert_with(|| tidegraph::GpuContext::headless().expect("a GPU adapter"));
            let (_dir, path, _) = project("chain", n);
            let compiled = tidegraph::compile(&path, None).unwrap();
            let mut r = tidegraph::Renderer::new(&ctx.device, &ctx.queue, compiled, (64, 64)).unwrap();
            let frame = tidegraph::Frame::default();
            b.iter(|| {
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                r.render(&ctx.queue, &mut encoder, &frame, None);
                encoder
            });
            // Keep the queue from growing: submit one frame and wait.
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            r.render(&ctx.queue, &mut encoder, &frame, None);
            ctx.queue.submit([encoder.finish()]);
            let _ = ctx.device.poll(wgpu::PollType::wait_indefinitely());
        });
    }
    group.finish();
}

/// The table the issue asks for: nanoseconds per pass, every size and shape (criterion's own
/// output above gives the confidence intervals). Each figure is the median and the best of 11
/// batches, a batch repeating the work until it takes 2 ms, so that small graphs are not
/// timer-bound. On a shared machine noise only adds time: the best is the steadier figure.
fn summary(_: &mut Criterion) {
    let median = |f: &mut dyn FnMut()| -> (f64, f64) {
        let t = std::time::Instant::now();
        f();
        let once = t.elapsed().as_secs_f64();
        let reps = ((2e-3 / once.max(1e-9)) as usize).clamp(1, 100_000);
        let mut v: Vec<f64> = (0..11)
            .map(|_| {
                let t = std::time::Instant::now();
                for _ in 0..reps {
                    f();
                }
                t.elapsed().as_secs_f64() * 1e9 / reps as f64
            })
            .collect();
        v.sort_by(f64::total_cmp);
        (v[5], v[0])
    };
    println!(
        "\nns per pass, median / best of 11 batches\n{:<6} {:>7} {:>15} {:>26} {:>18}",
        "shape", "passes", "build", "schedule+lifetimes+memory", "parse+validate"
    );
    let mut thousand = Vec::new();
    for shape in ["chain", "wide"] {
        for n in SIZES {
            let (_dir, path, text) = project(shape, n);
            let parsed = parse(&path, &text);
            let build = median(&mut || {
                std::hint::black_box(tidegraph::validate::build_graph(&parsed));
            });
            let compiled = tidegraph::compile(&path, None).unwrap();
            let plan = median(&mut || {
                std::hint::black_box(plan_once(&compiled));
            });
            let pv = median(&mut || {
                std::hint::black_box(tidegraph::compile_source(Source::new(&path, text.clone()), None).unwrap());
            });
            let per = |(m, b): (f64, f64)| format!("{:.1} / {:.1}", m / n as f64, b / n as f64);
            println!("{shape:<6} {n:>7} {:>15} {:>26} {:>18}", per(build), per(plan), per(pv));
            if n == 1_000 {
                // The shaders' share: naga parsing and validating them, which the graph's size
                // does not change (the wide graph's gather shader has 999 bindings).
                let dir = path.parent().unwrap().to_path_buf();
                let naga = median(&mut || {
                    for f in ["first.wgsl", "copy.wgsl", "gather.wgsl"] {
                        std::hint::black_box(tidegraph::shader::ShaderInfo::load(&dir.join(f)).unwrap());
                    }
                });
                thousand.push(format!(
                    "{shape}: {:.2} ms (best {:.2}), of which loading the three shaders {:.2} ms",
                    pv.0 / 1e6,
                    pv.1 / 1e6,
                    naga.0 / 1e6
                ));
            }
        }
    }
    println!("\nparse+validate of the 1,000-pass file, median:");
    for line in thousand {
        println!("  {line}");
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(1)).sample_size(20);
    targets = compile_costs, record_costs, summary
}
criterion_main!(benches);
