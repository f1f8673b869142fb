//! Once a graph is built, a frame creates no GPU objects, for every shipped graph. wgpu's
//! live-object counters drop when an object is destroyed, so an object made and dropped
//! within a frame would not show there; wgpu's API trace records every creation, so frames
//! are also read from the trace: no `Create*` action at all, one submission per frame, and
//! the same uploads every frame: one (the uniform arena's moving part) where nothing in the
//! scene moves, more where objects spin or lights are animated (each moving one's record in
//! each scene buffer a pass binds).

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
    for (g, _) in GRAPHS {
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
            for i in 1..6 {
                frame(i);
            }
            assert_eq!(objects(&ctx.device), before, "{g} (timing {timing}): frames created GPU objects (buffers, textures, views, bind groups, layouts, pipelines, samplers, modules, query sets)");
        }
    }
}

/// Every shipped graph, and whether anything in its scene moves (read from the scene files:
/// `spin` or `animations`).
const GRAPHS: [(&str, bool); 9] = [
    ("water.ron", false),
    ("postprocess.ron", false),
    ("mirror_floor.ron", false),
    ("pbr.ron", false),
    ("ponds.ron", false),
    ("shadows.ron", false),
    ("temporal.ron", true),
    ("harbour.ron", true),
    ("gpu_culling.ron", true),
];

/// Every action wgpu's trace records for a device, by name (`CreateBindGroup`).
fn trace_actions(dir: &std::path::Path) -> Vec<String> {
    common::trace_actions(dir).into_iter().map(|(action, _)| action).collect()
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn frames_create_nothing_in_the_api_trace() {
    let shared = gpu_or_skip!();
    for (g, moving) in GRAPHS {
        for timing in [false, true] {
            let dir = tempfile::tempdir().unwrap();
            let (device, queue) = common::traced_device(shared, dir.path());
            let compiled = common::compile(&common::repo().join("graphs").join(g), None);
            let mut r = Renderer::with_options(&device, &queue, compiled, (96, 54), RenderOptions::default()).unwrap();
            if timing {
                r.enable_gpu_timing(&device, &queue);
            }
            let mut frame = |i: u32| {
                let mut encoder = device.create_command_encoder(&Default::default());
                r.render(&queue, &mut encoder, &Frame { time: i as f32 * 0.1, camera: None }, None);
                queue.submit([encoder.finish()]);
                if timing {
                    r.timings(&device);
                } else {
                    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
                }
            };
            frame(0);
            let before = trace_actions(dir.path());
            assert!(
                before.iter().any(|a| a == "CreateRenderPipeline" || a == "CreateGeneralRenderPipeline"),
                "{g}: the trace does not record creations: {before:?}"
            );
            let frames = 4;
            let mut per_frame = Vec::new();
            let mut seen = before.len();
            for i in 1..=frames {
                frame(i);
                let all = trace_actions(dir.path());
                per_frame.push(all[seen..].iter().filter(|a| *a == "WriteBuffer").count());
                seen = all.len();
            }
            let during = trace_actions(dir.path()).split_off(before.len());
            let created: Vec<&String> = during.iter().filter(|a| a.starts_with("Create")).collect();
            assert!(created.is_empty(), "{g} (timing {timing}): frames created {created:?}");
            let count = |name: &str| during.iter().filter(|a| *a == name).count();
            assert!(per_frame.iter().all(|&n| n == per_frame[0]), "{g} (timing {timing}): uploads vary: {per_frame:?}");
            if moving {
                assert!(per_frame[0] >= 1, "{g} (timing {timing}): {per_frame:?}");
            } else {
                assert_eq!(per_frame[0], 1, "{g} (timing {timing}): a still scene uploads once per frame: {during:?}");
            }
            assert_eq!(count("Submit"), frames as usize, "{g} (timing {timing}): {during:?}");
        }
    }
}
