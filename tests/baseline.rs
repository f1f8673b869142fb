//! The hand-written baseline (benches/baseline/, written against wgpu, glam and naga with no
//! tidegraph code) renders the same picture as the showcase graph, so that
//! `bench --against-baseline` compares like with like, and that command refuses any graph
//! that is not the shipped showcase.

mod common;

use std::process::Command;

use tidegraph::gpu::RenderOptions;

#[path = "../benches/baseline/handwritten.rs"]
mod handwritten;

/// The graph's picture and the baseline's, as stored `Rgba8UnormSrgb` bytes.
/// `clip_distances`: where the device has them (else both discard).
fn both_pictures(ctx: &tidegraph::GpuContext, size: (u32, u32), time: f32, clip_distances: bool) -> (Vec<u8>, Vec<u8>) {
    // The baseline predates the sun's shadow map: it draws the showcase without it.
    let settings = tidegraph::compose::Settings::none().set("shadows", "false");
    let compiled = tidegraph::compile_with(&common::repo().join("graphs/water.ron"), None, &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let options = RenderOptions { hardware_clip_distances: clip_distances, ..Default::default() };
    let (renderer, graph) = common::render_with(ctx, compiled, size, time, options);
    let mut hand = handwritten::HandWritten::new(&ctx.device, &ctx.queue, size, renderer.uses_clip_distances())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    hand.render(&ctx.queue, &mut encoder, time);
    ctx.queue.submit([encoder.finish()]);
    let by_hand = hand.pixels(&ctx.device, &ctx.queue).unwrap_or_else(|e| panic!("{e}"));
    assert!(ctx.take_uncaptured().is_empty(), "wgpu reported errors");
    (graph.into_raw(), by_hand)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_hand_written_frame_equals_the_graph_frame() {
    let ctx = gpu_or_skip!();
    // An odd size too, for the half-size reflection's rounding; two times, for the scroll;
    // the clip plane as hardware clip distances (where the device has them) and as a discard.
    let cases = [((200, 120), 0.0, true), ((161, 97), 7.5, true), ((161, 97), 7.5, false)];
    for (size, time, clip_distances) in cases {
        let (graph, by_hand) = both_pictures(ctx, size, time, clip_distances);
        assert_eq!(graph.len(), by_hand.len(), "{size:?}: picture sizes differ");
        let differ = graph.chunks(4).zip(by_hand.chunks(4)).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{size:?} at t = {time}, clip distances {clip_distances}: {differ} pixels differ");
        // Not a picture of nothing: the sky, the sand and the water all show.
        let colours: std::collections::HashSet<&[u8]> = graph.chunks(4).collect();
        assert!(colours.len() > 1000, "{size:?}: only {} colours", colours.len());
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_picture_moves_with_time() {
    // The identity test above would pass if both ignored time; they must not.
    let ctx = gpu_or_skip!();
    let (a, _) = both_pictures(ctx, (64, 40), 0.0, true);
    let (_, b) = both_pictures(ctx, (64, 40), 7.5, true);
    assert_ne!(a, b);
}

fn bench(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .arg("bench")
        .args(args)
        .args(["--against-baseline", "--set", "shadows=false", "--size", "16x16", "--frames", "1", "--warmup", "0"])
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn a_changed_graph_scene_shader_or_image_is_refused() {
    // One value changed in each kind of file the frame is drawn from; the check runs before
    // any GPU is opened, and the message names the file.
    let cases: [(&str, &str, &str); 4] = [
        ("graphs/water.ron", "\"ripple_scale\": 0.02", "\"ripple_scale\": 0.03"),
        ("assets/scenes/pool.ron", "intensity: 1.1", "intensity: 1.2"),
        ("shaders/water.wgsl", "pow(1.0 - max(dot(n, v), 0.0), 5.0)", "pow(1.0 - max(dot(n, v), 0.0), 4.0)"),
        ("assets/textures/sand.png", "", ""),
    ];
    for (file, from, to) in cases {
        let project = common::project_copy();
        let path = project.path().join(file);
        if file.ends_with(".png") {
            // Another valid image: the crate's in the sand's place.
            std::fs::copy(project.path().join("assets/textures/crate.png"), &path).unwrap();
        } else {
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.contains(from), "`{from}` is not in {file}");
            std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        }
        let out = bench(&[], project.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {stderr}");
        let name = std::path::Path::new(file).file_name().unwrap().to_str().unwrap();
        assert!(stderr.contains(name) && stderr.contains("not the shipped"), "{file}: {stderr}");
    }
}

#[test]
fn another_graph_is_refused() {
    let out = bench(&["--graph", "graphs/postprocess.ron"], &common::repo());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("postprocess.ron"), "{stderr}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_unchanged_copy_elsewhere_runs_against_the_baseline() {
    // Outside the repository: the baseline needs no path to it.
    if common::gpu().is_none() {
        return;
    }
    let project = common::project_copy();
    let out = bench(&["--json"], project.path());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(report["baseline"]["frames"], 1, "{stdout}");
}
