//! Once a graph is built, a frame creates no GPU objects: counted with wgpu's internal
//! counters over many frames of every shipped graph, with timing on and off.

mod common;

use tidegraph::gpu::RenderOptions;
use tidegraph::{Frame, Renderer};

fn objects(device: &wgpu::Device) -> [isize; 10] {
    let c = device.get_internal_counters().hal;
    [
        c.buffers.read(),
        c.textures.read(),
        c.texture_views.read(),
        c.bind_groups.read(),
        c.bind_group_layouts.read(),
        c.render_pipelines.read(),
        c.compute_pipelines.read(),
        c.samplers.read(),
        c.shader_modules.read(),
        c.query_sets.read(),
    ]
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn frames_allocate_no_gpu_objects() {
    let ctx = gpu_or_skip!();
    let counted = objects(&ctx.device);
    assert!(counted.iter().any(|&n| n > 0), "wgpu's counters are not enabled: {counted:?}");
    for g in ["water.ron", "postprocess.ron", "mirror_floor.ron"] {
        for timing in [false, true] {
            let compiled = common::compile(&common::repo().join("graphs").join(g), None);
            let mut r =
                Renderer::with_options(&ctx.device, &ctx.queue, compiled, (96, 54), RenderOptions::default()).unwrap();
            if timing {
                r.enable_gpu_timing(&ctx.device, &ctx.queue);
            }
            let mut frame = |i: u32| {
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                r.render(&ctx.queue, &mut encoder, &Frame { time: i as f32 * 0.1, camera: None }, None);
                ctx.queue.submit([encoder.finish()]);
                if timing {
                    r.timings(&ctx.device);
                } else {
                    ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
                }
            };
            frame(0);
            let before = objects(&ctx.device);
            for i in 1..20 {
                frame(i);
            }
            assert_eq!(objects(&ctx.device), before, "{g} (timing {timing}): frames created GPU objects (buffers, textures, views, bind groups, layouts, pipelines, samplers, modules, query sets)");
        }
    }
}
