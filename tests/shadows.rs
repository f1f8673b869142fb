//! Shadows, checked by pixels on the real adapter: an occluder's shadow falls where the light's
//! direction puts it (worked out here from the scene, by ray and plane, not from the
//! renderer's matrices), and goes with the occluder; cascades each shadow their own stretch
//! of the view; a reflection with mirrored lights shows the mirrored shadow where mirroring
//! predicts; the shipped shadow graph plans one pass per instance and dumps every layer.

mod common;

use glam::{Mat4, Vec3};
use tidegraph::gpu::{read_texture_at, Image, Level};

/// A camera's pixel for a world point (the renderer's convention: y down, depth 0..1).
fn pixel(eye: Vec3, target: Vec3, up: Vec3, fov_y: f32, size: (u32, u32), p: Vec3) -> (u32, u32) {
    let aspect = size.0 as f32 / size.1 as f32;
    let vp = Mat4::perspective_rh(fov_y.to_radians(), aspect, 0.1, 100.0) * Mat4::look_at_rh(eye, target, up);
    let clip = vp * p.extend(1.0);
    let (x, y) = (clip.x / clip.w, clip.y / clip.w);
    assert!(x.abs() < 1.0 && y.abs() < 1.0, "{p} is off screen");
    (((x * 0.5 + 0.5) * size.0 as f32) as u32, ((0.5 - y * 0.5) * size.1 as f32) as u32)
}

/// Where the ray from `p` along `dir` meets the plane `dot(n, x) = d`.
fn along_to_plane(p: Vec3, dir: Vec3, n: Vec3, d: f32) -> Vec3 {
    p + dir * ((d - n.dot(p)) / n.dot(dir))
}

fn lum(img: &Image, (x, y): (u32, u32)) -> f32 {
    common::luminance(img.get_pixel(x, y))
}

/// A graph of one shadow pass from `view` into `sun_shadow` (`layers` layers of 256x256) and
/// a lit pass that reads it; `extra` adds passes and textures' text.
fn graph(view: &str, layers: u32, extra_textures: &str, extra_passes: &str) -> String {
    format!(
        r#"Graph(
    scene: "scene.ron",
    output: "frame",
    options: [(name: "shadows", type: Bool, default: true, define: "SHADOWS")],
    textures: [
        (name: "frame", format: Rgba8UnormSrgb),
        (name: "depth", format: Depth32Float),
        (name: "sun_shadow", format: Depth32Float, size: Fixed(256, 256), dimension: D2Array, layers: {layers}),
        {extra_textures}
    ],
    samplers: [
        (name: "tiling", filter: Linear, address: Repeat),
        (name: "shadow", filter: Linear, address: ClampToEdge, compare: LessEqual),
    ],
    pipelines: [
        Render(name: "shadow", shader: "{{repo}}/shaders/shadow.wgsl", fragment: None,
            vertex_layout: Attributes([(semantic: Position, location: 0)]), cull: None,
            depth: (format: Depth32Float, bias: (constant: 2, slope: 1.5)), uniforms: [Frame, Object]),
        Render(name: "lit", shader: "{{repo}}/shaders/lit.wgsl", depth: (format: Depth32Float),
            targets: [(format: Rgba8UnormSrgb)], uniforms: [Frame, Object],
            material: [Texture(binding: 1, slot: "diffuse"), Texture(binding: 2, slot: "specular", srgb: false),
                Sampler(binding: 3, sampler: "tiling")]),
    ],
    passes: [
        Render(name: "sun_shadow", pipeline: "shadow", view: Light(light: "sun", kind: {view}),
            depth: (texture: "sun_shadow"), draw: Objects(tags: ["solid"])),
        Render(name: "main", pipeline: "lit", color: [(texture: "frame", load: Clear(0.1, 0.1, 0.1, 1.0))],
            depth: (texture: "depth"), draw: Objects(tags: ["solid"]),
            inputs: [Texture(binding: 10, texture: "sun_shadow"), Sampler(binding: 11, sampler: "shadow")]),
        {extra_passes}
    ],
)"#
    )
}

/// A scene of white materials lit by `sun` only, with these objects and this camera.
fn scene(sun: Vec3, ground: f32, objects: &str, camera: &str, planes: &str) -> String {
    format!(
        r#"Scene(
    meshes: [(name: "plane", shape: Plane(size: {ground})), (name: "cube", shape: Cube(size: 1.0))],
    materials: [(name: "white", specular: 0.0)],
    objects: [{objects}],
    lights: [Directional(name: "sun", direction: ({}, {}, {}), intensity: 0.6)],
    cameras: [{camera}],
    planes: [{planes}],
)"#,
        sun.x, sun.y, sun.z
    )
}

const SIZE: (u32, u32) = (160, 120);

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_occluders_shadow_falls_where_the_light_puts_it_and_goes_with_it() {
    let ctx = gpu_or_skip!();
    let sun = Vec3::new(1.0, -2.0, 0.5).normalize();
    let (eye, target, up) = (Vec3::new(0.0, 9.0, 0.01), Vec3::ZERO, Vec3::NEG_Z);
    let camera = "(name: \"top\", eye: (0.0, 9.0, 0.01), target: (0.0, 0.0, 0.0), up: (0.0, 0.0, -1.0), fov_y: 50.0)";
    let ground = r#"(name: "ground", mesh: "plane", material: "white", tags: ["solid"])"#;
    let cube = r#"(name: "cube", mesh: "cube", material: "white", translation: (-1.0, 2.0, 0.0), tags: ["solid"])"#;
    let render = |objects: &str| {
        let g = common::temp_files(&[
            ("g.ron", &graph("Directional(fit: Scene)", 1, "", "")),
            ("scene.ron", &scene(sun, 12.0, objects, camera, "")),
        ]);
        common::render(ctx, &g.path, None, SIZE, 0.0).1
    };
    let with = render(&format!("{ground}, {cube}"));
    let without = render(ground);
    // The cube's centre and its four upper-middle edge points, cast along the sun onto y = 0.
    let centre = Vec3::new(-1.0, 2.0, 0.0);
    let shadow = along_to_plane(centre, sun, Vec3::Y, 0.0);
    let inside = [shadow, along_to_plane(centre + Vec3::new(0.0, 0.0, 0.3), sun, Vec3::Y, 0.0)];
    // Well outside the cast square (its half-width is 0.5 plus the slant of the cube's height).
    let outside = [shadow + Vec3::new(1.8, 0.0, 0.0), shadow + Vec3::new(0.0, 0.0, 1.6), Vec3::new(-3.0, 0.0, -2.0)];
    let at = |p: Vec3| pixel(eye, target, up, 50.0, SIZE, p);
    let lit = lum(&with, at(outside[0]));
    for p in inside {
        let (s, open) = (lum(&with, at(p)), lum(&without, at(p)));
        assert!(s < 0.6 * lit, "at {p} ({:?}): {s} is not in shadow (lit ground {lit})", at(p));
        assert!(open > 0.9 * lit, "at {p} without the cube: {open}, lit ground {lit}");
    }
    for p in outside {
        assert!(lum(&with, at(p)) > 0.9 * lit, "at {p}: shadowed, but the cube's shadow is not there");
    }
    // Without the cube, no pixel of the ground is darker than the rest.
    let ground_px: Vec<f32> = without.pixels().map(common::luminance).collect();
    let (lo, hi) = ground_px.iter().fold((f32::MAX, 0.0f32), |(a, b), &l| (a.min(l), b.max(l)));
    assert!(lo > 0.85 * hi, "the bare ground has a shadow: {lo}..{hi}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn each_cascade_shadows_its_own_stretch_of_the_view() {
    let ctx = gpu_or_skip!();
    // Splits computed here from the documented blend: lambda * log + (1 - lambda) * even.
    let (near, far, lambda) = (0.1f32, 40.0f32, 0.5f32);
    let split = |i: f32| lambda * near * (far / near).powf(i / 3.0) + (1.0 - lambda) * (near + (far - near) * i / 3.0);
    let splits = [near, split(1.0), split(2.0), far];
    // Towards the camera and to the right: shadows stretch along the view, several pixels
    // tall even far away.
    let sun = Vec3::new(0.4, -1.0, 0.8).normalize();
    let (eye, target, up) = (Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 0.0, -20.0), Vec3::Y);
    let camera = "(name: \"c\", eye: (0.0, 2.0, 0.0), target: (0.0, 0.0, -20.0), fov_y: 60.0, near: 0.1, far: 60.0)";
    // One post in the middle of each cascade's stretch of view distance; its shadow falls
    // towards the camera.
    let forward = (target - eye).normalize();
    let mut objects = vec![r#"(name: "ground", mesh: "plane", material: "white", tags: ["solid"])"#.to_string()];
    let mut checks = Vec::new();
    // Apart on screen, so that no post hides another's shadow (x as a fraction of -z).
    let side = [0.25, -0.1, 0.1];
    for c in 0..3 {
        let mid = (splits[c] + splits[c + 1]) * 0.5;
        let z = -mid.max(3.0);
        let h = 0.3 * -z;
        objects.push(format!(
            r#"(name: "post{c}", mesh: "cube", material: "white", translation: ({}, {}, {z}), scale: ({}, {h}, {}), tags: ["solid"])"#,
            side[c] * z,
            h * 0.5,
            0.05 * -z,
            0.05 * -z
        ));
        // The post's shadow at a quarter of its height, and the ground beside it, at the
        // same distance, a post's width and more to the left.
        let base = Vec3::new(side[c] * z, 0.0, z);
        let shaded = along_to_plane(base + Vec3::Y * h * 0.25, sun, Vec3::Y, 0.0);
        let open = shaded - Vec3::new(0.12 * -z, 0.0, 0.0);
        let dist = (shaded - eye).dot(forward);
        assert!(
            dist > splits[c] && dist < splits[c + 1],
            "post {c}'s shadow at view distance {dist} is not in its cascade"
        );
        checks.push((c, shaded, open));
    }
    let view = format!("Directional(fit: Cascades(count: 3, split_lambda: {lambda}, distance: {far}))");
    let g = common::temp_files(&[
        ("g.ron", &graph(&view, 3, "", "")),
        ("scene.ron", &scene(sun, 80.0, &objects.join(", "), camera, "")),
    ]);
    let (r, frame) = common::render(ctx, &g.path, None, SIZE, 0.0);
    // Each layer holds its own fit: none is flat, no two are alike.
    let texture = r.texture("sun_shadow").expect("the shadow map");
    let layers: Vec<Image> = (0..3)
        .map(|layer| read_texture_at(&ctx.device, &ctx.queue, texture, Level { mip: 0, layer }).unwrap())
        .collect();
    for (i, l) in layers.iter().enumerate() {
        assert!(common::distinct_colors(l) > 8, "cascade layer {i} is flat");
    }
    assert!(layers[0] != layers[1] && layers[1] != layers[2], "cascade layers repeat one fit");
    for (c, shaded, open) in checks {
        let (s, o) = (pixel(eye, target, up, 60.0, SIZE, shaded), pixel(eye, target, up, 60.0, SIZE, open));
        assert!(lum(&frame, s) < 0.7 * lum(&frame, o), "cascade {c}: no shadow at {shaded} ({s:?}); lit ground {o:?}");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_reflection_shows_the_mirrored_shadow_where_mirroring_puts_it() {
    let ctx = gpu_or_skip!();
    // A wall facing +z, a cube between it and the sun; the mirror is the plane y = 0.
    let sun = Vec3::new(0.0, -0.3, -1.0).normalize();
    let (eye, target, up) = (Vec3::new(0.0, 1.5, 6.0), Vec3::new(0.0, -1.0, -3.0), Vec3::Y);
    let camera = "(name: \"c\", eye: (0.0, 1.5, 6.0), target: (0.0, -1.0, -3.0), fov_y: 60.0)";
    let objects = r#"(name: "wall", mesh: "cube", material: "white", translation: (0.0, 2.0, -3.0), scale: (8.0, 4.0, 0.2), tags: ["solid"]),
        (name: "cube", mesh: "cube", material: "white", translation: (0.0, 2.5, -1.0), scale: (0.8, 0.8, 0.8), tags: ["solid"])"#;
    let reflection = r#"Render(name: "reflection", pipeline: "lit", color: [(texture: "reflection", load: Clear(0.1, 0.1, 0.1, 1.0))],
            depth: (texture: "reflection_depth"), draw: Objects(tags: ["solid"]),
            mirror_world: "mirror", mirror_lights: "mirror", overrides: (cull: Front), clip: (plane: "mirror", keep: Below),
            inputs: [Texture(binding: 10, texture: "sun_shadow"), Sampler(binding: 11, sampler: "shadow")]),"#;
    let textures = r#"(name: "reflection", format: Rgba8UnormSrgb), (name: "reflection_depth", format: Depth32Float),"#;
    let planes = r#"(name: "mirror", normal: (0.0, 1.0, 0.0), point: (0.0, 0.0, 0.0))"#;
    // The frame, and (as the output, so that its pass is not culled) the reflection.
    let text = graph("Directional(fit: Scene)", 1, textures, reflection);
    let render = |text: &str| {
        let g = common::temp_files(&[("g.ron", text), ("scene.ron", &scene(sun, 12.0, objects, camera, planes))]);
        common::render(ctx, &g.path, None, SIZE, 0.0).1
    };
    let frame = render(&text);
    let mirrored = render(&text.replace("output: \"frame\"", "output: \"reflection\""));
    // The cube's centre cast along the sun onto the wall's face (z = -2.9).
    let shadow = along_to_plane(Vec3::new(0.0, 2.5, -1.0), sun, Vec3::Z, -2.9);
    let lit = Vec3::new(2.5, shadow.y, -2.9);
    let at = |p: Vec3| pixel(eye, target, up, 60.0, SIZE, p);
    // The main pass: the shadow on the wall itself.
    assert!(lum(&frame, at(shadow)) < 0.6 * lum(&frame, at(lit)), "no shadow on the wall at {shadow}");
    // The reflection: mirrored across y = 0, the shadow lies at (x, -y, z) of the mirrored wall.
    let m = |p: Vec3| Vec3::new(p.x, -p.y, p.z);
    let (s, l) = (lum(&mirrored, at(m(shadow))), lum(&mirrored, at(m(lit))));
    assert!(l > 40.0, "the mirrored wall is not lit at {} ({l})", m(lit));
    // Unmirrored look-ups would find no caster between these points and the sun: no shadow.
    assert!(s < 0.6 * l, "no mirrored shadow at {} ({:?}): {s} against {l}", m(shadow), at(m(shadow)));
}

#[test]
fn the_plan_has_one_pass_per_cascade_and_face() {
    let c = common::compile(&common::repo().join("graphs/shadows.ron"), None);
    let names: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    for n in ["sun_shadow[cascade 0]", "sun_shadow[cascade 2]", "lamp_shadow[face +x]", "lamp_shadow[face -z]", "main"]
    {
        assert!(names.contains(&n), "{n} is not planned: {names:?}");
    }
    assert_eq!(names.len(), 3 + 6 + 1);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn render_dump_writes_every_shadow_layer_and_none_is_flat() {
    let _ = gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .args(["render", "--graph", "graphs/shadows.ron", "--size", "96x64", "--out"])
        .arg(dir.path().join("frame.png"))
        .arg("--dump")
        .arg(dir.path())
        .current_dir(common::repo())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let files =
        (0..3).map(|l| format!("sun_shadow.layer{l}.png")).chain((0..6).map(|l| format!("lamp_shadow.layer{l}.png")));
    for f in files {
        let img = image::open(dir.path().join(&f)).unwrap_or_else(|e| panic!("{f}: {e}")).to_rgba8();
        assert!(common::distinct_colors(&img) > 4, "{f} is flat");
    }
}
