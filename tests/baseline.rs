//! The hand-written baseline renders the same picture as the showcase graph, so that
//! `bench --against-baseline` compares like with like.

mod common;

#[path = "../benches/baseline/handwritten.rs"]
mod handwritten;

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_hand_written_frame_equals_the_graph_frame() {
    let ctx = gpu_or_skip!();
    let compiled = common::compile(&common::repo().join("graphs/water.ron"), None);
    let scene = compiled.scene.clone();
    for (size, time) in [((200, 120), 0.0), ((161, 97), 7.5)] {
        let (r, graph) = common::render_with(ctx, compiled.clone(), size, time, Default::default());
        let mut hand = handwritten::HandWritten::new(
            &ctx.device,
            &ctx.queue,
            &common::repo(),
            &scene,
            size,
            r.uses_clip_distances(),
        );
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        hand.render(&ctx.queue, &mut encoder, &scene, time);
        ctx.queue.submit([encoder.finish()]);
        let by_hand = tidegraph::gpu::read_texture(&ctx.device, &ctx.queue, hand.output()).unwrap();
        let differ = graph.pixels().zip(by_hand.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{size:?} at t = {time}: {differ} pixels differ");
    }
}
