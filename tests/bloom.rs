//! The bloom pyramid of `graphs/postprocess.ron`: its mip sizes in `plan` and in dumps, and
//! energy kept through the chain, checked on float texels read back here (not through the
//! 8-bit readback), against the bright pass computed here from the HDR scene.

mod common;

use std::process::Command;

use tidegraph::gpu::GpuContext;

const SIZE: (u32, u32) = (256, 128);

#[test]
fn plan_shows_the_pyramid_and_dump_writes_each_mip_at_its_size() {
    let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .args(["plan", "--json", "--size", "256x128", "graphs/postprocess.ron"])
        .output()
        .unwrap();
    let plan: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let bloom = plan["textures"].as_array().unwrap().iter().find(|t| t["name"] == "bloom").unwrap();
    assert_eq!(bloom["mip_levels"], 4);
    // 64x32, 32x16, 16x8, 8x4 texels of 8 bytes.
    assert_eq!(bloom["bytes"], (2048 + 512 + 128 + 32) * 8);

    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .args(["render", "graphs/postprocess.ron", "--size", "256x128", "--out"])
        .arg(dir.path().join("frame.png"))
        .arg("--dump")
        .arg(dir.path())
        .output()
        .unwrap();
    if !o.status.success() && std::env::var(common::SKIP_ENV).as_deref() == Ok("1") {
        return;
    }
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (m, size) in [(0, (64, 32)), (1, (32, 16)), (2, (16, 8)), (3, (8, 4))] {
        let p = dir.path().join(format!("bloom.mip{m}.png"));
        assert_eq!(image::image_dimensions(&p).unwrap(), size, "{}", p.display());
    }
    for (m, size) in [(0, (64, 32)), (1, (32, 16)), (2, (16, 8))] {
        assert_eq!(image::image_dimensions(dir.path().join(format!("bloom_up.mip{m}.png"))).unwrap(), size);
    }
}

#[test]
fn each_step_of_the_pyramid_is_an_instance_of_its_template_in_level_order() {
    let c = common::compile(&common::repo().join("graphs/postprocess.ron"), None);
    let instances: Vec<(&str, &str)> = c.composition.instances.iter().map(|(i, t)| (i.as_str(), t.as_str())).collect();
    let want = [
        ("down0", "bloom_down"),
        ("down1", "bloom_down"),
        ("down2", "bloom_down"),
        ("down3", "bloom_down"),
        ("up2", "bloom_up"),
        ("up1", "bloom_up"),
        ("up0", "bloom_up"),
    ];
    assert_eq!(instances, want);
    // The schedule follows the levels: down the chain, then back up.
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    let at = |n: &str| order.iter().position(|&p| p == n).unwrap_or_else(|| panic!("{n} runs"));
    for pair in ["bright", "down0", "down1", "down2", "down3", "up2", "up1", "up0", "glow"].windows(2) {
        assert!(at(pair[0]) < at(pair[1]), "{order:?}");
    }
}

/// The texels of one mip level of an Rgba16Float texture, as floats.
fn texels(ctx: &GpuContext, texture: &wgpu::Texture, mip: u32) -> Vec<[f32; 4]> {
    let (w, h) = ((texture.width() >> mip).max(1), (texture.height() >> mip).max(1));
    let row = (w * 8).div_ceil(256) * 256;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: mip,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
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
        for x in 0..w {
            let at = (y * row + x * 8) as usize;
            out.push(std::array::from_fn(|c| {
                half::f16::from_le_bytes([data[at + 2 * c], data[at + 2 * c + 1]]).to_f32()
            }));
        }
    }
    out
}

fn mean(texels: &[[f32; 4]]) -> f64 {
    texels.iter().map(|t| f64::from(t[0] + t[1] + t[2])).sum::<f64>() / texels.len() as f64
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_pyramid_keeps_the_bright_light_once_per_level() {
    let ctx = gpu_or_skip!();
    let (r, _) = common::render(ctx, &common::repo().join("graphs/postprocess.ron"), None, SIZE, 3.0);
    let tex = |name: &str| r.texture(name).unwrap_or_else(|| panic!("{name}"));
    // bright.wgsl, computed here: the 2x2 mean of the HDR scene, kept above the luminance
    // threshold 0.55 in proportion (lum - 0.55) / lum.
    let hdr = texels(ctx, tex("hdr"), 0);
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let mut bright = Vec::new();
    for y in 0..h / 2 {
        for x in 0..w / 2 {
            let mut c = [0.0f32; 3];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let t = hdr[(2 * y + dy) * w + 2 * x + dx];
                for i in 0..3 {
                    c[i] += t[i] / 4.0;
                }
            }
            let lum = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
            let k = (lum - 0.55).max(0.0) / lum.max(1e-4);
            bright.push([c[0] * k, c[1] * k, c[2] * k, 1.0]);
        }
    }
    let expected = mean(&bright);
    assert!(expected > 0.001, "the scene has bright parts: {expected}");
    let got = mean(&texels(ctx, tex("bright"), 0));
    assert!((got - expected).abs() / expected < 0.01, "bright: {got}, computed {expected}");
    // Box filtering keeps the mean (every edge is even at this size): within f16 rounding.
    for m in 0..4 {
        let level = mean(&texels(ctx, tex("bloom"), m));
        assert!((level - expected).abs() / expected < 0.01, "bloom mip {m}: {level}, bright {expected}");
    }
    // Each step up adds one level's light: the glow holds it four times. The tent filter
    // clamps at the edges, which moves a little light: 3 % allowed.
    let glow = mean(&texels(ctx, tex("glow"), 0));
    assert!((glow / expected - 4.0).abs() < 4.0 * 0.03, "glow: {glow}, 4 x bright {}", 4.0 * expected);
}
