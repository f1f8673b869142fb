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

const SHADER: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main(v: VsOut) -> @location(0) vec4f { return textureLoad(src, vec2i(v.p.xy), 0); }
"#;
const FIRST: &str = r#"
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(0.5); }
"#;

/// The graph's RON text. Wide graphs bind every texture in the final pass, through one
/// binding per input of a generated shader, so the wide shader is generated too.
fn graph_text(shape: &str, n: usize) -> (String, String) {
    let mut t = String::from("Graph(\n    output: \"out\",\n    textures: [\n        (name: \"out\", format: Rgba8Unorm, size: Fixed(64, 64)),\n");
    for i in 0..n - 1 {
        t.push_str(&format!("        (name: \"t{i}\", format: Rgba8Unorm, size: Fixed(64, 64)),\n"));
    }
    t.push_str("    ],\n    pipelines: [\n");
    t.push_str("        Render(name: \"first\", shader: \"first.wgsl\", vertex_layout: None, targets: [(format: Rgba8Unorm)]),\n");
    t.push_str("        Render(name: \"copy\", shader: \"copy.wgsl\", vertex_layout: None, targets: [(format: Rgba8Unorm)]),\n");
    t.push_str("        Render(name: \"gather\", shader: \"gather.wgsl\", vertex_layout: None, targets: [(format: Rgba8Unorm)]),\n");
    t.push_str("    ],\n    passes: [\n");
    let mut gather = String::new();
    match shape {
        "chain" => {
            for i in 0..n {
                let out = if i == n - 1 { "out".to_string() } else { format!("t{i}") };
                if i == 0 {
                    t.push_str(&format!(
                        "        Render(name: \"p{i}\", pipeline: \"first\", color: [(texture: \"{out}\")]),\n"
                    ));
                } else {
                    t.push_str(&format!(
                        "        Render(name: \"p{i}\", pipeline: \"copy\", color: [(texture: \"{out}\")], inputs: [Texture(binding: 0, texture: \"t{}\")]),\n",
                        i - 1
                    ));
                }
            }
            gather.push_str(FIRST);
        }
        _ => {
            for i in 0..n - 1 {
                t.push_str(&format!(
                    "        Render(name: \"p{i}\", pipeline: \"first\", color: [(texture: \"t{i}\")]),\n"
                ));
            }
            let inputs: Vec<String> = (0..n - 1).map(|i| format!("Texture(binding: {i}, texture: \"t{i}\")")).collect();
            t.push_str(&format!(
                "        Render(name: \"final\", pipeline: \"gather\", color: [(texture: \"out\")], inputs: [{}]),\n",
                inputs.join(", ")
            ));
            for i in 0..n - 1 {
                gather.push_str(&format!("@group(0) @binding({i}) var t{i}: texture_2d<f32>;\n"));
            }
            gather.push_str(FIRST);
        }
    }
    t.push_str("    ],\n)\n");
    (t, gather)
}

fn project(shape: &str, n: usize) -> (tempfile::TempDir, std::path::PathBuf, String) {
    let dir = tempfile::tempdir().unwrap();
    let (text, gather) = graph_text(shape, n);
    std::fs::write(dir.path().join("first.wgsl"), FIRST).unwrap();
    std::fs::write(dir.path().join("copy.wgsl"), SHADER).unwrap();
    std::fs::write(dir.path().join("gather.wgsl"), gather).unwrap();
    let path = dir.path().join("graph.ron");
    std::fs::write(&path, &text).unwrap();
    (dir, path, text)
}

fn parse(path: &Path, text: &str) -> tidegraph::load::Parsed<GraphDesc> {
    parse_str(Source::new(path, text.to_owned()), "Graph").unwrap()
}

fn compile_costs(c: &mut Criterion) {
    for shape in ["chain", "wide"] {
        let mut build = c.benchmark_group(format!("build/{shape}"));
        for n in SIZES {
            let (_dir, path, text) = project(shape, n);
            let parsed = parse(&path, &text);
            build.throughput(Throughput::Elements(n as u64));
            build.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| tidegraph::validate::build_graph(&parsed));
            });
        }
        build.finish();

        let mut plan = c.benchmark_group(format!("schedule+lifetimes+memory/{shape}"));
        for n in SIZES {
            let (_dir, path, text) = project(shape, n);
            let compiled = tidegraph::compile(&path, None).unwrap_or_else(|e| panic!("{e}"));
            let g = &compiled.graph;
            plan.throughput(Throughput::Elements(n as u64));
            plan.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| {
                    let p =
                        tidegraph::plan::schedule_by(&g.texture_nodes, &g.pass_nodes, g.output, &g.name_order).unwrap();
                    let nodes: Vec<tidegraph::plan::MemoryNode> = (0..g.texture_nodes.len())
                        .map(|t| tidegraph::plan::MemoryNode {
                            key: (t != g.output).then_some(tidegraph::plan::CompatKey {
                                size: (64, 64),
                                samples: 1,
                                format: tidegraph::plan::FormatClass::of(tidegraph::desc::Format::Rgba8Unorm),
                            }),
                            bytes: 64 * 64 * 4,
                            lifetime: p.lifetimes[t],
                            always: t == g.output,
                        })
                        .collect();
                    tidegraph::plan::plan_memory(&nodes, true)
                });
            });
            let _ = text;
        }
        plan.finish();

        let mut pv = c.benchmark_group(format!("parse+validate/{shape}"));
        pv.sample_size(10);
        for n in SIZES {
            let (_dir, path, text) = project(shape, n);
            pv.throughput(Throughput::Elements(n as u64));
            pv.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| tidegraph::compile_source(Source::new(&path, text.clone()), None).unwrap());
            });
        }
        pv.finish();
    }
}

/// CPU time to record one frame of n trivial passes (a chain), without submitting it.
fn record_costs(c: &mut Criterion) {
    let Ok(ctx) = tidegraph::GpuContext::headless() else {
        eprintln!("no GPU adapter: the per-frame recording benchmark is not run");
        return;
    };
    let mut group = c.benchmark_group("record/chain");
    for n in [10, 100, 1_000] {
        let (_dir, path, _) = project("chain", n);
        let compiled = tidegraph::compile(&path, None).unwrap();
        let mut r = tidegraph::Renderer::new(&ctx.device, &ctx.queue, compiled, (64, 64)).unwrap();
        let frame = tidegraph::Frame::default();
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                r.render(&ctx.queue, &mut encoder, &frame, None);
                encoder
            });
        });
        // Keep the queue from growing: submit one frame and wait.
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        r.render(&ctx.queue, &mut encoder, &frame, None);
        ctx.queue.submit([encoder.finish()]);
        let _ = ctx.device.poll(wgpu::PollType::wait_indefinitely());
    }
    group.finish();
}

/// The table the issue asks for: nanoseconds per pass, median of several runs, every size and
/// shape (criterion's own output above gives the confidence intervals).
fn summary(_: &mut Criterion) {
    let median = |f: &mut dyn FnMut()| {
        let mut v: Vec<f64> = (0..7)
            .map(|_| {
                let t = std::time::Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e9
            })
            .collect();
        v.sort_by(f64::total_cmp);
        v[3]
    };
    println!(
        "\nns per pass (median of 7)\n{:<6} {:>7} {:>10} {:>26} {:>16}",
        "shape", "passes", "build", "schedule+lifetimes+memory", "parse+validate"
    );
    for shape in ["chain", "wide"] {
        for n in SIZES {
            let (_dir, path, text) = project(shape, n);
            let parsed = parse(&path, &text);
            let build = median(&mut || {
                std::hint::black_box(tidegraph::validate::build_graph(&parsed));
            });
            let compiled = tidegraph::compile(&path, None).unwrap();
            let g = &compiled.graph;
            let plan = median(&mut || {
                let p = tidegraph::plan::schedule_by(&g.texture_nodes, &g.pass_nodes, g.output, &g.name_order).unwrap();
                std::hint::black_box(compiled.memory_plan((64, 64), true));
                std::hint::black_box(p);
            });
            let pv = median(&mut || {
                std::hint::black_box(tidegraph::compile_source(Source::new(&path, text.clone()), None).unwrap());
            });
            let per = |x: f64| x / n as f64;
            println!("{shape:<6} {n:>7} {:>10.1} {:>26.1} {:>16.1}", per(build), per(plan), per(pv));
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(1)).sample_size(20);
    targets = compile_costs, record_costs, summary
}
criterion_main!(benches);
