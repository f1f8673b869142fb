//! `tidegraph render --watch`: re-render after every successful reload, one line per event.

use std::path::Path;
use std::time::{Duration, Instant};

use tidegraph::gpu::{GpuContext, RenderOptions};
use tidegraph::reload::{LiveGraph, ReloadOutcome, Watcher, DEFAULT_DEBOUNCE};
use tidegraph::Frame;

use crate::render::Outputs;

use crate::{EXIT_GPU, EXIT_INVALID, EXIT_USAGE};

/// `input`: the graph, the scene given, and the graph's option settings.
pub fn run(
    ctx: &GpuContext,
    input: (&Path, Option<&Path>, &tidegraph::Settings),
    size: (u32, u32),
    frame: &Frame,
    outputs: &Outputs,
    options: RenderOptions,
) -> u8 {
    let (graph, scene, settings) = input;
    let mut live = match LiveGraph::with_settings(ctx, graph, scene, size, options, settings) {
        Ok(l) => l,
        Err(e) => {
            eprint!("{e}");
            return EXIT_INVALID;
        }
    };
    let out = outputs.png.as_path();
    // The PNG, and the dump and timings where asked for, after every frame.
    let write = |live: &mut LiveGraph| -> Result<(), String> {
        outputs.render(ctx, live.renderer_mut(), frame).map_err(|(_, e)| e)
    };
    if let Err(e) = write(&mut live) {
        eprintln!("error: {e}");
        return EXIT_GPU;
    }
    let mut watcher = match Watcher::new(DEFAULT_DEBOUNCE) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_USAGE;
        }
    };
    watcher.ignore(out);
    if let Err(e) = watcher.watch_files(live.files()) {
        eprintln!("warning: {e}");
    }
    // Only now: an edit made after this line is seen.
    println!("wrote {}; watching {} files", out.display(), live.files().len());
    let mut reported = std::collections::HashSet::new();
    loop {
        if let Err(e) = watcher.watch_files(live.files()) {
            eprintln!("warning: {e}");
        }
        let Some(changes) = watcher.wait(Duration::from_secs(3600)) else { continue };
        let debounce = changes.first.elapsed().as_secs_f64() * 1e3;
        let names: Vec<String> = changes.paths.iter().map(|p| short(p)).collect();
        match live.reload(ctx) {
            ReloadOutcome::Reloaded { ms, pipelines_built } => {
                let start = Instant::now();
                match write(&mut live) {
                    Ok(()) => println!(
                        "reloaded {} in {:.1} ms (debounce {debounce:.1} ms, rebuild {ms:.1} ms, render {:.1} ms, {pipelines_built} pipeline(s) compiled)",
                        names.join(", "),
                        debounce + ms + start.elapsed().as_secs_f64() * 1e3,
                        start.elapsed().as_secs_f64() * 1e3,
                    ),
                    Err(e) => eprintln!("error: {e}"),
                }
            }
            ReloadOutcome::Failed { message, repeated } => {
                if !repeated {
                    eprintln!("reload of {} failed; still showing the last good frame:\n{message}", names.join(", "));
                }
            }
        }
        for e in ctx.take_uncaptured() {
            if reported.insert(e.clone()) {
                eprintln!("warning: wgpu reported: {e}");
            }
        }
    }
}

/// A path relative to the current directory where possible.
fn short(p: &Path) -> String {
    let here = std::env::current_dir().unwrap_or_default();
    p.strip_prefix(&here).unwrap_or(p).display().to_string()
}
