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

/// The first frame's view-projection at 3 s, where the camera's path passes its written eye.
/// The camera jitters (`jitter: 8`): the first frame by the Halton (2, 3) point 1 less one
/// half, (0, -1/6) pixels of the pass's target, y down.
fn view_proj(size: (u32, u32)) -> Mat4 {
    let jitter = Mat4::from_translation(Vec3::new(0.0, (1.0 / 6.0) * 2.0 / size.1 as f32, 0.0));
    jitter
        * Mat4::perspective_rh(FOV_Y.to_radians(), size.0 as f32 / size.1 as f32, NEAR, FAR)
        * Mat4::look_at_rh(EYE, TARGET, Vec3::Y)
}

/// The scene's camera path (`animations`): its eye's keys, looped over 24 s, cubic with
/// Catmull-Rom tangents (one-sided at the ends).
const CAMERA_KEYS: [(f32, Vec3); 6] = [
    (0.0, Vec3::new(6.0, 3.3, 12.0)),
    (3.0, EYE),
    (9.0, Vec3::new(9.0, 3.7, 10.0)),
    (15.0, Vec3::new(7.5, 3.9, 12.5)),
    (21.0, Vec3::new(5.0, 3.2, 12.5)),
    (24.0, Vec3::new(6.0, 3.3, 12.0)),
];

/// The eye at `t` seconds, by the cubic Hermite basis, written out here.
fn eye_at(t: f32) -> Vec3 {
    let k = CAMERA_KEYS;
    let t = t.rem_euclid(24.0);
    let i = k.iter().rposition(|&(time, _)| time <= t).unwrap().min(k.len() - 2);
    let tangent = |j: usize| {
        let (a, b) = (j.saturating_sub(1), (j + 1).min(k.len() - 1));
        (k[b].1 - k[a].1) / (k[b].0 - k[a].0)
    };
    let (dt, u) = (k[i + 1].0 - k[i].0, (t - k[i].0) / (k[i + 1].0 - k[i].0));
    let (u2, u3) = (u * u, u * u * u);
    k[i].1 * (2.0 * u3 - 3.0 * u2 + 1.0)
        + tangent(i) * ((u3 - 2.0 * u2 + u) * dt)
        + k[i + 1].1 * (-2.0 * u3 + 3.0 * u2)
        + tangent(i + 1) * ((u3 - u2) * dt)
}

/// The camera's view-projection at `t` seconds, without jitter.
fn camera_view_proj(t: f32, size: (u32, u32)) -> Mat4 {
    Mat4::perspective_rh(FOV_Y.to_radians(), size.0 as f32 / size.1 as f32, NEAR, FAR)
        * Mat4::look_at_rh(eye_at(t), TARGET, Vec3::Y)
}

#[test]
fn the_camera_path_is_the_scenes_and_passes_the_written_eye_at_3_s() {
    let text = std::fs::read_to_string(common::repo().join("assets/scenes/harbour.ron")).unwrap();
    let keys = "times: [0.0, 3.0, 9.0, 15.0, 21.0, 24.0],\n                values: [(6.0, 3.3, 12.0), (7.0, 3.4, 11.5), (9.0, 3.7, 10.0), (7.5, 3.9, 12.5), (5.0, 3.2, 12.5), (6.0, 3.3, 12.0)],\n                interpolation: Cubic,";
    assert!(text.contains(keys), "the scene's camera keys are not the ones this test follows");
    assert!(text.contains("eye: (7.0, 3.4, 11.5), target: (-1.0, 0.5, -3.0)"));
    assert_eq!(eye_at(3.0), EYE);
    // Smooth where the loop closes: the same velocity either side of 24 s.
    let v = |t: f32| (eye_at(t + 1e-2) - eye_at(t - 1e-2)) / 2e-2;
    assert!((v(24.0 - 0.02) - v(0.02)).length() < 0.02, "{} then {}", v(23.98), v(0.02));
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
    assert_eq!(report.checked, 128, "seven boolean options, every combination");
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
    // Light views expand into a pass per cascade and per cube face.
    for (view, count) in [("sun_shadow[", 3), ("lantern_shadow[", 6)] {
        let n = running.iter().filter(|p| p.starts_with(view)).count();
        assert_eq!(n, count, "{view}...] passes: {running:?}");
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
fn history_accumulates_the_turning_boat_moves_and_the_quay_moves_with_the_camera() {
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
    let time = |i: u32| 3.0 + i as f32 / 30.0;
    let mut frames = Vec::new();
    for i in 0..8 {
        let img = tidegraph::headless::render_frame(ctx, &mut r, &Frame { time: time(i), camera: None }).unwrap();
        frames.push(img);
    }
    let motion = read_rg16f(ctx, r.texture("motion").unwrap());
    // The blue boat turns at 5 degrees a second about its origin: its bow moves on screen.
    let at = |p: Vec3| {
        let (x, y) = project(p, SIZE);
        motion[(y as u32 * SIZE.0 + x as u32) as usize]
    };
    let bow = at(Vec3::new(
        4.2 + 1.9 * (-35f32 + 5.0 * 3.2).to_radians().sin(),
        0.3,
        0.8 + 1.9 * (-35f32 + 5.0 * 3.2).to_radians().cos(),
    ));
    assert!(bow[0].hypot(bow[1]) > 1e-4, "no motion at the boat's bow: {bow:?}");
    // The still quay moves on screen only as the camera does: its motion vector is where the
    // last frame's camera (unjittered) saw it less where this frame's does.
    let uv = |vp: Mat4, p: Vec3| {
        let c = vp * p.extend(1.0);
        glam::Vec2::new(c.x / c.w * 0.5 + 0.5, 0.5 - c.y / c.w * 0.5)
    };
    let (now, before) = (camera_view_proj(time(7), SIZE), camera_view_proj(time(6), SIZE));
    for q in [Vec3::new(-8.0, 0.81, -10.0), Vec3::new(-12.0, 0.81, -8.0), Vec3::new(4.0, 0.81, -8.0)] {
        let want = uv(now, q) - uv(before, q);
        let (x, y) = (uv(now, q) * glam::Vec2::new(SIZE.0 as f32, SIZE.1 as f32)).into();
        let got = motion[(y as u32 * SIZE.0 + x as u32) as usize];
        let got = glam::Vec2::new(got[0], got[1]);
        // A slow camera: hundredths of a texel in a frame, far more than half floats resolve.
        assert!(want.length() > 0.02 / SIZE.0 as f32, "the camera hardly moves at {q}: {want}");
        assert!(
            (got - want).length() < 0.1 * want.length() + 2e-5,
            "motion at the quay's {q}: {got}, the camera's {want}"
        );
    }
    // The eighth frame holds eight jittered samples: it differs from the first.
    let differing = frames[0].pixels().zip(frames[7].pixels()).filter(|(a, b)| a != b).count();
    assert!(differing > 100, "frame 8 equals frame 1 in all but {differing} pixels");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn every_configuration_of_the_views_and_every_shadow_setting_renders() {
    // Every combination of the five options that change the views, without shadows; and each
    // of the other three shadow settings with the rest at their defaults. (All 128 validate,
    // above; rendering each would spend a minute of CI on shadow maps, whose sizes are fixed.)
    let ctx = gpu_or_skip!();
    let names = ["hdr", "water_detail", "reflection", "quay_reflection", "half_res_reflection"];
    let mut settings = Vec::new();
    for mask in 0..(1u32 << names.len()) {
        let mut s = Settings::none().set("shadows", false).set("lantern_shadow", false);
        for (i, n) in names.iter().enumerate() {
            s = s.set(n, mask & (1 << i) != 0);
        }
        settings.push((format!("{mask:05b}"), s));
    }
    for (sun, lantern) in [(true, true), (true, false), (false, true)] {
        settings.push((
            format!("shadows={sun} lantern_shadow={lantern}"),
            Settings::none().set("shadows", sun).set("lantern_shadow", lantern),
        ));
    }
    let mut pictures = std::collections::HashSet::new();
    for (what, s) in &settings {
        let compiled = tidegraph::compile_with(&graph(), None, s).unwrap_or_else(|e| panic!("{what}: {e}"));
        let (_, img) = common::render_with(ctx, compiled, (64, 36), 3.0, RenderOptions::default());
        assert!(common::distinct_colors(&img) > 50, "configuration {what} is flat");
        pictures.insert(img.into_raw());
    }
    // Every option changes the picture somewhere (half-size reflections with both off do not).
    assert!(pictures.len() >= settings.len() - 4, "only {} distinct pictures of {}", pictures.len(), settings.len());
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn shadows_take_light_away_in_the_frame_and_the_reflection() {
    // Shadows only ever remove light: with them, the HDR colour and the reflection are darker
    // on the whole, and visibly so in many places.
    let ctx = gpu_or_skip!();
    let render = |on: bool| {
        let s = Settings::none().set("shadows", on).set("lantern_shadow", on);
        let compiled = tidegraph::compile_with(&graph(), None, &s).unwrap_or_else(|e| panic!("{e}"));
        common::render_with(ctx, compiled, SIZE, 3.0, RenderOptions { reuse: false, ..Default::default() }).0
    };
    let (with, without) = (render(true), render(false));
    for name in ["color", "reflection"] {
        let (a, b) = (common::texture(ctx, &with, name), common::texture(ctx, &without, name));
        let mean = |i: &image::RgbaImage| i.pixels().map(common::luminance).sum::<f32>() / i.pixels().len() as f32;
        let darker =
            a.pixels().zip(b.pixels()).filter(|(p, q)| common::luminance(p) + 8.0 < common::luminance(q)).count();
        let lighter =
            a.pixels().zip(b.pixels()).filter(|(p, q)| common::luminance(p) > common::luminance(q) + 8.0).count();
        assert!(mean(&a) < mean(&b), "{name}: {} with shadows, {} without", mean(&a), mean(&b));
        assert!(darker > a.pixels().len() / 500, "{name}: only {darker} texels visibly darker");
        assert!(lighter < darker / 10, "{name}: {lighter} texels lighter, {darker} darker");
    }
}

// --- shadows by position ------------------------------------------------------------------

/// The direction the scene's sun shines along.
fn sun() -> Vec3 {
    Vec3::new(0.819, -0.208, 0.54).normalize()
}

/// The scene file with `edits` made, in a temporary folder with its paths made absolute: the
/// shipped graph rendered over it, with an occluder taken out or a test surface added.
fn scene_variant(edits: &[(&str, &str)]) -> common::TempGraph {
    let mut text = std::fs::read_to_string(common::repo().join("assets/scenes/harbour.ron")).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "`{from}` is not in the harbour's scene");
        text = text.replace(from, to);
    }
    common::temp_files(&[("harbour.ron", &text.replace("\"../", "\"{repo}/assets/"))])
}

/// The size the shadows are checked at: a pile's shadow a few texels wide.
const SHADOW_SIZE: (u32, u32) = (384, 216);

/// The shipped graph over `scene`, one frame at 3 s, where the camera's path passes its
/// written eye.
fn render_scene(scene: &common::TempGraph) -> tidegraph::Renderer {
    let ctx = common::gpu().unwrap();
    let compiled = common::compile(&graph(), Some(&scene.path));
    common::render_with(ctx, compiled, SHADOW_SIZE, 3.0, RenderOptions { reuse: false, ..Default::default() }).0
}

/// Linear luminance per texel of a colour texture (HDR, or 8-bit sRGB decoded), row by row.
fn luminances(r: &tidegraph::Renderer, name: &str) -> (Vec<f32>, (u32, u32)) {
    let ctx = common::gpu().unwrap();
    let t = r.texture(name).unwrap_or_else(|| panic!("no texture {name}"));
    let size = (t.width(), t.height());
    let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    let lum = if t.format() == wgpu::TextureFormat::Rgba16Float {
        read_rgba16f(ctx, t).iter().map(|p| lum([p[0], p[1], p[2]])).collect()
    } else {
        let linear = |c: u8| ((f32::from(c) / 255.0 + 0.055) / 1.055).powf(2.4);
        common::texture(ctx, r, name).pixels().map(|p| lum([linear(p[0]), linear(p[1]), linear(p[2])])).collect()
    };
    (lum, size)
}

fn depth_of(r: &tidegraph::Renderer, name: &str) -> Vec<f32> {
    let ctx = common::gpu().unwrap();
    read_depth(&ctx.device, &ctx.queue, r.texture(name).unwrap()).unwrap()
}

/// The scene's line that places `name`, with its line break.
fn scene_line(name: &str) -> String {
    let text = std::fs::read_to_string(common::repo().join("assets/scenes/harbour.ron")).unwrap();
    text.lines().find(|l| l.contains(&format!("(name: \"{name}\""))).unwrap().to_string() + "\n"
}

/// One view of one shadow: `name` (a colour texture) of the scene with the occluder over the
/// same without it, at world points.
struct Ratio {
    with: (Vec<f32>, (u32, u32)),
    without: Vec<f32>,
}

impl Ratio {
    fn new(with: &tidegraph::Renderer, without: &tidegraph::Renderer, name: &str) -> Ratio {
        Ratio { with: luminances(with, name), without: luminances(without, name).0 }
    }

    /// With over without at the texel a world point projects to.
    fn at(&self, p: Vec3) -> f32 {
        let (lum, size) = &self.with;
        let (x, y) = project(p, *size);
        assert!(x >= 0.0 && y >= 0.0 && x < size.0 as f32 && y < size.1 as f32, "{p} is off screen");
        let i = (y as u32 * size.0 + x as u32) as usize;
        lum[i] / self.without[i].max(1e-4)
    }
}

/// Where `p` shows in a depth texture seen from the camera: the world position of the texel it
/// projects to.
fn seen_at(depth: &[f32], size: (u32, u32), p: Vec3) -> Option<Vec3> {
    let (x, y) = project(p, size);
    if x < 0.0 || y < 0.0 || x >= size.0 as f32 || y >= size.1 as f32 {
        return None;
    }
    let i = (y as u32 * size.0 + x as u32) as usize;
    let ndc = Vec4::new(
        (x.floor() + 0.5) / size.0 as f32 * 2.0 - 1.0,
        1.0 - (y.floor() + 0.5) / size.1 as f32 * 2.0,
        depth[i],
        1.0,
    );
    let w = view_proj(size).inverse() * ndc;
    (depth[i] < 1.0).then(|| w.truncate() / w.w)
}

/// Where the ray from `p` along `dir`, from `t` on, first passes behind what a depth texture
/// shows: the surface it meets, as the camera sees it (the sea bed's height is not known here).
fn march(depth: &[f32], size: (u32, u32), p: Vec3, dir: Vec3, mut t: f32) -> Option<Vec3> {
    while t < 30.0 {
        let q = p + dir * t;
        if let Some(s) = seen_at(depth, size, q) {
            if (q - EYE).length() > (s - EYE).length() {
                return Some(s);
            }
        }
        t += 0.02;
    }
    None
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_suns_shadows_fall_where_its_direction_casts_them_in_the_frame_and_the_refraction() {
    // Each occluder's shadow is cast here along the scene's sun direction onto a known surface;
    // there the frame (or the refraction) is darker with the occluder than without it, and
    // beside the shadow it is the same. A shadow cast towards the sun's side, or turned, is
    // found lit where it should be dark.
    let _ = gpu_or_skip!();
    let size = SHADOW_SIZE;
    let across = sun().cross(Vec3::Y).normalize();
    let shipped = render_scene(&scene_variant(&[]));
    // The crate on the pier's deck (0.72 m high, on the deck's top at 0.95): its middle cast
    // onto the deck.
    let without = render_scene(&scene_variant(&[(&scene_line("crate_d"), "")]));
    let deck = Ratio::new(&shipped, &without, "color");
    let mid = Vec3::new(-3.7, 0.95 + 0.36, 1.6);
    let s = mid + sun() * ((0.95 - mid.y) / sun().y);
    let seen = seen_at(&depth_of(&shipped, "depth"), size, s).unwrap();
    assert!((seen - s).length() < 0.3, "the shadow's place {s} is hidden ({seen} is seen)");
    assert!(deck.at(s) < 0.8, "crate_d: no shadow on the deck at {s} ({})", deck.at(s));
    // Its shadow is as wide as the crate's diagonal, about 1 m.
    for side in [-0.8f32, 0.8] {
        let beside = s + across * side;
        assert!(deck.at(beside) > 0.9, "crate_d: shadowed beside its shadow at {beside} ({})", deck.at(beside));
    }
    // The refraction: the pier's nearest two piles (0.13 m in radius) cast onto the sea bed,
    // whose height is found by marching along the sun through the refraction's depth.
    let without = render_scene(&scene_variant(&[(&scene_line("pier"), "")]));
    let refraction = Ratio::new(&shipped, &without, "refraction");
    let depth = depth_of(&shipped, "refraction_depth");
    // Along each pile's shadow (cast from several heights of it) and along a line beside it.
    // So low a sun grazes the sea bed, and its noise turns some facets away, which then have
    // no sunlight for a shadow to take: the medians.
    let median = |pile: Vec3| {
        let mut r: Vec<f32> = [-2.2f32, -2.0, -1.8, -1.6, -1.4]
            .iter()
            .filter_map(|&h| march(&depth, size, Vec3::new(pile.x, h, pile.z), sun(), 0.3))
            .inspect(|s| assert!(s.y < -1.0, "the shadow ray from {pile} meets {s}, not the sea bed"))
            .map(|s| refraction.at(s))
            .collect();
        assert!(r.len() >= 3, "only {} of the shadow of the pile at {pile} in view", r.len());
        r.sort_by(f32::total_cmp);
        r[r.len() / 2]
    };
    for pile in [Vec3::new(-1.9, 0.0, 3.4), Vec3::new(-4.1, 0.0, 3.4)] {
        let (on, beside) = (median(pile), median(pile + across * 0.5));
        assert!(on < 0.8, "pile at {pile}: no shadow along its cast on the sea bed ({on})");
        assert!(beside > 0.95, "pile at {pile}: shadowed beside its shadow ({beside})");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_reflection_shows_the_suns_shadow_mirrored_where_mirroring_puts_it() {
    // The harbour's camera looks towards its low sun, so what it sees lit stands nearly edge-on
    // to the sun, and the mirror sees undersides: a test wall is added, standing in the water,
    // turned to face both the sun and the camera, with a box between it and the sun (off to
    // the right, where neither boat hides its mirror image).
    let _ = gpu_or_skip!();
    let size = SHADOW_SIZE;
    let n = glam::Quat::from_rotation_y((-47f32).to_radians()) * Vec3::Z;
    assert!(n.dot(-sun()) > 0.2 && n.dot(EYE - Vec3::new(7.5, 1.0, -4.2)) > 0.0, "the wall faces {n}");
    let wall = r#"(name: "wall", mesh: "box", material: "white", translation: (7.5, 1.0, -4.2), rotation: (0.0, -47.0, 0.0), scale: (2.0, 2.0, 0.1), tags: ["solid"]),"#;
    // The middle of the wall's face, and the box 3 m from it towards the sun.
    let w = Vec3::new(7.5, 1.0, -4.2) + n * 0.05;
    let o = w - sun() * 3.0;
    let occluder = format!(
        r#"(name: "box", mesh: "box", material: "white", translation: ({}, {}, {}), scale: (0.8, 0.8, 0.8), tags: ["solid"]),"#,
        o.x, o.y, o.z
    );
    let variant = |objects: &str| {
        scene_variant(&[
            (
                "(name: \"plane\", shape: Plane(size: 1.0)),",
                "(name: \"plane\", shape: Plane(size: 1.0)), (name: \"box\", shape: Cube(size: 1.0)),",
            ),
            (
                "(name: \"water\", uv_scale: 5.0),",
                "(name: \"water\", uv_scale: 5.0), (name: \"white\", roughness: 0.9),",
            ),
            ("    ],\n    models: [", &format!("        {objects}\n    ],\n    models: [")),
        ])
    };
    let with = render_scene(&variant(&format!("{wall} {occluder}")));
    let without = render_scene(&variant(wall));
    // Above and below the shadow on the wall (the box's shadow is about 0.9 m tall there).
    let beside = [w + Vec3::Y * 0.7, w - Vec3::Y * 0.7];
    // The frame: the shadow on the wall itself.
    let frame = Ratio::new(&with, &without, "color");
    assert!(frame.at(w) < 0.8, "no shadow on the wall at {w} ({})", frame.at(w));
    for b in beside {
        assert!(frame.at(b) > 0.95, "the wall is shadowed at {b} ({})", frame.at(b));
    }
    // The reflection draws the world mirrored across the water (y = 0): the wall's shadow lies
    // at (x, -y, z), where unmirrored shadow look-ups would find nothing between the mirrored
    // wall and the sun.
    let m = |p: Vec3| Vec3::new(p.x, 2.0 * WATER_Y - p.y, p.z);
    let (rw, rh) = (size.0 / 2, size.1 / 2);
    let seen = seen_at(&depth_of(&with, "reflection_depth"), (rw, rh), m(w)).unwrap();
    assert!((seen - m(w)).length() < 0.4, "the mirrored wall at {} is hidden ({seen} is seen)", m(w));
    let reflection = Ratio::new(&with, &without, "reflection");
    assert!(reflection.at(m(w)) < 0.8, "no mirrored shadow at {} ({})", m(w), reflection.at(m(w)));
    for b in beside {
        assert!(reflection.at(m(b)) > 0.95, "the mirrored wall is shadowed at {} ({})", m(b), reflection.at(m(b)));
    }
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
    assert_eq!(items.len(), 20, "the passes of the file");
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
