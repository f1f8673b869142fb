//! Texture shapes, views and sub-resources: what `plan` reports for each shape, and on the
//! adapter, passes that render into and sample single mips and layers, checked by pixels
//! against values computed here.

mod common;

use std::process::Command;

fn plan_json(graph: &str, size: &str) -> serde_json::Value {
    let o =
        Command::new(env!("CARGO_BIN_EXE_tidegraph")).args(["plan", "--json", "--size", size, graph]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn texture<'a>(plan: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    plan["textures"].as_array().unwrap().iter().find(|t| t["name"] == name).unwrap()
}

#[test]
fn plan_shows_every_shape_and_counts_every_mip_and_layer() {
    let plan = plan_json("tests/graphs/resources/shapes.ron", "64x64");
    // (name, dimension, layers, mips, bytes computed by hand)
    let expected: [(&str, &str, u64, u64, u64); 6] = [
        ("frame", "D2", 1, 1, 64 * 64 * 4),
        // 64x16 down to 1x1: 64x16, 32x8, 16x4, 8x2, 4x1, 2x1, 1x1 texels of 8 bytes.
        ("pyramid", "D2", 1, 7, (1024 + 256 + 64 + 16 + 4 + 2 + 1) * 8),
        ("cascades", "D2Array", 4, 1, 4 * 128 * 128 * 4),
        ("sky", "Cube", 6, 2, 6 * (32 * 32 + 16 * 16) * 4),
        ("probes", "CubeArray", 12, 1, 12 * 16 * 16 * 4),
        // 8x8x4, 4x4x2, 2x2x1, 1x1x1 texels of 1 byte.
        ("volume", "D3", 4, 4, 256 + 32 + 4 + 1),
    ];
    for (name, dim, layers, mips, bytes) in expected {
        let t = texture(&plan, name);
        assert_eq!(t["dimension"], dim, "{name}");
        assert_eq!(t["layers"], layers, "{name}");
        assert_eq!(t["mip_levels"], mips, "{name}");
        assert_eq!(t["history"], false, "{name}");
        assert_eq!(t["bytes"], bytes, "{name}");
    }
}

#[test]
fn shape_is_part_of_the_memory_reuse_key() {
    use tidegraph::desc::{Format, TextureShape};
    use tidegraph::plan::{plan_memory, CompatKey, FormatClass, Lifetime, MemoryNode};
    // Two textures of one size and format, alive at different passes: they share a slot
    // only if their shapes agree.
    let key = |mips| CompatKey {
        size: (16, 16),
        samples: 1,
        format: FormatClass::of(Format::Rgba8Unorm),
        shape: TextureShape { mips, ..Default::default() },
    };
    let node = |mips, at| MemoryNode {
        key: Some(key(mips)),
        bytes: 1024,
        lifetime: Some(Lifetime { first: at, last: at }),
        always: false,
    };
    assert_eq!(plan_memory(&[node(1, 0), node(1, 1)], true).slot_count(), 1);
    assert_eq!(plan_memory(&[node(1, 0), node(5, 1)], true).slot_count(), 2);
}

fn render(graph: &str, size: (u32, u32)) -> tidegraph::gpu::Image {
    let ctx = common::gpu().unwrap();
    common::render(ctx, &common::repo().join("tests/graphs/resources").join(graph), None, size, 0.0).1
}

fn unorm(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn close(a: [u8; 4], b: [u8; 4], tolerance: u8) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= tolerance)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_pass_reads_mip_k_and_writes_mip_k_plus_1_of_one_texture_in_order() {
    let _ = gpu_or_skip!();
    let img = render("mips.ron", (4, 4));
    // mip 0 as fill.wgsl draws it at texel centres, stored as 8-bit; each level below the
    // mean of 2x2 texels, stored as 8-bit again.
    let mut level: Vec<[f32; 3]> = (0..256)
        .map(|i| {
            let (x, y) = (i % 16, i / 16);
            let q = |v: f32| f32::from(unorm(v)) / 255.0;
            [q((x as f32 + 0.5) / 16.0), q((y as f32 + 0.5) / 16.0), ((x + y) % 2) as f32]
        })
        .collect();
    let mut edge = 16;
    for _ in 0..2 {
        edge /= 2;
        level = (0..edge * edge)
            .map(|i| {
                let (x, y) = (i % edge, i / edge);
                let at = |dx: usize, dy: usize| level[(2 * y + dy) * edge * 2 + 2 * x + dx];
                std::array::from_fn(|c| {
                    let mean = (at(0, 0)[c] + at(1, 0)[c] + at(0, 1)[c] + at(1, 1)[c]) / 4.0;
                    f32::from(unorm(mean)) / 255.0
                })
            })
            .collect();
    }
    for y in 0..4 {
        for x in 0..4 {
            let e = level[y * 4 + x];
            let want = [unorm(e[0]), unorm(e[1]), unorm(e[2]), 255];
            let got = img.get_pixel(x as u32, y as u32).0;
            // One step for rounding at each of two levels.
            assert!(close(got, want, 2), "mip 2 texel ({x}, {y}): {got:?}, expected {want:?}");
        }
    }
    // The checkerboard averages to one half at every level below 0: blue is the mean.
    assert!(img.pixels().all(|p| p.0[2].abs_diff(128) <= 1));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn passes_draw_single_layers_and_a_pass_samples_the_whole_array() {
    let _ = gpu_or_skip!();
    let img = render("layers.ron", (12, 4));
    let colors = [[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255]];
    for y in 0..4 {
        for x in 0..12 {
            assert_eq!(img.get_pixel(x, y).0, colors[(x / 4) as usize], "pixel ({x}, {y}) shows layer {}", x / 4);
        }
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn cube_faces_are_layers_in_the_order_the_axes_sample_them() {
    let _ = gpu_or_skip!();
    let img = render("cube.ron", (6, 1));
    // cube.ron's face colours, in face order +x, -x, +y, -y, +z, -z.
    let colors = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 0, 255],
        [0, 255, 255, 255],
        [255, 0, 255, 255],
    ];
    for (x, want) in colors.iter().enumerate() {
        assert_eq!(&img.get_pixel(x as u32, 0).0, want, "axis {x}");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_volume_written_as_storage_reads_back_through_a_3d_view() {
    let _ = gpu_or_skip!();
    let img = render("volume.ron", (4, 4));
    for y in 0..4u32 {
        for x in 0..4u32 {
            let want = [unorm(x as f32 / 3.0), unorm(y as f32 / 3.0), unorm(2.0 / 3.0), 255];
            assert!(close(img.get_pixel(x, y).0, want, 1), "texel ({x}, {y}, 2): {:?}", img.get_pixel(x, y).0);
        }
    }
}

#[test]
fn views_order_passes_by_the_parts_they_use() {
    let c = common::compile(&common::repo().join("tests/graphs/resources/mips.ron"), None);
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    assert_eq!(order, ["d_base", "c_down1", "b_down2", "a_show"]);
}

/// sRGB encoding of a linear value, as readback shows float formats.
fn srgb(v: f32) -> u8 {
    let s = if v <= 0.003_130_8 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    unorm(s)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn integer_packed_and_depth_stencil_formats_render_sample_and_read_back() {
    let ctx = gpu_or_skip!();
    let (r, img) = common::render(ctx, &common::repo().join("tests/graphs/resources/formats.ron"), None, (4, 4), 0.0);
    for y in 0..4u32 {
        for x in 0..4u32 {
            let v = x + 4 * y;
            let f = v as f32 / 15.0;
            // int_show.wgsl: red and green v / 15 from the integer textures, blue v / 15 from
            // R32Float (through a Nearest sampler) and Rgb10a2Unorm, alpha the depth 0.25.
            let got = img.get_pixel(x, y).0;
            let want = [unorm(f), unorm(f), unorm(f), unorm(0.25)];
            assert!(close(got, want, 1), "pixel ({x}, {y}): {got:?}, expected {want:?}");
            // Readback stretches integer channels over the values present: 0 to 15 (or 30,
            // 45, or -8 to 7) become 0 to 255, so v shows as 17 v in every channel drawn.
            let grey = (17 * v) as u8;
            for (name, want) in [
                ("counts", [grey, grey, grey, 255]),
                ("pairs", [grey, grey, 0, 255]),
                ("quads", [grey, grey, grey, 255]),
                ("shorts", [grey, grey, grey, 255]),
                ("signed", [grey, grey, grey, 255]),
                ("heights", [srgb(f), srgb(f), srgb(f), 255]),
            ] {
                let got = common::texture(ctx, &r, name).get_pixel(x, y).0;
                assert_eq!(got, want, "{name} texel ({x}, {y})");
            }
            // 10 bits per colour channel, 2 for alpha (3 steps of 85).
            let packed = common::texture(ctx, &r, "packed").get_pixel(x, y).0;
            let two = ((f * 3.0).round() * 85.0) as u8;
            assert!(close(packed, [grey, grey, grey, two], 1), "packed texel ({x}, {y}): {packed:?}");
        }
    }
    let depth = tidegraph::gpu::read_depth(&ctx.device, &ctx.queue, r.texture("depth").unwrap()).unwrap();
    assert!(depth.iter().all(|d| (d - 0.25).abs() < 1e-4), "{depth:?}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn dumps_write_one_png_per_mip_and_layer_at_their_sizes() {
    let ctx = gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let dump = |graph: &str, size| {
        let (r, img) = common::render(ctx, &common::repo().join("tests/graphs/resources").join(graph), None, size, 0.0);
        let out = dir.path().join(graph);
        tidegraph::headless::dump_textures(ctx, &r, &out).unwrap();
        (out, img)
    };
    let open = |p: std::path::PathBuf| image::open(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())).to_rgba8();
    let (out, frame) = dump("mips.ron", (4, 4));
    for (m, edge) in [(0, 16), (1, 8), (2, 4)] {
        let img = open(out.join(format!("pyramid.mip{m}.png")));
        assert_eq!(img.dimensions(), (edge, edge), "mip {m}");
    }
    // The output copies mip 2 texel for texel.
    assert_eq!(open(out.join("pyramid.mip2.png")).into_raw(), frame.into_raw());
    assert!(!out.join("pyramid.png").exists());
    let (out, _) = dump("cube.ron", (6, 1));
    let faces = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 0, 255],
        [0, 255, 255, 255],
        [255, 0, 255, 255],
    ];
    for (l, want) in faces.iter().enumerate() {
        let img = open(out.join(format!("sky.layer{l}.png")));
        assert!(img.pixels().all(|p| &p.0 == want), "face {l}");
    }
    let (out, _) = dump("volume.ron", (4, 4));
    for z in 0..4u32 {
        let img = open(out.join(format!("vol.layer{z}.png")));
        assert_eq!(img.get_pixel(3, 0).0, [255, 0, unorm(z as f32 / 3.0), 255], "slice {z}");
    }
}
