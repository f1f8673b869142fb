//! graphs/gpu_culling.ron: frustum culling on the GPU into indirect draws equals, pixel for
//! pixel, the same scene drawn with one draw per object chosen on the CPU and with one
//! instanced draw per batch; the visible list read back holds exactly the objects inside the
//! camera's view, computed here from the scene file's numbers.

mod common;

use glam::{Mat4, Vec3, Vec4};
use tidegraph::gpu::RenderOptions;
use tidegraph::Settings;

const SIZE: (u32, u32) = (160, 90);

fn graph() -> std::path::PathBuf {
    common::repo().join("graphs/gpu_culling.ron")
}

fn render(ctx: &tidegraph::GpuContext, selection: &str, time: f32) -> (tidegraph::Renderer, tidegraph::gpu::Image) {
    let c = tidegraph::compile_with(&graph(), None, &Settings::none().set("selection", selection))
        .unwrap_or_else(|e| panic!("{e}"));
    common::render_with(ctx, c, SIZE, time, RenderOptions { reuse: false, ..Default::default() })
}

#[test]
fn every_configuration_validates_and_the_plan_lists_buffers() {
    tidegraph::check_all_configurations(graph()).unwrap_or_else(|e| panic!("{e}"));
    let c = common::compile(&graph(), None);
    let names: Vec<&str> = c.graph.desc.buffers.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["args", "visible", "cull_dispatch"]);
    // Every buffer is used by a scheduled pass, and the culling passes come before the draw.
    assert!(c.plan.buffer_lifetimes.iter().all(Option::is_some));
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    assert_eq!(order, ["cull_reset", "cull", "main"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn indirect_instanced_and_per_object_pictures_are_equal() {
    let ctx = gpu_or_skip!();
    // At 1.3 s the spinning block has turned: the objects buffer follows it.
    for time in [0.0, 1.3] {
        let (_, gpu) = render(ctx, "gpu", time);
        let (_, cpu) = render(ctx, "cpu", time);
        let (_, instanced) = render(ctx, "instanced", time);
        assert!(common::distinct_colors(&cpu) > 50, "the picture is flat");
        let differ = |a: &tidegraph::gpu::Image, b: &tidegraph::gpu::Image| {
            a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count()
        };
        assert_eq!(differ(&gpu, &cpu), 0, "indirect and per-object pictures differ at t={time}");
        assert_eq!(differ(&instanced, &cpu), 0, "instanced and per-object pictures differ at t={time}");
    }
    // The picture is the scene's: red blocks and blue balls are drawn.
    let (_, cpu) = render(ctx, "cpu", 0.0);
    let reddish = cpu.pixels().filter(|p| p[0] > p[1].saturating_add(60) && p[0] > p[2].saturating_add(60)).count();
    let bluish = cpu.pixels().filter(|p| p[2] > p[0].saturating_add(60) && p[2] > p[1].saturating_add(30)).count();
    assert!(reddish > 20 && bluish > 20, "red {reddish} and blue {bluish} pixels");
}

/// The camera of assets/scenes/crowd.ron, as wgpu's clip space sees it.
fn view_proj() -> Mat4 {
    let view = Mat4::look_at_rh(Vec3::new(0.0, 4.0, 8.0), Vec3::new(0.0, 0.3, 0.0), Vec3::Y);
    let proj = Mat4::perspective_rh(50f32.to_radians(), SIZE.0 as f32 / SIZE.1 as f32, 0.1, 40.0);
    proj * view
}

/// Whether a box lies wholly outside one side of the clip volume (then it is not drawn), or
/// its centre well inside (then it is).
fn classify(lo: Vec3, hi: Vec3) -> Option<bool> {
    let m = view_proj();
    let corners: Vec<Vec4> = (0..8)
        .map(|i| {
            let c = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            m * c.extend(1.0)
        })
        .collect();
    let outside = |f: &dyn Fn(&Vec4) -> bool| corners.iter().all(f);
    if outside(&|c| c.x < -c.w)
        || outside(&|c| c.x > c.w)
        || outside(&|c| c.y < -c.w)
        || outside(&|c| c.y > c.w)
        || outside(&|c| c.z < 0.0)
        || outside(&|c| c.z > c.w)
    {
        return Some(false);
    }
    let c = m * ((lo + hi) * 0.5).extend(1.0);
    let ndc = c.truncate() / c.w;
    (c.w > 0.0 && ndc.x.abs() < 0.9 && ndc.y.abs() < 0.9 && ndc.z > 0.0 && ndc.z < 1.0).then_some(true)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_visible_list_holds_exactly_the_objects_in_view() {
    let ctx = gpu_or_skip!();
    let (r, _) = render(ctx, "gpu", 0.0);
    let words = |name: &str| -> Vec<u32> {
        let bytes = r.read_buffer(&ctx.device, &ctx.queue, name).unwrap().unwrap_or_else(|| panic!("no buffer {name}"));
        bytemuck::cast_slice::<u8, u32>(&bytes).to_vec()
    };
    let (args, visible) = (words("args"), words("visible"));
    // Each batch's arguments: index count, instances, first index, base vertex, first instance.
    let mut drawn = Vec::new();
    for a in args.chunks(5) {
        let (count, first) = (a[1] as usize, a[4] as usize);
        drawn.extend_from_slice(&visible[first..first + count]);
    }
    drawn.sort_unstable();
    let scene = &r.compiled().scene;
    let index = |name: &str| scene.objects.iter().position(|o| o.name == name).unwrap() as u32;
    for name in ["behind", "aside"] {
        assert!(!drawn.contains(&index(name)), "`{name}` lies outside the view but is in the visible list");
    }
    let mut inside = Vec::new();
    for (o, obj) in scene.objects.iter().enumerate() {
        // Boxes from the scene's own numbers: the spinning block's turn does not matter at 0 s.
        match classify(obj.bounds.0, obj.bounds.1) {
            Some(true) => inside.push(o as u32),
            Some(false) => {}
            None => panic!("`{}` is neither clearly inside nor clearly outside; move it", obj.name),
        }
    }
    assert_eq!(drawn, inside, "the visible list differs from the objects inside the view");
    assert_eq!(inside.len(), scene.objects.len() - 2);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn batches_are_one_multi_draw_and_the_fallback_loop_draws_the_same() {
    let ctx = gpu_or_skip!();
    let c = || {
        tidegraph::compile_with(&graph(), None, &Settings::none().set("selection", "gpu"))
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let (multi, multi_img) =
        common::render_with(ctx, c(), SIZE, 1.3, RenderOptions { reuse: false, ..Default::default() });
    let options = RenderOptions { reuse: false, multi_draw: false, ..Default::default() };
    let (looped, looped_img) = common::render_with(ctx, c(), SIZE, 1.3, options);
    let (_, cpu) = render(ctx, "cpu", 1.3);
    assert!(multi_img == cpu, "the multi-draw picture differs from the per-object one");
    assert!(looped_img == cpu, "the fallback loop's picture differs from the per-object one");

    // The draw pipeline binds nothing per material, so every batch is in one call.
    let scene = &multi.compiled().scene;
    let batches = tidegraph::buffers::batches(scene, 0..scene.objects.len()).len();
    assert!(batches > 1, "the scene has one batch");
    assert_eq!(multi.indirect_draw_calls(), 1);
    assert_eq!(looped.indirect_draw_calls(), batches);

    // Each batch's arguments name its mesh in the pool: meshes laid end to end, in order.
    let bytes = multi.read_buffer(&ctx.device, &ctx.queue, "args").unwrap().unwrap();
    let args: &[u32] = bytemuck::cast_slice(&bytes);
    for (b, batch) in tidegraph::buffers::batches(scene, 0..scene.objects.len()).iter().enumerate() {
        let first_index: usize = scene.meshes[..batch.mesh].iter().map(|m| m.indices.len()).sum();
        let base_vertex: usize = scene.meshes[..batch.mesh].iter().map(|m| m.vertices.len()).sum();
        let a = &args[b * 5..b * 5 + 5];
        assert_eq!(
            (a[0] as usize, a[2] as usize, a[3] as usize),
            (scene.meshes[batch.mesh].indices.len(), first_index, base_vertex),
            "batch {b}"
        );
    }
}
