//! Passes that run on change (`run: OnChange`), counted by their effect on a persistent
//! accumulation and by `Renderer::pass_runs`; and image-based lighting as graphs/pbr.ron makes
//! it of them: the environment where each direction's camera looks, and a mirror-smooth metal
//! sphere taking the sky's colour where it faces the sky, the ground's where it faces the
//! ground, expectations computed here.

mod common;

use tidegraph::desc::ParamValue;
use tidegraph::gpu::Image;
use tidegraph::headless::render_frame;
use tidegraph::scene::Camera;
use tidegraph::{Frame, Renderer};

/// Doubles a texture into the target.
const DOUBLE: &str = r#"
@group(0) @binding(1) var src: texture_2d<f32>;
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }
@fragment fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    return textureLoad(src, vec2i(pos.xy), 0) * 2.0;
}
"#;

/// `accumulate` adds `add` to the persistent `acc` each time it runs; `double` writes twice
/// `acc` into the persistent `twice` (both run on change); `show` copies `twice` into the
/// frame every frame.
fn accumulation(add: f32) -> String {
    format!(
        r#"Graph(
    output: "frame",
    textures: [
        (name: "frame", format: Rgba8Unorm, size: Fixed(4, 4)),
        (name: "acc", format: Rgba16Float, size: Fixed(4, 4), kind: Persistent),
        (name: "twice", format: Rgba16Float, size: Fixed(4, 4), kind: Persistent),
    ],
    pipelines: [
        Render(name: "add", shader: "{{repo}}/shaders/fill.wgsl", vertex_layout: None, cull: None, targets: [(format: Rgba16Float, blend: Additive)]),
        Render(name: "double", shader: "double.wgsl", vertex_layout: None, cull: None, targets: [(format: Rgba16Float)]),
        Render(name: "show", shader: "{{repo}}/shaders/copy.wgsl", vertex_layout: None, cull: None, targets: [(format: Rgba8Unorm)]),
    ],
    passes: [
        Render(name: "accumulate", pipeline: "add", color: [(texture: "acc", load: Load)], inputs: [Params(binding: 0)],
            params: {{"color": ({add}, 0.0, 0.0, 0.0)}}, run: OnChange),
        Render(name: "double", pipeline: "double", color: [(texture: "twice")], inputs: [Texture(binding: 1, texture: "acc")], run: OnChange),
        Render(name: "show", pipeline: "show", color: [(texture: "frame")], inputs: [Texture(binding: 1, texture: "twice")]),
    ],
)"#
    )
}

fn runs(r: &Renderer) -> Vec<u64> {
    r.pass_runs().into_iter().map(|(_, n)| n).collect()
}

/// The frame's red (twice `acc`), as 0..255.
fn red(ctx: &tidegraph::GpuContext, r: &mut Renderer) -> u8 {
    let img = render_frame(ctx, r, &Frame { time: 0.0, camera: None }).unwrap_or_else(|e| panic!("{e}"));
    img.get_pixel(1, 1)[0]
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_pass_that_runs_on_change_runs_once_then_only_when_what_it_makes_is_out_of_date() {
    let ctx = gpu_or_skip!();
    let g = common::temp_files(&[("graph.ron", &accumulation(0.125)), ("double.wgsl", DOUBLE)]);
    let level = |acc: f32| (2.0 * acc * 255.0).round() as u8;
    let mut r = Renderer::new(&ctx.device, &ctx.queue, common::compile(&g.path, None), (4, 4)).unwrap();
    let names: Vec<String> = r.pass_runs().into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["accumulate", "double", "show"]);
    for _ in 0..3 {
        assert_eq!(red(ctx, &mut r), level(0.125), "accumulated once");
    }
    assert_eq!(runs(&r), [1, 1, 3]);
    // A rebuild of the same graph keeps the persistent textures and what they hold.
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&g.path, None)).unwrap();
    assert_eq!(red(ctx, &mut r), level(0.125));
    assert_eq!(runs(&r), [0, 0, 1], "nothing was out of date");
    // New parameters: the pass runs again, and the one that reads it follows.
    r.set_param("accumulate", "color", ParamValue::Vector(vec![0.125, 0.0, 0.0, 0.0])).unwrap();
    assert_eq!(red(ctx, &mut r), level(0.25));
    assert_eq!(red(ctx, &mut r), level(0.25));
    assert_eq!(runs(&r), [1, 1, 3]);
    // An edit of the pass in the file.
    std::fs::write(&g.path, accumulation(0.25).replace("{repo}", &common::repo().display().to_string())).unwrap();
    let mut r = r.rebuild(&ctx.device, &ctx.queue, common::compile(&g.path, None)).unwrap();
    assert_eq!(red(ctx, &mut r), level(0.5));
    assert_eq!(runs(&r), [1, 1, 1]);
    // A resize makes the textures anew: the accumulation starts over.
    r.resize(&ctx.device, (8, 8)).unwrap();
    assert_eq!(red(ctx, &mut r), level(0.25));
    assert_eq!(red(ctx, &mut r), level(0.25));
    assert_eq!(runs(&r), [2, 2, 3]);
}

#[test]
fn a_pass_that_runs_on_change_writes_only_what_keeps_and_reads_only_what_it_follows() {
    // Into a transient texture, and reading one: each located at the pass's `run`.
    let graph = accumulation(0.1).replace(
        r#"(name: "twice", format: Rgba16Float, size: Fixed(4, 4), kind: Persistent)"#,
        r#"(name: "twice", format: Rgba16Float, size: Fixed(4, 4))"#,
    );
    let g = common::temp_files(&[("graph.ron", &graph), ("double.wgsl", DOUBLE)]);
    let e = tidegraph::compile(&g.path, None).unwrap_err();
    let found: Vec<_> = e.0.iter().filter(|d| d.code == tidegraph::diag::Code::OnChangeMisuse).collect();
    assert_eq!(found.len(), 1, "{e}");
    assert!(found[0].message.contains("pass `double`") && found[0].message.contains("`twice`"), "{e}");
    let text = std::fs::read_to_string(&g.path).unwrap();
    let line = text.lines().nth(found[0].location.line - 1).unwrap();
    assert!(line.contains("name: \"double\"") && line[found[0].location.col - 1..].starts_with("OnChange"), "{e}");
    // Reading what an every-frame pass writes.
    let graph = accumulation(0.1).replace(
        r#"inputs: [Texture(binding: 1, texture: "acc")], run: OnChange"#,
        r#"inputs: [Texture(binding: 1, texture: "acc")]"#,
    );
    let graph = graph.replace(
        r#"inputs: [Texture(binding: 1, texture: "twice")]),"#,
        r#"inputs: [Texture(binding: 1, texture: "twice")], run: OnChange),"#,
    );
    let g = common::temp_files(&[("graph.ron", &graph), ("double.wgsl", DOUBLE)]);
    let e = tidegraph::compile(&g.path, None).unwrap_err();
    assert!(e.to_string().contains("reads `twice`, which pass `double` writes every frame"), "{e}");
}

fn srgb(c: f32) -> f32 {
    let s = if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    s * 255.0
}

/// graphs/pbr.ron with its procedural sky made one colour above the horizon and another
/// below, its glow off.
fn two_colour_sky(sky: [f32; 3], ground: [f32; 3]) -> common::TempGraph {
    let params = r#"params: {"zenith": (0.16, 0.32, 0.72), "horizon": (0.72, 0.76, 0.82), "ground": (0.24, 0.21, 0.18), "glow": 1.0},"#;
    let f = |c: [f32; 3]| format!("({}, {}, {})", c[0], c[1], c[2]);
    let mine =
        format!(r#"params: {{"zenith": {}, "horizon": {}, "ground": {}, "glow": 0.0}},"#, f(sky), f(sky), f(ground));
    common::shipped_variant(
        "pbr.ron",
        &[
            (
                r#"type: Choice(["image", "sky"]), default: "image""#,
                r#"type: Choice(["image", "sky"]), default: "sky""#,
            ),
            (params, &mine),
        ],
    )
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_mirror_smooth_metal_sphere_takes_the_skys_colour_where_it_faces_the_sky() {
    let ctx = gpu_or_skip!();
    let (sky, ground) = ([0.2, 0.45, 0.9], [0.6, 0.3, 0.1]);
    let g = two_colour_sky(sky, ground);
    let file = common::repo().join("tests/gltf/content/metal_sphere.gltf");
    let size = (64, 64);
    let (r, img) = common::render(ctx, &g.path, Some(&file), size, 0.0);
    img.save(std::env::temp_dir().join("tidegraph_metal_sphere.png")).unwrap();
    let cam = &r.compiled().scene.cameras[0];
    let view_proj = cam.projection(size.0 as f32 / size.1 as f32) * cam.view();
    // Points of the unit sphere (normal = position) whose mirror direction points well up
    // (the sky) and well down (the ground): at 60 degrees above and below its middle.
    for (n, colour) in [(glam::Vec3::new(0.0, 0.866, 0.5), sky), (glam::Vec3::new(0.0, -0.866, 0.5), ground)] {
        let v = (cam.eye - n).normalize();
        let r = 2.0 * n.dot(v) * n - v;
        assert!(r.y.abs() > 0.5, "the mirror direction {r} is far from the horizon");
        let clip = view_proj * n.extend(1.0);
        let (x, y) = ((clip.x / clip.w * 0.5 + 0.5) * size.0 as f32, (0.5 - clip.y / clip.w * 0.5) * size.1 as f32);
        let p = img.get_pixel(x as u32, y as u32);
        // A white metal reflects all of it: F0 = 1, and the split sum's scale and bias add
        // up to the GGX lobe's albedo, within a few percent of 1 this smooth; then pbr.wgsl's
        // tone curve, 1 - exp(-x), into sRGB.
        for c in 0..3 {
            let (lo, hi) = (srgb(1.0 - (-colour[c] * 0.93).exp()) - 3.0, srgb(1.0 - (-colour[c] * 1.01).exp()) + 3.0);
            assert!(
                (lo..=hi).contains(&f32::from(p[c])),
                "normal {n}: pixel ({x}, {y}) is {p:?}, channel {c} expected {lo}..{hi}"
            );
        }
    }
    // A mirror in a sky of two colours looks like the sky itself: the sphere shows by the
    // scene's default sun, a white highlight where its normal halves the sun and the view.
    let sun = glam::Vec3::new(0.4, 1.0, 0.3).normalize();
    let h = (sun + glam::Vec3::Z).normalize();
    let clip = view_proj * h.extend(1.0);
    let (x, y) = ((clip.x / clip.w * 0.5 + 0.5) * size.0 as f32, (0.5 - clip.y / clip.w * 0.5) * size.1 as f32);
    let near = (x as u32 - 2..=x as u32 + 2).flat_map(|xx| (y as u32 - 2..=y as u32 + 2).map(move |yy| (xx, yy)));
    let brightest = near.map(|(xx, yy)| common::luminance(img.get_pixel(xx, yy))).fold(0.0f32, f32::max);
    assert!(brightest > 240.0, "the sun's highlight near ({x}, {y}): {brightest}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_mirror_smooth_metal_sphere_reflects_each_direction_of_the_environment() {
    let ctx = gpu_or_skip!();
    // Under `quadrants`, the camera on +z sees -z (red) behind the sphere; the sphere shows
    // what each point's mirror direction meets: its middle what is behind the camera, points
    // further up the sky above, its sides the left and right.
    let g = common::shipped_variant("pbr.ron", &[("\"../assets/textures/sky.hdr\"", "\"quadrants.hdr\"")]);
    quadrants(&g.dir.path().join("quadrants.hdr"));
    let file = common::repo().join("tests/gltf/content/metal_sphere.gltf");
    let size = (64, 64);
    let (r, img) = common::render(ctx, &g.path, Some(&file), size, 0.0);
    let cam = &r.compiled().scene.cameras[0];
    let view_proj = cam.projection(1.0) * cam.view();
    let tone = |c: f32| srgb(1.0 - (-c).exp());
    let mut seen = Vec::new();
    for n in [
        glam::Vec3::new(0.0, 0.0, 1.0),
        glam::Vec3::new(0.0, 0.75, 0.66),
        glam::Vec3::new(0.45, 0.0, 0.89),
        glam::Vec3::new(-0.45, 0.0, 0.89),
    ] {
        let n = n.normalize();
        let v = (cam.eye - n).normalize();
        let mirror = 2.0 * n.dot(v) * n - v;
        let (colour, margin) = quadrant(mirror);
        assert!(margin > 8.0, "normal {n}: its mirror direction {mirror} is {margin} degrees from a boundary");
        seen.push(colour);
        let clip = view_proj * n.extend(1.0);
        let (x, y) = ((clip.x / clip.w * 0.5 + 0.5) * size.0 as f32, (0.5 - clip.y / clip.w * 0.5) * size.1 as f32);
        let p = img.get_pixel(x as u32, y as u32);
        for c in 0..3 {
            let expected = tone(colour[c] * 0.97);
            assert!(
                (f32::from(p[c]) - expected).abs() <= 16.0,
                "normal {n}: {p:?} at ({x}, {y}), expected {colour:?} toned"
            );
        }
    }
    seen.dedup();
    assert_eq!(seen.len(), 4, "four different directions' colours: {seen:?}");
    let behind = img.get_pixel(size.0 / 2, 2);
    assert!(behind[0] > 150 && behind[1] < 40, "behind the sphere, -z: {behind:?}");
}

/// What `quadrants` holds along direction `d`, and how many degrees `d` is from the nearest
/// boundary between its regions.
fn quadrant(d: glam::Vec3) -> ([f32; 3], f32) {
    let d = d.normalize();
    let longitude = d.x.atan2(-d.z).to_degrees();
    let elevation = d.y.asin().to_degrees();
    // White above 90 - 180 / 5 = 54 degrees; quarters centred on -z, +x, +z, -x.
    let top = 54.0;
    let to_edge = (longitude - 45.0).rem_euclid(90.0).min(90.0 - (longitude - 45.0).rem_euclid(90.0));
    if elevation > top {
        return ([1.0, 1.0, 1.0], elevation - top);
    }
    let colour = match longitude {
        l if (-45.0..45.0).contains(&l) => [1.0, 0.0, 0.0],
        l if (45.0..135.0).contains(&l) => [0.0, 1.0, 0.0],
        l if (-135.0..-45.0).contains(&l) => [0.0, 0.0, 1.0],
        _ => [1.0, 1.0, 0.0],
    };
    (colour, to_edge.min(top - elevation))
}

/// An equirectangular HDR image: one colour per quarter of longitude, white above 54
/// degrees of elevation. Longitude 0 (the centre column) looks down -z, +90 degrees +x.
fn quadrants(path: &std::path::Path) {
    let (w, h) = (64usize, 32usize);
    let mut pixels = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let u = (x as f32 + 0.5) / w as f32;
            let c = if y < h / 5 {
                [1.0, 1.0, 1.0]
            } else if (0.375..0.625).contains(&u) {
                [1.0, 0.0, 0.0] // -z
            } else if (0.625..0.875).contains(&u) {
                [0.0, 1.0, 0.0] // +x
            } else if (0.125..0.375).contains(&u) {
                [0.0, 0.0, 1.0] // -x
            } else {
                [1.0, 1.0, 0.0] // +z
            };
            pixels.push(image::Rgb(c));
        }
    }
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    image::codecs::hdr::HdrEncoder::new(file).encode(&pixels, w, h).unwrap();
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_sky_behind_the_scene_is_the_environment_image_in_each_direction() {
    let ctx = gpu_or_skip!();
    let g = common::shipped_variant("pbr.ron", &[("\"../assets/textures/sky.hdr\"", "\"quadrants.hdr\"")]);
    quadrants(&g.dir.path().join("quadrants.hdr"));
    let scene = g.dir.path().join("empty.ron");
    std::fs::write(
        &scene,
        r#"Scene(cameras: [(name: "c", eye: (0.0, 0.0, 0.0), direction: (0.0, 0.0, -1.0), fov_y: 30.0)])"#,
    )
    .unwrap();
    let mut r = Renderer::new(&ctx.device, &ctx.queue, common::compile(&g.path, Some(&scene)), (16, 16)).unwrap();
    let look = |dir: glam::Vec3, up: glam::Vec3| Camera {
        name: "c".into(),
        eye: glam::Vec3::ZERO,
        target: dir,
        up,
        fov_y: 30.0,
        near: 0.1,
        far: 10.0,
        jitter: 0,
        projection: tidegraph::desc::Projection::Perspective,
    };
    let y = glam::Vec3::Y;
    let tone = |c: f32| srgb(1.0 - (-c).exp());
    for (dir, up, colour) in [
        (glam::Vec3::NEG_Z, y, [1.0, 0.0, 0.0]),
        (glam::Vec3::X, y, [0.0, 1.0, 0.0]),
        (glam::Vec3::NEG_X, y, [0.0, 0.0, 1.0]),
        (glam::Vec3::Z, y, [1.0, 1.0, 0.0]),
        (glam::Vec3::Y, glam::Vec3::NEG_Z, [1.0, 1.0, 1.0]),
    ] {
        let img: Image = render_frame(ctx, &mut r, &Frame { time: 0.0, camera: Some(look(dir, up)) }).unwrap();
        let p = img.get_pixel(8, 8);
        for c in 0..3 {
            assert!(
                (f32::from(p[c]) - tone(colour[c])).abs() <= 4.0,
                "looking along {dir}: {p:?}, expected {colour:?} toned"
            );
        }
    }
    let runs: Vec<(String, u64)> = r.pass_runs();
    let made = runs.iter().find(|(n, _)| n == "environment_from_image").unwrap().1;
    assert_eq!(made, 1, "the environment was made once for five frames: {runs:?}");
}
