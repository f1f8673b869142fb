//! Built-in mip generation: every level of every layer read back and compared with a box
//! filter computed here, from the level above as read back and from level 0 down; ordered
//! between the writer of level 0 and the readers of the levels; and glTF textures with full
//! chains, so that a minified textured quad no longer aliases.

mod common;

use tidegraph::gpu::{read_texture_at, Level};

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(v: f32) -> f32 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// A level as linear values per channel (alpha is never sRGB).
type Level4 = (u32, u32, Vec<[f32; 4]>);

fn decode(img: &image::RgbaImage, srgb: bool) -> Level4 {
    let v = img
        .pixels()
        .map(|p| {
            std::array::from_fn(|c| {
                let x = f32::from(p.0[c]) / 255.0;
                if srgb && c < 3 {
                    srgb_to_linear(x)
                } else {
                    x
                }
            })
        })
        .collect();
    (img.width(), img.height(), v)
}

/// The next level: each texel the mean of the 2x2 above it, the last row and column
/// repeated where a size is odd, stored back as 8 bits.
fn box_filter((w, h, v): &Level4, srgb: bool) -> Level4 {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let at = |x: u32, y: u32| v[(y.min(h - 1) * w + x.min(w - 1)) as usize];
    let mut out = Vec::new();
    for y in 0..nh {
        for x in 0..nw {
            let (a, b, c, d) = (at(2 * x, 2 * y), at(2 * x + 1, 2 * y), at(2 * x, 2 * y + 1), at(2 * x + 1, 2 * y + 1));
            out.push(std::array::from_fn(|i| {
                let mean = (a[i] + b[i] + c[i] + d[i]) / 4.0;
                // Quantized as the texture stores it.
                if srgb && i < 3 {
                    srgb_to_linear((linear_to_srgb(mean) * 255.0).round() / 255.0)
                } else {
                    (mean * 255.0).round() / 255.0
                }
            }));
        }
    }
    (nw, nh, out)
}

/// The largest difference between two levels, in 8-bit steps of their stored values.
fn steps(a: &Level4, b: &Level4, srgb: bool) -> f32 {
    assert_eq!((a.0, a.1), (b.0, b.1), "level sizes");
    let enc = |v: f32, c: usize| if srgb && c < 3 { linear_to_srgb(v) } else { v } * 255.0;
    a.2.iter().zip(&b.2).flat_map(|(p, q)| (0..4).map(move |c| (enc(p[c], c) - enc(q[c], c)).abs())).fold(0.0, f32::max)
}

#[test]
fn the_pass_is_planned_between_level_0_and_its_readers() {
    let c = common::compile(&common::repo().join("tests/graphs/resources/generate_mips.ron"), None);
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    let at = |n: &str| order.iter().position(|&p| p == n).unwrap();
    assert!(at("c_odd") < at("b_odd_mips") && at("b_odd_mips") < at("a_show"), "{order:?}");
    assert!(at("c_layer0") < at("b_layered_mips") && at("c_layer1") < at("b_layered_mips"), "{order:?}");
    assert!(at("b_layered_mips") < at("a_show"), "{order:?}");
}

/// A texture, whether it is sRGB, its layers, and its level sizes computed by hand.
type Case = (&'static str, bool, u32, &'static [(u32, u32)]);

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn every_level_of_every_layer_is_the_box_filter_of_the_level_above() {
    let ctx = gpu_or_skip!();
    let (r, _) =
        common::render(ctx, &common::repo().join("tests/graphs/resources/generate_mips.ron"), None, (1, 1), 0.0);
    let cases: [Case; 2] =
        [("odd", false, 1, &[(13, 7), (6, 3), (3, 1), (1, 1)]), ("layered", true, 2, &[(8, 8), (4, 4), (2, 2)])];
    for (name, srgb, layers, sizes) in cases {
        let texture = r.texture(name).unwrap_or_else(|| panic!("`{name}` is readable"));
        assert_eq!(texture.mip_level_count() as usize, sizes.len(), "{name}");
        for layer in 0..layers {
            let read = |mip: u32| {
                let img = read_texture_at(&ctx.device, &ctx.queue, texture, Level { mip, layer }).unwrap();
                decode(&img, srgb)
            };
            let mut chain = read(0);
            assert!(chain.2.iter().any(|p| p != &chain.2[0]), "{name} layer {layer}: level 0 is not drawn");
            for (mip, &size) in sizes.iter().enumerate().skip(1) {
                let (above, got) = (read(mip as u32 - 1), read(mip as u32));
                assert_eq!((got.0, got.1), size, "{name} mip {mip} size");
                // From the level above, as stored: rounding alone differs.
                let d = steps(&box_filter(&above, srgb), &got, srgb);
                assert!(d <= 1.001, "{name} layer {layer} mip {mip}: {d} steps from the box filter of the level above");
                // From level 0 down, one step of rounding per level at most.
                chain = box_filter(&chain, srgb);
                let d = steps(&chain, &got, srgb);
                assert!(
                    d <= mip as f32 + 0.001,
                    "{name} layer {layer} mip {mip}: {d} steps from level 0's box filter chain"
                );
            }
        }
    }
}

/// A 2x2 quad facing up, textured with a 256x256 checkerboard of single texels, seen from
/// above at 32x32 pixels (about 11 texels to a pixel), its sampler's `minFilter` given.
fn checker_quad(min_filter: u32) -> common::TempGraph {
    let graph = r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(32, 32)), (name: "depth", format: Depth32Float, size: Fixed(32, 32))],
    pipelines: [Render(name: "unlit", shader: "unlit.wgsl", cull: None, depth: (format: Depth32Float),
        vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: Uv0, location: 3)]),
        targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object],
        material: [Texture(binding: 2, slot: "base_color"), TextureSampler(binding: 3, slot: "base_color")])],
    passes: [Render(name: "draw", pipeline: "unlit", color: [(texture: "frame", load: Clear(1.0, 0.0, 0.0, 1.0))], depth: (texture: "depth"), draw: Objects())],
)"#;
    let scene = r#"Scene(
    models: [(name: "quad", file: "quad.gltf")],
    cameras: [(name: "top", eye: (0.0, 4.0, 0.0), target: (0.0, 0.0, 0.0), up: (0.0, 0.0, -1.0), fov_y: 40.0)],
)"#;
    let gltf = format!(
        r#"{{"asset": {{"version": "2.0"}},
  "buffers": [{{"uri": "quad.bin", "byteLength": 140}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 96, "byteLength": 32}}, {{"buffer": 0, "byteOffset": 128, "byteLength": 12}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"}},
    {{"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}}],
  "images": [{{"uri": "checker.png"}}],
  "samplers": [{{"magFilter": 9729, "minFilter": {min_filter}}}],
  "textures": [{{"source": 0, "sampler": 0}}],
  "materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}, "doubleSided": true}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}, "indices": 3, "material": 0}}]}}],
  "nodes": [{{"mesh": 0}}],
  "scenes": [{{"nodes": [0]}}]}}"#
    );
    let g = common::temp_files(&[
        ("graph.ron", graph),
        ("scene.ron", scene),
        ("unlit.wgsl", common::UNLIT_WGSL),
        ("quad.gltf", &gltf),
    ]);
    let mut bin = Vec::new();
    let floats: [&[f32]; 3] = [
        &[-1.0, 0.0, -1.0, 1.0, 0.0, -1.0, 1.0, 0.0, 1.0, -1.0, 0.0, 1.0],
        &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0],
        &[0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0],
    ];
    for f in floats.iter().flat_map(|s| s.iter()) {
        bin.extend_from_slice(&f.to_le_bytes());
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    std::fs::write(g.dir.path().join("quad.bin"), bin).unwrap();
    let checker = image::RgbaImage::from_fn(256, 256, |x, y| {
        image::Rgba(if (x + y) % 2 == 0 { [255; 4] } else { [0, 0, 0, 255] })
    });
    checker.save(g.dir.path().join("checker.png")).unwrap();
    g
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_minified_gltf_texture_is_sampled_from_its_mips_and_no_longer_aliases() {
    let ctx = gpu_or_skip!();
    // The quad covers about pixels 5 to 27; the middle lies well inside it.
    let middle = |img: &image::RgbaImage| -> Vec<u8> {
        (10..22).flat_map(|y| (10..22).map(move |x| (x, y))).map(|(x, y)| img.get_pixel(x, y).0[1]).collect()
    };
    // LINEAR_MIPMAP_LINEAR: the checkerboard's mean, linear 0.5 (the texture is sRGB).
    let g = checker_quad(9987);
    let (_, img) = common::render(ctx, &g.path, None, (32, 32), 0.0);
    for v in middle(&img) {
        assert!(v.abs_diff(128) <= 6, "a mipmapped pixel is {v}, not the checkerboard's mean 128");
    }
    // LINEAR, no mipmaps, as the file asks: level 0 alone, which aliases into black and white.
    let g = checker_quad(9729);
    let (_, img) = common::render(ctx, &g.path, None, (32, 32), 0.0);
    let m = middle(&img);
    let (lo, hi) = (m.iter().min().unwrap(), m.iter().max().unwrap());
    assert!(hi - lo > 100, "level 0 alone should alias; the pixels span {lo} to {hi}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_image_texture_with_mips_gets_its_levels_from_its_file() {
    let ctx = gpu_or_skip!();
    let graph = r#"Graph(
    output: "frame",
    textures: [
        (name: "frame", format: Rgba8Unorm, size: Fixed(32, 32)),
        (name: "crate", format: Rgba8Unorm, kind: Image("{repo}/assets/textures/crate.png"), mips: Full),
    ],
    pipelines: [Render(name: "show", shader: "{repo}/tests/shaders/resources/show.wgsl", vertex_layout: None, cull: None, targets: [(format: Rgba8Unorm)])],
    passes: [Render(name: "show", pipeline: "show", color: [(texture: "frame")], inputs: [Texture(binding: 1, texture: "crate", view: (mip: 3))])],
)"#;
    let g = common::temp_files(&[("graph.ron", graph)]);
    let (_, img) = common::render(ctx, &g.path, None, (32, 32), 0.0);
    let file = image::open(common::repo().join("assets/textures/crate.png")).unwrap().to_rgba8();
    let mut chain = decode(&file, false);
    for _ in 0..3 {
        chain = box_filter(&chain, false);
    }
    let d = steps(&chain, &decode(&img, false), false);
    assert!(d <= 3.001, "mip 3 of the image is {d} steps from the box filter of its file");
}
