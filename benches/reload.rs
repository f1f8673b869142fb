//! Hot-reload latency over repeated one-shader edits, on a copy of the shipped files:
//! from writing the file to the watcher reporting it (debounce), to the new state built
//! beside the old (rebuild), to the first frame with the new content finished on the GPU.
//! Prints the medians. `cargo bench --bench reload [-- EDITS]`.

use std::path::Path;
use std::time::{Duration, Instant};

use tidegraph::gpu::RenderOptions;
use tidegraph::reload::{LiveGraph, ReloadOutcome, Watcher, DEFAULT_DEBOUNCE};
use tidegraph::{Frame, GpuContext};

fn copy_tree(from: &Path, to: &Path) {
    for sub in ["graphs", "shaders", "shaders/modules", "assets/scenes", "assets/textures"] {
        std::fs::create_dir_all(to.join(sub)).unwrap();
        for e in std::fs::read_dir(from.join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                continue;
            }
            std::fs::copy(&p, to.join(sub).join(p.file_name().unwrap())).unwrap();
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let edits: usize = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(12);
    let ctx = GpuContext::headless().expect("a GPU adapter");
    let dir = tempfile::tempdir().unwrap();
    // The repository this was built from, or the current directory where it was carried.
    let built_in = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = if built_in.join("graphs").is_dir() { built_in.to_path_buf() } else { std::env::current_dir().unwrap() };
    copy_tree(&root, dir.path());
    let graph = dir.path().join("graphs/water.ron");
    let shader = dir.path().join("shaders/lit.wgsl");
    let mut live = LiveGraph::new(&ctx, &graph, None, (1280, 720), RenderOptions::default()).unwrap();
    let mut watcher = Watcher::new(DEFAULT_DEBOUNCE).unwrap();
    watcher.watch_files(live.files()).unwrap();
    let original = std::fs::read_to_string(&shader).unwrap();
    let (mut debounce, mut rebuild, mut first_frame, mut total) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..edits {
        let text = original.replace("vec3f(0.16, 0.18, 0.22)", &format!("vec3f(0.16, 0.18, 0.{})", 22 + i % 2));
        let written = Instant::now();
        std::fs::write(&shader, text).unwrap();
        let Some(_) = watcher.wait(Duration::from_secs(10)) else { panic!("the edit was not seen") };
        let seen = Instant::now();
        let ReloadOutcome::Reloaded { .. } = live.reload(&ctx) else { panic!("{:?}", live.error()) };
        let built = Instant::now();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        live.renderer_mut().render(&ctx.queue, &mut encoder, &Frame::default(), None);
        ctx.queue.submit([encoder.finish()]);
        ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        let done = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        debounce.push(ms(written, seen));
        rebuild.push(ms(seen, built));
        first_frame.push(ms(built, done));
        total.push(ms(written, done));
        std::thread::sleep(Duration::from_millis(100));
    }
    println!("adapter: {}", ctx.describe());
    println!("{edits} one-shader edits of shaders/lit.wgsl at 1280x720, medians:");
    println!("  debounce (write to event)   {:>7.1} ms", median(&mut debounce));
    println!("  rebuild (compile + build)   {:>7.1} ms", median(&mut rebuild));
    println!("  first frame (GPU finished)  {:>7.1} ms", median(&mut first_frame));
    println!("  end to end                  {:>7.1} ms", median(&mut total));
}
