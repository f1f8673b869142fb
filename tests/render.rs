//! Every shipped graph validates and renders on the real adapter; file order does not change
//! the schedule or the picture; the clip-distance fallback matches hardware clipping.

mod common;

use tidegraph::gpu::RenderOptions;

const GRAPHS: [&str; 3] = ["water.ron", "postprocess.ron", "mirror_floor.ron"];
const SIZE: (u32, u32) = (160, 90);

/// The graph's text with its pass entries in reverse order.
fn reverse_passes(text: &str) -> String {
    // The graph's own passes, not a template's (indented further).
    let start = text.find("\n    passes: [\n").expect("passes") + "\n    passes: [\n".len();
    let end = text[start..].find("\n    ],\n)").expect("end of passes") + start + 1;
    let mut entries: Vec<String> = Vec::new();
    let mut pending = String::new();
    for line in text[start..end].lines() {
        let is_start = line.starts_with("        Render(") || line.starts_with("        Compute(");
        if is_start && (pending.contains("Render(") || pending.contains("Compute(")) {
            entries.push(std::mem::take(&mut pending));
        }
        pending.push_str(line);
        pending.push('\n');
    }
    entries.push(pending);
    assert!(entries.len() >= 2, "expected several passes, got {}", entries.len());
    entries.reverse();
    format!("{}{}{}", &text[..start], entries.concat(), &text[end..])
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn every_shipped_graph_renders_a_picture() {
    let ctx = gpu_or_skip!();
    for g in GRAPHS {
        let path = common::repo().join("graphs").join(g);
        let (_, img) = common::render(ctx, &path, None, SIZE, 0.0);
        assert_eq!(img.dimensions(), SIZE);
        let colors = common::distinct_colors(&img);
        assert!(colors > 200, "{g}: only {colors} distinct colours");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn pass_order_in_the_file_changes_neither_schedule_nor_image() {
    let ctx = gpu_or_skip!();
    for g in GRAPHS {
        let original = common::shipped_variant(g, &[]);
        let text = std::fs::read_to_string(&original.path).unwrap();
        let reversed_text = reverse_passes(&text);
        assert_ne!(text, reversed_text);
        let reversed = common::temp_files(&[(g, &reversed_text)]);
        let a = common::compile(&original.path, None);
        let b = common::compile(&reversed.path, None);
        let names = |c: &tidegraph::Compiled| {
            c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name().to_owned()).collect::<Vec<_>>()
        };
        assert_eq!(names(&a), names(&b), "{g}");
        assert_ne!(a.graph.desc.passes[0].name(), b.graph.desc.passes[0].name(), "{g}: reversal did nothing");
        let (_, ia) = common::render_with(ctx, a, SIZE, 1.0, RenderOptions::default());
        let (_, ib) = common::render_with(ctx, b, SIZE, 1.0, RenderOptions::default());
        assert!(ia == ib, "{g}: the images differ");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn clip_distance_fallback_matches_hardware_clipping() {
    let ctx = gpu_or_skip!();
    if !ctx.device.features().contains(wgpu::Features::CLIP_DISTANCES) {
        eprintln!("adapter has no CLIP_DISTANCES: only the fallback exists here");
    }
    let path = common::repo().join("graphs/water.ron");
    let hw = common::render_with(ctx, common::compile(&path, None), SIZE, 0.0, RenderOptions::default());
    let sw = common::render_with(
        ctx,
        common::compile(&path, None),
        SIZE,
        0.0,
        RenderOptions { hardware_clip_distances: false, ..Default::default() },
    );
    assert!(!sw.0.uses_clip_distances());
    for name in ["refraction", "reflection", "frame"] {
        let a = common::texture(ctx, &hw.0, name);
        let b = common::texture(ctx, &sw.0, name);
        let close = a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).all(|i| p[i].abs_diff(q[i]) <= 8)).count();
        let share = close as f64 / f64::from(a.width() * a.height());
        assert!(share > 0.99, "{name}: only {:.2}% of pixels agree", share * 100.0);
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn embedding_renders_into_the_applications_own_view() {
    let ctx = gpu_or_skip!();
    let compiled = common::compile(&common::repo().join("graphs/mirror_floor.ron"), None);
    let mut renderer = tidegraph::Renderer::new(&ctx.device, &ctx.queue, compiled, SIZE).unwrap();
    let target = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("app target"),
        size: wgpu::Extent3d { width: SIZE.0, height: SIZE.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.render(&ctx.queue, &mut encoder, &tidegraph::Frame::default(), Some(&view));
    ctx.queue.submit([encoder.finish()]);
    let own = tidegraph::gpu::read_texture(&ctx.device, &ctx.queue, &target).unwrap();
    let headless = tidegraph::headless::render_frame(ctx, &mut renderer, &tidegraph::Frame::default()).unwrap();
    assert!(own == headless, "the app's view holds another picture than the graph's output");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn resize_follows_the_output() {
    let ctx = gpu_or_skip!();
    let compiled = common::compile(&common::repo().join("graphs/water.ron"), None);
    let mut renderer = tidegraph::Renderer::new(&ctx.device, &ctx.queue, compiled, SIZE).unwrap();
    renderer.resize(&ctx.device, (96, 64)).unwrap();
    let img = tidegraph::headless::render_frame(ctx, &mut renderer, &tidegraph::Frame::default()).unwrap();
    assert_eq!(img.dimensions(), (96, 64));
    assert_eq!(renderer.texture("reflection").unwrap().width(), 48, "half-size texture follows");
    assert!(renderer.resize(&ctx.device, (0, 64)).is_err(), "a zero size is refused, not a panic");
}
