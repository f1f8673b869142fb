//! History textures and frames in a row: a running mean of noise matches the mean computed
//! here frame by frame and converges, a camera cut (history reset) starts it again; the
//! shipped TAA graph's frame 8 differs from frame 1, and after a cut equals a fresh first
//! frame; motion vectors are zero where nothing moved.

mod common;

use std::process::Command;

use tidegraph::gpu::{GpuContext, RenderOptions, Renderer};
use tidegraph::headless::render_frame;
use tidegraph::Frame;

/// accumulate.wgsl's hash, here.
fn hash(x: u32) -> u32 {
    let v = x.wrapping_mul(747796405).wrapping_add(2891336453);
    let w = ((v >> ((v >> 28) + 4)) ^ v).wrapping_mul(277803737);
    (w >> 22) ^ w
}

fn noise(p: u32, frame: u32, texels: u32) -> f32 {
    (hash(p.wrapping_add(frame.wrapping_mul(texels))) & 0xffffff) as f32 / 16777216.0
}

/// The texels of a single-channel 32-bit float texture.
fn floats(ctx: &GpuContext, texture: &wgpu::Texture, channels: usize) -> Vec<f32> {
    let (w, h) = (texture.width(), texture.height());
    let bpp = 4 * channels as u32;
    let row = (w * bpp).div_ceil(256) * 256;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(h) },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    ctx.queue.submit([encoder.finish()]);
    buffer.slice(..).map_async(wgpu::MapMode::Read, |_| {});
    ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let data = buffer.slice(..).get_mapped_range().unwrap();
    let mut out = Vec::new();
    for y in 0..h {
        let start = (y * row) as usize;
        out.extend(
            data[start..start + (w * bpp) as usize]
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        );
    }
    out
}

fn renderer(ctx: &GpuContext, graph: &str, size: (u32, u32)) -> Renderer {
    let c = common::compile(&common::repo().join(graph), None);
    Renderer::with_options(&ctx.device, &ctx.queue, c, size, RenderOptions { reuse: false, ..Default::default() })
        .unwrap()
}

fn std_dev(v: &[f32]) -> f32 {
    let m = v.iter().sum::<f32>() / v.len() as f32;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f32>() / v.len() as f32).sqrt()
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn accumulated_noise_follows_each_frame_converges_and_a_cut_restarts_it() {
    let ctx = gpu_or_skip!();
    let size = (16u32, 16u32);
    let texels = size.0 * size.1;
    let mut r = renderer(ctx, "tests/graphs/resources/accumulate.ron", size);
    // The mean computed here, frame by frame, the way the shader's formula reads.
    let mut expected = vec![0.0f32; texels as usize];
    let mut spread = Vec::new();
    for n in 0..16u32 {
        render_frame(ctx, &mut r, &Frame { time: n as f32 / 30.0, camera: None }).unwrap();
        for (p, e) in expected.iter_mut().enumerate() {
            let k = n as f32;
            *e = *e * (k / (k + 1.0)) + noise(p as u32, n, texels) / (k + 1.0);
        }
        let got = floats(ctx, r.texture("mean").unwrap(), 1);
        for (p, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert!((g - e).abs() < 1e-5, "frame {n}, texel {p}: {g}, expected {e}");
        }
        spread.push(std_dev(&got));
    }
    // Uniform noise has a spread of 1 / sqrt(12); the mean of 16 frames a quarter of it.
    assert!((spread[0] - 0.2887).abs() < 0.06, "{spread:?}");
    assert!(spread[15] < spread[0] / 3.0, "{spread:?}");
    // A camera cut: the next frame reads the clear value (0) as last frame's and counts from
    // 0, so the mean is that frame's noise alone.
    r.reset_history();
    render_frame(ctx, &mut r, &Frame { time: 1.0, camera: None }).unwrap();
    let got = floats(ctx, r.texture("mean").unwrap(), 1);
    for (p, g) in got.iter().enumerate() {
        let e = noise(p as u32, 16, texels);
        assert!((g - e).abs() < 1e-6, "after the cut, texel {p}: {g}, expected {e}");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn taa_frame_8_differs_from_frame_1_and_a_cut_equals_a_fresh_start() {
    let ctx = gpu_or_skip!();
    let size = (96, 54);
    let at = |i: u32| Frame { time: i as f32 / 30.0, camera: None };
    let mut r = renderer(ctx, "graphs/temporal.ron", size);
    let first = render_frame(ctx, &mut r, &at(0)).unwrap();
    // The first frame has no history: the motion vectors are all zero (the previous
    // matrices are this frame's).
    let motion = floats_f16(ctx, r.texture("motion").unwrap());
    assert!(motion.iter().all(|v| v.abs() < 1e-6), "first frame motion");
    let mut last = first.clone();
    for i in 1..8 {
        last = render_frame(ctx, &mut r, &at(i)).unwrap();
    }
    assert_ne!(first.as_raw(), last.as_raw());
    // The crate spins and the camera stands still: the floor in front does not move, the
    // crate does.
    let motion = floats_f16(ctx, r.texture("motion").unwrap());
    let m = |x: usize, y: usize| (motion[2 * (y * 96 + x)], motion[2 * (y * 96 + x) + 1]);
    let floor = m(48, 50);
    assert!(floor.0.abs() < 1e-5 && floor.1.abs() < 1e-5, "floor motion {floor:?}");
    let moving = (0..54).flat_map(|y| (0..96).map(move |x| (x, y))).filter(|&(x, y)| m(x, y).0.abs() > 1e-4).count();
    assert!(moving > 50, "only {moving} pixels move");
    // A cut: the next frame is the first of a new history, equal to a fresh renderer's
    // first frame at that time.
    r.reset_history();
    let cut = render_frame(ctx, &mut r, &at(8)).unwrap();
    let mut fresh = renderer(ctx, "graphs/temporal.ron", size);
    let start = render_frame(ctx, &mut fresh, &at(8)).unwrap();
    assert_eq!(cut.as_raw(), start.as_raw(), "a cut starts the history again");
    assert_ne!(cut.as_raw(), last.as_raw());
}

/// The texels of an Rg16Float texture, as floats, channel by channel.
fn floats_f16(ctx: &GpuContext, texture: &wgpu::Texture) -> Vec<f32> {
    floats(ctx, texture, 1)
        .into_iter()
        .flat_map(|v| {
            let b = v.to_le_bytes();
            [half::f16::from_le_bytes([b[0], b[1]]).to_f32(), half::f16::from_le_bytes([b[2], b[3]]).to_f32()]
        })
        .collect()
}

#[test]
fn plan_shows_history_and_counts_both_copies() {
    let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .args(["plan", "--json", "--size", "64x32", "graphs/temporal.ron"])
        .output()
        .unwrap();
    let plan: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let history = plan["textures"].as_array().unwrap().iter().find(|t| t["name"] == "history").unwrap();
    assert_eq!(history["history"], true);
    assert_eq!(history["bytes"], 2 * 64 * 32 * 8);
    // The pass writing the history is kept although nothing reads it this frame but the
    // output's pass.
    assert_eq!(plan["passes"], serde_json::json!(["motion", "scene", "resolve", "present"]));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn render_frames_1_and_8_give_different_pictures() {
    let _ = gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let render = |n: &str, out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .args(["render", "graphs/temporal.ron", "--size", "64x36", "--frames", n, "--every", "--out"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        image::open(dir.path().join(out)).unwrap().to_rgba8()
    };
    let one = render("1", "one.png");
    let eight = render("8", "eight.png");
    assert_ne!(one.as_raw(), eight.as_raw());
    // --every wrote frames 0 to 6 beside the last; frame 0 of eight is the one-frame picture.
    for i in 0..7 {
        assert!(dir.path().join(format!("eight.{i}.png")).exists(), "frame {i}");
    }
    assert_eq!(image::open(dir.path().join("eight.0.png")).unwrap().to_rgba8().as_raw(), one.as_raw());
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_compute_resolve_equals_the_render_resolve_frame_after_frame() {
    // taa.wgsl holds both entry points; the compute pipeline binds `resolved` (binding 6),
    // which the render pipeline neither uses nor is given.
    let ctx = gpu_or_skip!();
    let size = (96, 54);
    let compute = common::shipped_variant(
        "temporal.ron",
        &[
            (
                "        Render(\n            name: \"resolve\",\n            pipeline: \"taa\",\n            color: [(texture: \"history\")],",
                "        Compute(\n            name: \"resolve\",\n            pipeline: \"taa_compute\",\n            dispatch: Cover(texture: \"history\", workgroup: (8, 8)),",
            ),
            ("                Params(binding: 5),\n", "                Params(binding: 5),\n                Storage(binding: 6, texture: \"history\"),\n"),
            ("    pipelines: [\n", "    pipelines: [\n        Compute(name: \"taa_compute\", shader: \"../shaders/taa.wgsl\", uniforms: [Frame]),\n"),
        ],
    );
    let mut as_render = renderer(ctx, "graphs/temporal.ron", size);
    let c = common::compile(&compute.path, None);
    let mut as_compute =
        Renderer::with_options(&ctx.device, &ctx.queue, c, size, RenderOptions { reuse: false, ..Default::default() })
            .unwrap();
    let mut differs_from_first = false;
    let mut first = None;
    for i in 0..8 {
        let at = Frame { time: i as f32 / 30.0, camera: None };
        let a = render_frame(ctx, &mut as_render, &at).unwrap();
        let b = render_frame(ctx, &mut as_compute, &at).unwrap();
        assert_eq!(a.as_raw(), b.as_raw(), "frame {i}");
        let first = first.get_or_insert_with(|| a.clone());
        differs_from_first |= first.as_raw() != a.as_raw();
    }
    assert!(differs_from_first, "the frames never changed: the comparison shows nothing");
}
