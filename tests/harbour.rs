//! The harbour showcase (`graphs/harbour.ron`): it validates in every configuration, its plan
//! has what a whole frame needs (glTF models, a history texture, a mip pyramid), each stage
//! does what it is for (checked from depth and colour read back, against positions computed
//! here from the scene file's numbers), every configuration renders, the frame does not depend
//! on where passes stand in the file, and a dump writes a contact sheet of every texture.

mod common;

use glam::{Mat4, Vec3, Vec4};
use tidegraph::gpu::{read_depth, RenderOptions};
use tidegraph::{Frame, Settings};

const GRAPH: &str = "graphs/harbour.ron";
const SIZE: (u32, u32) = (256, 144);

// The scene file's camera.
const EYE: Vec3 = Vec3::new(7.0, 3.4, 11.5);
const TARGET: Vec3 = Vec3::new(-1.0, 0.5, -3.0);
const FOV_Y: f32 = 50.0;
const NEAR: f32 = 0.1;
const FAR: f32 = 80.0;
// Its planes: the water and the quay's wet top.
const WATER_Y: f32 = 0.0;
const QUAY_Y: f32 = 0.8;
// The refraction's clip bias above the water.
const BIAS: f32 = 0.08;

fn graph() -> std::path::PathBuf {
    common::repo().join(GRAPH)
}

/// The first frame's view-projection. The camera jitters (`jitter: 8`): the first frame by
/// the Halton (2, 3) point 1 less one half, (0, -1/6) output pixels, y down.
fn view_proj(size: (u32, u32)) -> Mat4 {
    let jitter = Mat4::from_translation(Vec3::new(0.0, (1.0 / 6.0) * 2.0 / SIZE.1 as f32, 0.0));
    jitter
        * Mat4::perspective_rh(FOV_Y.to_radians(), size.0 as f32 / size.1 as f32, NEAR, FAR)
        * Mat4::look_at_rh(EYE, TARGET, Vec3::Y)
}

/// Pixel position of a world point.
fn project(p: Vec3, size: (u32, u32)) -> (f32, f32) {
    let c = view_proj(size) * p.extend(1.0);
    let n = c.truncate() / c.w;
    ((n.x * 0.5 + 0.5) * size.0 as f32, (0.5 - n.y * 0.5) * size.1 as f32)
}

/// World positions of every covered texel of a depth texture seen from the camera.
fn positions(depth: &[f32], size: (u32, u32)) -> Vec<Vec3> {
    let inv = view_proj(size).inverse();
    let mut out = Vec::new();
    for (i, &d) in depth.iter().enumerate() {
        if d >= 1.0 {
            continue;
        }
        let (x, y) = ((i as u32 % size.0) as f32 + 0.5, (i as u32 / size.0) as f32 + 0.5);
        let ndc = Vec4::new(x / size.0 as f32 * 2.0 - 1.0, 1.0 - y / size.1 as f32 * 2.0, d, 1.0);
        let w = inv * ndc;
        out.push(w.truncate() / w.w);
    }
    out
}

fn depth_positions(r: &tidegraph::Renderer, name: &str) -> (Vec<Vec3>, (u32, u32)) {
    let ctx = common::gpu().unwrap();
    let t = r.texture(name).unwrap_or_else(|| panic!("no texture {name}"));
    let size = (t.width(), t.height());
    (positions(&read_depth(&ctx.device, &ctx.queue, t).unwrap(), size), size)
}

#[test]
fn every_configuration_validates() {
    let report = tidegraph::check_all_configurations(graph()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.checked, 32, "five boolean options, every combination");
}

#[test]
fn the_plan_has_gltf_models_a_history_texture_and_a_mip_pyramid() {
    let c = common::compile(&graph(), None);
    let models = c.scene.objects.iter().filter(|o| o.name.contains('/')).count();
    assert!(models >= 20, "only {models} objects from glTF models");
    let running: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    for pass in ["refraction", "reflection", "quay_reflection", "scene", "water", "quay_floor", "motion", "resolve"] {
        assert!(running.contains(&pass), "{pass} does not run: {running:?}");
    }
    for pass in ["bright", "down3", "up0", "composite"] {
        assert!(running.contains(&pass), "{pass} does not run");
    }
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .args(["plan", "--json", "--size", "256x144", GRAPH])
        .current_dir(common::repo())
        .output()
        .unwrap();
    let plan: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let textures = plan["textures"].as_array().unwrap();
    assert!(textures.iter().any(|t| t["history"] == true), "no history texture in {textures:?}");
    let bloom = textures.iter().find(|t| t["name"] == "bloom").unwrap();
    assert_eq!(bloom["mip_levels"], 4);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_refraction_holds_only_what_lies_below_the_water() {
    gpu_or_skip!();
    let (r, _) = common::render(common::gpu().unwrap(), &graph(), None, SIZE, 3.0);
    let (p, _) = depth_positions(&r, "refraction_depth");
    assert!(p.len() > (SIZE.0 * SIZE.1 / 3) as usize, "the refraction covers only {} texels", p.len());
    let top = p.iter().map(|p| p.y).fold(f32::MIN, f32::max);
    assert!(top <= WATER_Y + BIAS + 0.03, "the refraction reaches y = {top}");
    // Something stands right up to the clip: the piles and hulls cross the waterline.
    assert!(top > WATER_Y, "nothing reaches the waterline in the refraction (top {top})");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn both_reflections_mirror_what_stands_above_their_planes() {
    let ctx = gpu_or_skip!();
    let (r, _) = common::render(ctx, &graph(), None, SIZE, 3.0);
    for (name, plane) in [("reflection_depth", WATER_Y), ("quay_reflection_depth", QUAY_Y)] {
        let (p, size) = depth_positions(&r, name);
        assert!(p.len() > 150, "{name}: only {} texels covered", p.len());
        // Drawn mirrored: what was above the plane now lies below it, and the rest is clipped
        // (to within the depth of a texel seen at a grazing angle).
        let top = p.iter().map(|p| p.y).fold(f32::MIN, f32::max);
        assert!(top <= plane + 0.05, "{name}: mirrored geometry reaches y = {top}, above the plane at {plane}");
        assert_eq!(size, (SIZE.0 / 2, SIZE.1 / 2), "{name}: half size");
    }
    let (_, size) = depth_positions(&r, "reflection_depth");
    // The red boat, mirrored: its red paint in the reflection around where its image
    // projects, and nowhere else.
    let img = common::texture(ctx, &r, "reflection");
    let red: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| p[0] > 90 && p[0] > p[1].saturating_add(40) && p[0] > p[2].saturating_add(40) && p[1] < 110)
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(red.len() >= 4, "no red boat in the reflection");
    let (rx, ry) = common::centroid(&red);
    let (ex, ey) = project(Vec3::new(-0.5, -0.2, -1.6), size);
    assert!(
        (rx - ex).abs() < size.0 as f32 * 0.08 && (ry - ey).abs() < size.1 as f32 * 0.1,
        "red at ({rx}, {ry}), the mirrored boat at ({ex}, {ey})"
    );
}

/// The mean distance from the eye of what the reflection covers, and how much it covers.
fn reflected_distance(r: &tidegraph::Renderer) -> (usize, f32) {
    let (p, _) = depth_positions(r, "reflection_depth");
    (p.len(), p.iter().map(|q| (*q - EYE).length()).sum::<f32>() / p.len().max(1) as f32)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_reflections_flip_the_winding() {
    // Mirrored matrices turn every triangle's winding. With the flip the faces turned toward
    // the eye are drawn; without it the PBR shader takes them for back faces and leaves out
    // every single-sided one, so what is left of the models is their far sides (inside out),
    // and of open surfaces (the sea floor's shore) their undersides.
    let ctx = gpu_or_skip!();
    let flipped = common::shipped_variant("harbour.ron", &[]);
    let unflipped = common::shipped_variant("harbour.ron", &[("overrides: (front_face: Cw),", "")]);
    let (a, _) = common::render(ctx, &flipped.path, None, SIZE, 3.0);
    let (b, _) = common::render(ctx, &unflipped.path, None, SIZE, 3.0);
    let ((na, da), (nb, db)) = (reflected_distance(&a), reflected_distance(&b));
    assert!(na > 300 && nb > 100, "too little covered: {na}, {nb}");
    assert!(da < db - 0.05, "flipped mean distance {da} should be nearer than unflipped {db}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_frame_is_hdr_and_the_bloom_pyramid_holds_the_sun_and_the_lantern() {
    let ctx = gpu_or_skip!();
    let (r, _) = common::render(ctx, &graph(), None, SIZE, 3.0);
    let hdr = read_rgba16f(ctx, r.texture("color").unwrap());
    let brightest = hdr.iter().map(|p| p[0].max(p[1]).max(p[2])).fold(0.0, f32::max);
    assert!(brightest > 2.0, "nothing brighter than white in the HDR colour ({brightest})");
    // The glow is brightest at the sun's disc, and stands out around the lantern (against open
    // water away from the sun's glitter).
    let glow = common::texture(ctx, &r, "glow");
    let size = glow.dimensions();
    // Read back as 8 bits, the glow saturates around its peak: the centre of what is
    // brightest.
    let best = glow.pixels().map(common::luminance).fold(0.0, f32::max);
    let peak: Vec<(u32, u32)> = glow
        .enumerate_pixels()
        .filter(|(_, _, p)| common::luminance(p) >= best - 2.0)
        .map(|(x, y, _)| (x, y))
        .collect();
    let at = common::centroid(&peak);
    let (sx, sy) = project(EYE + Vec3::new(-0.819, 0.208, -0.54) * 70.0, size);
    assert!(
        (at.0 - sx).abs() < size.0 as f32 * 0.05 && (at.1 - sy).abs() < size.1 as f32 * 0.08,
        "the glow peaks at {at:?}, the sun is at ({sx}, {sy})"
    );
    let around = |p: Vec3| {
        let (x, y) = project(p, size);
        let mut m = 0.0f32;
        for dy in -2..=2 {
            for dx in -2..=2 {
                let (px, py) = ((x as i32 + dx) as u32, (y as i32 + dy) as u32);
                m = m.max(common::luminance(glow.get_pixel(px, py)));
            }
        }
        m
    };
    let lantern = around(Vec3::new(-2.5, 2.56, 3.48));
    let water = around(Vec3::new(7.0, 0.0, 4.0));
    assert!(lantern > 3.0 * water.max(1.0), "glow at the lantern {lantern}, on open water {water}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn history_accumulates_and_the_turning_boat_has_motion() {
    let ctx = gpu_or_skip!();
    let compiled = common::compile(&graph(), None);
    let mut r = tidegraph::Renderer::with_options(
        &ctx.device,
        &ctx.queue,
        compiled,
        SIZE,
        RenderOptions { reuse: false, ..Default::default() },
    )
    .unwrap();
    let mut frames = Vec::new();
    for i in 0..8 {
        let img = tidegraph::headless::render_frame(ctx, &mut r, &Frame { time: 3.0 + i as f32 / 30.0, camera: None })
            .unwrap();
        frames.push(img);
    }
    let motion = read_rg16f(ctx, r.texture("motion").unwrap());
    // The blue boat turns at 5 degrees a second about its origin: its bow moves on screen,
    // the still quay does not.
    let at = |p: Vec3| {
        let (x, y) = project(p, SIZE);
        motion[(y as u32 * SIZE.0 + x as u32) as usize]
    };
    let bow = at(Vec3::new(
        4.2 + 1.9 * (-35f32 + 5.0 * 3.2).to_radians().sin(),
        0.3,
        0.8 + 1.9 * (-35f32 + 5.0 * 3.2).to_radians().cos(),
    ));
    let quay = at(Vec3::new(-8.0, 0.81, -10.0));
    assert!(bow[0].hypot(bow[1]) > 1e-4, "no motion at the boat's bow: {bow:?}");
    assert!(quay[0].hypot(quay[1]) < 1e-5, "motion on the still quay: {quay:?}");
    // The eighth frame holds eight jittered samples: it differs from the first.
    let differing = frames[0].pixels().zip(frames[7].pixels()).filter(|(a, b)| a != b).count();
    assert!(differing > 100, "frame 8 equals frame 1 in all but {differing} pixels");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn every_configuration_renders() {
    let ctx = gpu_or_skip!();
    let names = ["hdr", "water_detail", "reflection", "quay_reflection", "half_res_reflection"];
    let mut pictures = std::collections::HashSet::new();
    for mask in 0..(1u32 << names.len()) {
        let mut s = Settings::none();
        for (i, n) in names.iter().enumerate() {
            s = s.set(n, mask & (1 << i) != 0);
        }
        let compiled = tidegraph::compile_with(&graph(), None, &s).unwrap_or_else(|e| panic!("{mask:05b}: {e}"));
        let (_, img) = common::render_with(ctx, compiled, (64, 36), 3.0, RenderOptions::default());
        assert!(common::distinct_colors(&img) > 50, "configuration {mask:05b} is flat");
        pictures.insert(img.into_raw());
    }
    // Every option changes the picture somewhere (half-size reflections with both off do not).
    assert!(pictures.len() >= 28, "only {} distinct pictures of 32 configurations", pictures.len());
}

/// The top-level `passes: [...]` items of the graph text, and the text around them.
fn split_passes(text: &str) -> (String, Vec<String>, String) {
    let start = text.find("\n    passes: [\n").expect("top-level passes") + "\n    passes: [\n".len();
    let bytes = text.as_bytes();
    let (mut depth, mut i, mut item_start) = (0i32, start, start);
    let mut items = Vec::new();
    loop {
        match bytes[i] {
            b'/' if bytes[i + 1] == b'/' => {
                while bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' => {
                i += 1;
                while bytes[i] != b'"' {
                    i += 1;
                }
            }
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b'}' => depth -= 1,
            b']' if depth == 0 => break,
            b']' => depth -= 1,
            b',' if depth == 0 => {
                items.push(text[item_start..=i].to_string());
                item_start = i + 1;
            }
            _ => {}
        }
        i += 1;
    }
    assert!(text[item_start..i].trim().is_empty(), "the last pass ends with a comma");
    (text[..start].to_string(), items, text[i..].to_string())
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_frame_is_the_same_whatever_order_the_passes_are_written_in() {
    let ctx = gpu_or_skip!();
    let text = std::fs::read_to_string(graph()).unwrap();
    let (head, items, tail) = split_passes(&text);
    assert_eq!(items.len(), 17, "the passes of the file");
    let (_, shipped) = common::render(ctx, &graph(), None, SIZE, 3.0);
    let mut reversed = items.clone();
    reversed.reverse();
    let mut rotated = items.clone();
    rotated.rotate_left(items.len() / 2);
    for (what, order) in [("reversed", reversed), ("rotated", rotated)] {
        let t = format!("{head}{}\n{tail}", order.join("")).replace("\"../", "\"{repo}/");
        let g = common::temp_files(&[("harbour.ron", &t)]);
        let (_, img) = common::render(ctx, &g.path, None, SIZE, 3.0);
        assert!(img == shipped, "the frame differs with the passes {what}");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_dump_writes_every_mip_and_a_contact_sheet_of_them_all() {
    let ctx = gpu_or_skip!();
    let (r, _) = common::render(ctx, &graph(), None, (160, 90), 3.0);
    let dir = tempfile::tempdir().unwrap();
    let dump = tidegraph::headless::dump_textures(ctx, &r, dir.path()).unwrap();
    let tiles = dump.written.iter().filter(|p| !p.ends_with("contact_sheet.png")).count();
    for m in 0..4 {
        assert!(dir.path().join(format!("bloom.mip{m}.png")).exists(), "bloom mip {m}");
    }
    let sheet = image::open(dir.path().join("contact_sheet.png")).unwrap().to_rgba8();
    let (tw, th) = tidegraph::contact_sheet::TILE;
    let rows = tiles.div_ceil(6) as u32;
    assert!(tiles > 20, "{tiles} textures dumped");
    assert!(sheet.width() >= 6 * tw && sheet.height() >= rows * th, "sheet {:?} for {tiles} tiles", sheet.dimensions());
    // The output's tile shows the frame: its middle is the frame's middle, scaled.
    let names: Vec<String> =
        dump.written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    let i = names.iter().position(|n| n == "frame.png").unwrap();
    let (x0, y0) = tidegraph::contact_sheet::tile_origin(i);
    let frame = image::open(dir.path().join("frame.png")).unwrap().to_rgba8();
    let want = frame.get_pixel(80, 45).0;
    let got = sheet.get_pixel(x0 + tw / 2, y0 + th / 2).0;
    assert!(want.iter().zip(got).all(|(a, b)| a.abs_diff(b) < 40), "tile middle {got:?}, frame middle {want:?}");
}

/// An Rgba16Float texture's texels as floats.
fn read_rgba16f(ctx: &tidegraph::GpuContext, t: &wgpu::Texture) -> Vec<[f32; 4]> {
    raw_halves(ctx, t, 4).chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect()
}

fn read_rg16f(ctx: &tidegraph::GpuContext, t: &wgpu::Texture) -> Vec<[f32; 2]> {
    raw_halves(ctx, t, 2).chunks(2).map(|c| [c[0], c[1]]).collect()
}

/// The half floats of mip 0, `channels` per texel, row by row.
fn raw_halves(ctx: &tidegraph::GpuContext, t: &wgpu::Texture, channels: u32) -> Vec<f32> {
    let (w, h) = (t.width(), t.height());
    let row = (w * 2 * channels).div_ceil(256) * 256;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut e = ctx.device.create_command_encoder(&Default::default());
    e.copy_texture_to_buffer(
        t.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(h) },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    ctx.queue.submit([e.finish()]);
    buffer.slice(..).map_async(wgpu::MapMode::Read, |_| {});
    ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let data = buffer.slice(..).get_mapped_range().unwrap();
    let mut out = Vec::new();
    for y in 0..h {
        let r = &data[(y * row) as usize..(y * row + w * 2 * channels) as usize];
        out.extend(r.chunks(2).map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32()));
    }
    out
}
