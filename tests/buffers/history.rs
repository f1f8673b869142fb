//! History buffers (two copies swapped every frame, last frame's read through
//! `PreviousBuffer`), and history and persistent contents kept across a rebuild where their
//! descriptions did not change, reset where they did.

use crate::{common, gpu_or_skip};

use tidegraph::gpu::Renderer;
use tidegraph::{Frame, GpuContext};

fn graph(edits: &[(&str, &str)]) -> common::TempGraph {
    let mut text = std::fs::read_to_string(common::repo().join("tests/graphs/buffers/history.ron")).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "`{from}` is not in the graph");
        text = text.replace(from, to);
    }
    common::temp_files(&[("history.ron", &text.replace("\"../../", "\"{repo}/tests/"))])
}

fn frames(ctx: &GpuContext, r: &mut Renderer, n: usize) {
    for i in 0..n {
        tidegraph::headless::render_frame(ctx, r, &Frame { time: i as f32 / 30.0, camera: None }).unwrap();
    }
}

fn counter(ctx: &GpuContext, r: &Renderer) -> Vec<u32> {
    bytemuck::cast_slice(&r.read_buffer(&ctx.device, &ctx.queue, "counter").unwrap().unwrap()).to_vec()
}

/// The history texture's red, in 1/255 steps: the frames it counted.
fn tally(ctx: &GpuContext, r: &Renderer) -> u8 {
    common::texture(ctx, r, "tally").get_pixel(0, 0)[0]
}

/// What the counter holds after `n` frames: element i grows by i + 1 a frame from zero.
fn counted(n: u32, elements: u32) -> Vec<u32> {
    (0..elements).map(|i| n * (i + 1)).collect()
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_history_buffer_adds_to_last_frames_copy() {
    let ctx = gpu_or_skip!();
    let g = graph(&[]);
    let mut r = Renderer::new(&ctx.device, &ctx.queue, common::compile(&g.path, None), (4, 4)).unwrap();
    for n in 1..=5 {
        frames(ctx, &mut r, 1);
        assert_eq!(counter(ctx, &r), counted(n, 4), "after {n} frames");
    }
    assert_eq!(tally(ctx, &r), 5);
    // A camera cut: both copies start again from the initial contents.
    r.reset_history();
    frames(ctx, &mut r, 2);
    assert_eq!(counter(ctx, &r), counted(2, 4));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn history_survives_a_rebuild_with_an_unrelated_edit_and_resets_when_its_buffer_changes() {
    let ctx = gpu_or_skip!();
    let g = graph(&[]);
    let mut r = Renderer::new(&ctx.device, &ctx.queue, common::compile(&g.path, None), (4, 4)).unwrap();
    frames(ctx, &mut r, 3);
    assert_eq!(counter(ctx, &r), counted(3, 4));

    // The output's size changes; the counter and the tally do not.
    let edited = graph(&[("size: Fixed(4, 4)", "size: Fixed(8, 8)")]);
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&edited.path, None)).unwrap();
    frames(ctx, &mut r, 1);
    assert_eq!(counter(ctx, &r), counted(4, 4), "the counter was not kept");
    assert_eq!(tally(ctx, &r), 4, "the history texture was not kept");
    // An odd number of frames: the kept copies swap places in the new renderer.
    frames(ctx, &mut r, 2);
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&g.path, None)).unwrap();
    frames(ctx, &mut r, 1);
    assert_eq!(counter(ctx, &r), counted(7, 4));
    assert_eq!(tally(ctx, &r), 7);

    // A counter of another size is new: it and every other history resource start again.
    let resized = graph(&[("size: Bytes(16)", "size: Bytes(32)")]);
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&resized.path, None)).unwrap();
    frames(ctx, &mut r, 1);
    assert_eq!(counter(ctx, &r), counted(1, 8));
    assert_eq!(tally(ctx, &r), 1);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_persistent_buffer_survives_a_rebuild_and_is_new_when_its_size_changes() {
    let ctx = gpu_or_skip!();
    // As a persistent buffer that adds to itself: one binding, no previous copy.
    let persistent = [
        ("kind: History)", "kind: Persistent)"),
        ("PreviousBuffer(binding: 0, buffer: \"counter\")", "StorageBuffer(binding: 0, buffer: \"zeros\")"),
        ("buffers: [", "buffers: [(name: \"zeros\", size: Bytes(64), kind: Persistent, init: File(\"zeros.bin\")), "),
        ("previous[i] + i + 1u", "current[i] + previous[i] + i + 1u"),
    ];
    let make = |extra: &[(&str, &str)]| {
        let mut text = std::fs::read_to_string(common::repo().join("tests/graphs/buffers/history.ron")).unwrap();
        let mut shader = std::fs::read_to_string(common::repo().join("tests/shaders/buffers/count.wgsl")).unwrap();
        for (from, to) in persistent.iter().chain(extra) {
            if shader.contains(from) {
                shader = shader.replace(from, to);
            } else {
                assert!(text.contains(from), "`{from}` is in neither file");
                text = text.replace(from, to);
            }
        }
        let text = text.replace("../../shaders/buffers/count.wgsl", "count.wgsl");
        let g = common::temp_files(&[("persistent.ron", &text), ("count.wgsl", &shader)]);
        std::fs::write(g.dir.path().join("zeros.bin"), [0u8; 64]).unwrap();
        g
    };
    let g = make(&[]);
    let mut r = Renderer::new(&ctx.device, &ctx.queue, common::compile(&g.path, None), (4, 4)).unwrap();
    frames(ctx, &mut r, 2);
    assert_eq!(counter(ctx, &r), counted(2, 4));
    let edited = make(&[("size: Fixed(4, 4)", "size: Fixed(8, 8)")]);
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&edited.path, None)).unwrap();
    frames(ctx, &mut r, 1);
    assert_eq!(counter(ctx, &r), counted(3, 4), "the persistent buffer was not kept");
    let resized = make(&[("size: Bytes(16)", "size: Bytes(32)")]);
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&resized.path, None)).unwrap();
    frames(ctx, &mut r, 1);
    assert_eq!(counter(ctx, &r), counted(1, 8));
}
