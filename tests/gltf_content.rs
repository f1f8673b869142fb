//! glTF as the reference viewers render it, on the generated set under `tests/gltf/content/`
//! (`examples/content_models/`): each file isolates one rule, and each test computes the
//! pixels it expects from how the file is built, or compares two files that must look alike
//! (a mirrored model against its twin mirrored here, generated tangents against a file's own).

mod common;

use std::path::PathBuf;

use tidegraph::desc::Semantic;
use tidegraph::diag::Code;
use tidegraph::gpu::Image;
use tidegraph::Settings;

fn content(file: &str) -> PathBuf {
    common::repo().join("tests/gltf/content").join(file)
}

fn pbr(file: &str, size: (u32, u32)) -> Image {
    pbr_with(file, size, &Settings::none())
}

/// graphs/pbr.ron with options set.
fn pbr_with(file: &str, size: (u32, u32), settings: &Settings) -> Image {
    let ctx = common::gpu().expect("gpu");
    let c = tidegraph::compile_with(&common::repo().join("graphs/pbr.ron"), Some(&content(file)), settings)
        .unwrap_or_else(|e| panic!("{e}"));
    common::render_with(ctx, c, size, 0.0, Default::default()).1
}

/// Mean absolute difference per channel (0..255) over the colour channels, and the share of
/// pixels differing by more than `tolerance` in any channel.
fn difference(a: &Image, b: &Image, tolerance: u8) -> (f32, f32) {
    assert_eq!(a.dimensions(), b.dimensions());
    let (mut sum, mut off) = (0u64, 0usize);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        sum += (0..3).map(|c| u64::from(p[c].abs_diff(q[c]))).sum::<u64>();
        off += usize::from(d > tolerance);
    }
    let n = (a.width() * a.height()) as f32;
    (sum as f32 / (3.0 * n), off as f32 / n)
}

fn write_for_looking(name: &str, img: &Image) {
    let dir = std::env::temp_dir().join("tidegraph_gltf_content");
    std::fs::create_dir_all(&dir).unwrap();
    img.save(dir.join(name)).unwrap();
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn generated_tangents_light_a_normal_mapped_sphere_as_the_files_own_do() {
    let _ = gpu_or_skip!();
    // The map tilts every normal 35 degrees towards the image's top (the north pole); the
    // file's tangents are the sphere's analytic ones, in glTF's convention.
    let own = pbr("tangents_file.glb", (64, 64));
    let generated = pbr("tangents_generated.glb", (64, 64));
    let inverted = pbr("tangents_inverted.glb", (64, 64));
    write_for_looking("tangents.png", &generated);
    let (same, same_off) = difference(&own, &generated, 6);
    let (apart, _) = difference(&inverted, &generated, 6);
    assert!(same < 0.5 && same_off < 0.01, "generated vs the file's own: mean {same}, {same_off} of pixels off");
    // A frame with the bitangent the other way tilts the normals south: the sun from above
    // lights the sphere far less. The comparison tells the two apart.
    assert!(apart > 8.0, "generated vs inverted: mean {apart}");
}

/// Lambert through the normal map with the material's base colour texture, as
/// tests/gltf_render.rs's, to a linear target.
const LAMBERT: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var base_map: texture_2d<f32>;
@group(1) @binding(2) var near: sampler;
@group(1) @binding(3) var normal_map: texture_2d<f32>;
struct VsIn { @location(0) position: vec3f, @location(1) normal: vec3f, @location(2) tangent: vec4f, @location(3) uv: vec2f }
struct VsOut { @builtin(position) clip: vec4f, @location(0) normal: vec3f, @location(1) tangent: vec4f, @location(2) uv: vec2f }
@vertex fn vs_main(v: VsIn) -> VsOut {
    let w = object.world;
    return VsOut(frame.view_proj * w * vec4f(v.position, 1.0), (object.normal_world * vec4f(v.normal, 0.0)).xyz, vec4f((w * vec4f(v.tangent.xyz, 0.0)).xyz, v.tangent.w), v.uv);
}
@fragment fn fs_main(in: VsOut) -> @location(0) vec4f {
    let base = textureSample(base_map, near, in.uv);
    let t = textureSample(normal_map, near, in.uv).xyz * 2.0 - 1.0;
    let n = normalize(in.normal);
    let tg = normalize(in.tangent.xyz - n * dot(n, in.tangent.xyz));
    let b = cross(n, tg) * in.tangent.w;
    let mapped = normalize(tg * t.x + b * t.y + n * t.z);
    return vec4f(base.rgb * max(dot(mapped, frame.lights[0].position.xyz), 0.0), 1.0);
}
"#;

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_mirrored_uv_layout_keeps_each_halfs_own_tangent_frame() {
    let ctx = gpu_or_skip!();
    let scene = r#"Scene(
    models: [(name: "quad", file: "{repo}/tests/gltf/content/mirrored_uv.glb")],
    lights: [Directional(direction: (-1.0, -1.0, 0.0))],
    cameras: [(name: "top", eye: (0.0, 4.0, 0.0), target: (0.0, 0.0, 0.0), up: (0.0, 0.0, -1.0), fov_y: 30.0)],
)"#;
    let graph = r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(64, 64)), (name: "depth", format: Depth32Float, size: Fixed(64, 64))],
    samplers: [(name: "near", filter: Nearest)],
    pipelines: [Render(name: "lambert", shader: "lambert.wgsl", depth: (format: Depth32Float),
        vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: Normal, location: 1), (semantic: Tangent, location: 2), (semantic: Uv0, location: 3)]),
        targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object],
        material: [Texture(binding: 1, slot: "base_color"), Sampler(binding: 2, sampler: "near"), Texture(binding: 3, slot: "normal")])],
    passes: [Render(name: "draw", pipeline: "lambert", color: [(texture: "frame", load: Clear(0.0, 0.0, 1.0, 1.0))], depth: (texture: "depth"), draw: Objects())],
)"#;
    let g = common::temp_files(&[("graph.ron", graph), ("scene.ron", scene), ("lambert.wgsl", LAMBERT)]);
    let (r, img) = common::render(ctx, &g.path, None, (64, 64), 0.0);
    write_for_looking("mirrored_uv.png", &img);
    let mesh = &r.compiled().scene.meshes[0];
    assert_eq!(mesh.vertices.len(), 8, "the seam's two vertices are split, one per side");
    // The map tilts 30 degrees towards +u: towards +x on the right half, -x on the left
    // (u = |x|). The light comes from +x, 45 degrees up.
    let albedo = srgb_to_linear(200.0 / 255.0);
    let towards = glam::Vec3::new(1.0, 1.0, 0.0).normalize();
    let expect = |sx: f32| (albedo * glam::Vec3::new(0.5 * sx, 0.866_025_4, 0.0).dot(towards) * 255.0).round();
    // The quad spans x -1..1 at 4 units under a 30-degree camera: about 30 pixels per unit.
    // Columns a pixel and a quarter unit either side of the seam, and near each end.
    for (x, side) in [(33, 1.0), (40, 1.0), (55, 1.0), (30, -1.0), (23, -1.0), (8, -1.0)] {
        let p = img.get_pixel(x, 32);
        let e = expect(side);
        assert!((f32::from(p[0]) - e).abs() <= 3.0, "column {x} (side {side}): {p:?}, expected {e}");
    }
}

/// The picture mirrored left to right.
fn mirrored(img: &Image) -> Image {
    image::imageops::flip_horizontal(img)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_node_scaled_by_minus_one_draws_its_twin_mirrored_in_every_path() {
    let ctx = gpu_or_skip!();
    // The camera and the sun lie in the x = 0 plane, and the procedural sky is the same
    // mirrored (its glow follows the sun): the mirrored model's picture is the twin's,
    // mirrored. Inside out, its far faces would show instead.
    let size = (96, 72);
    let sky = Settings::none().set("environment", "sky");
    let (twin, scaled) = (pbr_with("mirror_twin.gltf", size, &sky), pbr_with("mirror_scaled.gltf", size, &sky));
    write_for_looking("mirror_scaled.png", &scaled);
    let (mean, off) = difference(&mirrored(&twin), &scaled, 12);
    assert!(mean < 1.0 && off < 0.01, "pbr.ron: mean {mean}, {off} of pixels off");
    assert!(difference(&twin, &scaled, 12).0 > 2.0, "the model is asymmetric: mirroring shows");
    // Culled back faces, per object, per batch (instanced) and indirect (GPU-driven).
    let culling = common::repo().join("graphs/gpu_culling.ron");
    for selection in ["cpu", "instanced", "gpu"] {
        let draw = |file: &str| {
            let s = Settings::none().set("selection", selection);
            let c = tidegraph::compile_with(&culling, Some(&content(file)), &s).unwrap_or_else(|e| panic!("{e}"));
            common::render_with(ctx, c, size, 0.0, Default::default()).1
        };
        let (twin, scaled) = (draw("mirror_twin.gltf"), draw("mirror_scaled.gltf"));
        let (mean, off) = difference(&mirrored(&twin), &scaled, 12);
        assert!(mean < 1.0 && off < 0.01, "gpu_culling.ron, selection={selection}: mean {mean}, {off} off");
    }
}

/// Pixels clearly brighter than the clear colour.
fn lit_columns_and_rows(img: &Image, x: std::ops::Range<u32>) -> (u32, u32) {
    let lit = |px: &image::Rgba<u8>| px[0] > 200 && px[1] > 200 && px[2] > 200;
    let rows = (0..img.height()).filter(|&y| x.clone().any(|xx| lit(img.get_pixel(xx, y)))).count() as u32;
    let cols = x.filter(|&xx| (0..img.height()).any(|y| lit(img.get_pixel(xx, y)))).count() as u32;
    (cols, rows)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn morph_weights_shape_the_mesh_the_mesh_default_and_a_nodes_own() {
    let ctx = gpu_or_skip!();
    // Flat white, 64x64 over 4x4 units: 16 pixels a unit. The left quad is at its mesh's
    // weight 1 (two units tall), the right at its node's weight 0 (one unit).
    let scene = format!(
        r#"Scene(models: [(name: "m", file: "{}")], cameras: [(name: "eye", eye: (0.0, 0.0, 5.0), target: (0.0, 0.0, 0.0), projection: OrthographicBox(left: -2.0, right: 2.0, bottom: -2.0, top: 2.0))])"#,
        content("morph.gltf").display()
    );
    let graph = common::draw_graph("flat.wgsl", (64, 64), "Clear(0.0, 0.0, 0.0, 1.0)", "Objects()");
    let g = common::temp_files(&[("graph.ron", &graph), ("scene.ron", &scene), ("flat.wgsl", common::FLAT_WGSL)]);
    let (_, img) = common::render(ctx, &g.path, None, (64, 64), 0.0);
    let (w_tall, h_tall) = lit_columns_and_rows(&img, 0..32);
    let (w_short, h_short) = lit_columns_and_rows(&img, 32..64);
    assert!((15..=17).contains(&w_tall) && (15..=17).contains(&w_short), "widths {w_tall}, {w_short}");
    assert!((31..=33).contains(&h_tall), "the mesh's default weight: {h_tall} rows");
    assert!((15..=17).contains(&h_short), "the node's own weight: {h_short} rows");
}

/// Lines and points in white, from the primitive's positions.
const WHITE: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@vertex fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(1.0); }
"#;

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn points_and_lines_are_drawn_by_their_topology_and_said_where_nothing_draws_them() {
    let ctx = gpu_or_skip!();
    // Alone, or under a triangle graph, the file's line loop and points are warned about at
    // their primitives' modes; the triangle is drawn.
    let warnings = tidegraph::check_file(&content("modes.gltf")).unwrap_or_else(|e| panic!("{e}"));
    let at: Vec<String> =
        warnings.warnings().filter(|d| d.code == Code::GltfNotDrawn).map(|d| d.notes.join(" ")).collect();
    assert_eq!(at.len(), 2, "{warnings}");
    assert!(at[0].contains("meshes[0].primitives[1].mode") && at[1].contains("meshes[0].primitives[2].mode"), "{at:?}");
    let pbr = tidegraph::compile(&common::repo().join("graphs/pbr.ron"), Some(&content("modes.gltf"))).unwrap();
    assert_eq!(pbr.warnings.warnings().filter(|d| d.code == Code::GltfNotDrawn).count(), 2, "{}", pbr.warnings);
    // A line pass and a point pass draw them: 64x64 pixels over 4x4 units.
    let scene = format!(
        r#"Scene(models: [(name: "m", file: "{}")], cameras: [(name: "eye", eye: (0.0, 0.0, 5.0), target: (0.0, 0.0, 0.0), projection: OrthographicBox(left: -2.0, right: 2.0, bottom: -2.0, top: 2.0))])"#,
        content("modes.gltf").display()
    );
    let pipeline = |name: &str, topology: &str| {
        format!(
            r#"Render(name: "{name}", shader: "white.wgsl", topology: {topology}, cull: None, vertex_layout: Attributes([(semantic: Position, location: 0)]), targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object])"#
        )
    };
    let graph = format!(
        r#"Graph(scene: "scene.ron", output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(64, 64))],
    pipelines: [{}, {}],
    passes: [
        Render(name: "lines", pipeline: "lines", color: [(texture: "frame", load: Clear(0.0, 0.0, 0.0, 1.0))], draw: Objects()),
        Render(name: "points", pipeline: "points", color: [(texture: "frame", load: Load)], draw: Objects(), after: ["lines"]),
    ])"#,
        pipeline("lines", "LineList"),
        pipeline("points", "PointList")
    );
    let g = common::temp_files(&[("graph.ron", &graph), ("scene.ron", &scene), ("white.wgsl", WHITE)]);
    let c = common::compile(&g.path, None);
    assert_eq!(c.warnings.warnings().filter(|d| d.code == Code::GltfNotDrawn).count(), 0, "{}", c.warnings);
    let (_, img) = common::render_with(ctx, c, (64, 64), 0.0, Default::default());
    let white = |x: u32, y: u32| img.get_pixel(x, y)[0] > 200;
    // The loop's square, x and y 24..40 (units -0.5..0.5): its edges are drawn, its inside
    // is not (a line pipeline draws the loop's segments, the closing one too).
    let edge_pixels = (26..38).filter(|&i| (23..=25).any(|x| white(x, i)) && (39..=41).any(|x| white(x, i))).count();
    assert!(edge_pixels >= 10, "left and right edges: {edge_pixels} rows");
    let top = (26..38).filter(|&i| (23..=25).any(|y| white(i, y)) && (39..=41).any(|y| white(i, y))).count();
    assert!(top >= 10, "top and bottom edges (the closing segment included): {top} columns");
    assert!(!(28..36).any(|x| (28..36).any(|y| white(x, y))), "the square's inside");
    // The four points at (1.25..1.75, -0.25..0.25): pixels 52 and 60, 28 and 36.
    for (x, y) in [(52, 28), (60, 28), (60, 36), (52, 36)] {
        let near = (x - 1..=x).any(|xx| (y - 1..=y).any(|yy| white(xx, yy)));
        assert!(near, "a point at ({x}, {y})");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn unlit_materials_show_their_base_colour_whatever_the_light() {
    let _ = gpu_or_skip!();
    let img = pbr("unlit.gltf", (32, 32));
    // Linear (0.2, 0.6, 0.9) into an sRGB target.
    let encode = |c: f32| {
        let s = if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
        s * 255.0
    };
    let p = img.get_pixel(16, 16);
    for (k, c) in [0.2f32, 0.6, 0.9].into_iter().enumerate() {
        assert!((f32::from(p[k]) - encode(c)).abs() <= 2.0, "{p:?}");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_quantized_cube_draws_as_its_float_twin() {
    let _ = gpu_or_skip!();
    let (q, f) = (pbr("quantized.gltf", (64, 48)), pbr("quantized_twin.gltf", (64, 48)));
    let (mean, off) = difference(&q, &f, 4);
    assert!(mean < 0.5 && off < 0.01, "mean {mean}, {off} of pixels off");
    let clear = *q.get_pixel(0, 0);
    assert!(q.pixels().filter(|p| **p != clear).count() > 300, "the cube is drawn");
}

#[test]
fn quantized_attributes_read_to_the_float_values() {
    let q = tidegraph::gltf::load_model(&content("quantized.gltf")).unwrap_or_else(|e| panic!("{e}"));
    let f = tidegraph::gltf::load_model(&content("quantized_twin.gltf")).unwrap_or_else(|e| panic!("{e}"));
    let (mq, mf) = (&q.meshes[0], &f.meshes[0]);
    assert_eq!(mq.vertices.len(), mf.vertices.len());
    let wq = q.objects[0].world;
    for (a, b) in mq.vertices.iter().zip(&mf.vertices) {
        let pa = wq.transform_point3(glam::Vec3::from(a.position));
        assert!((pa - glam::Vec3::from(b.position)).abs().max_element() < 1e-4, "{pa} {:?}", b.position);
        assert!((glam::Vec3::from(a.normal) - glam::Vec3::from(b.normal)).abs().max_element() < 1e-3);
        assert_eq!(a.uv, b.uv);
    }
    assert!(mq.has(Semantic::Uv0));
}

#[test]
fn a_draco_file_is_refused_for_its_extension_alone() {
    // Draco's accessors have no buffer views, which glTF allows: the one error is the
    // extension, and it comes first.
    let e = tidegraph::check_file(&common::repo().join("tests/bad/gltf_draco.gltf")).unwrap_err();
    let errors: Vec<_> = e.0.iter().filter(|d| !d.code.is_warning()).collect();
    assert_eq!(errors.len(), 1, "{e}");
    assert_eq!(errors[0].code, Code::GltfUnsupported);
    assert!(errors[0].message.contains("KHR_draco_mesh_compression"), "{e}");
}

/// A flat white draw of a glTF scene at `time`, 64x64, through the file's own camera.
fn flat(file: &str, time: f32) -> Image {
    let ctx = common::gpu().expect("gpu");
    let graph = common::draw_graph("flat.wgsl", (64, 64), "Clear(0.0, 0.0, 0.0, 1.0)", "Objects()");
    let g = common::temp_files(&[("graph.ron", &graph), ("flat.wgsl", common::FLAT_WGSL)]);
    common::render(ctx, &g.path, Some(&content(file)), (64, 64), time).1
}

/// Whether the pixel showing world point (x, y) of the z = 0 plane is drawn, under an
/// orthographic camera on the z axis at height `eye_y` with half extents `half`.
fn drawn_at(img: &Image, (x, y): (f32, f32), eye_y: f32, half: f32) -> bool {
    let px = ((x / half * 0.5 + 0.5) * img.width() as f32) as u32;
    let py = ((0.5 - (y - eye_y) / half * 0.5) * img.height() as f32) as u32;
    img.get_pixel(px, py)[0] > 200
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_skinned_bar_bends_where_its_animated_joint_turns_it() {
    let _ = gpu_or_skip!();
    // The bar (0.4 wide, 0 to 2 tall) follows `lower` below y = 0.7 and `upper` (at y = 1)
    // above 1.3; `upper` turns about z by 90 degrees a second. Its mesh's node is moved 5
    // along x, which skinning ignores. The camera: on z at y = 1, half extents 2.5.
    let upper_point = |turn: f32, along: f32| {
        let q = glam::Quat::from_rotation_z(turn.to_radians());
        let p = q * glam::Vec3::new(0.0, along, 0.0) + glam::Vec3::Y;
        (p.x, p.y)
    };
    for (time, turn) in [(0.0, 0.0), (0.5, 45.0), (0.75, 67.5)] {
        let img = flat("skinned.gltf", time);
        let at = |p: (f32, f32)| drawn_at(&img, p, 1.0, 2.5);
        assert!(at((0.0, 0.3)), "t = {time}: the lower half stands at the origin");
        // The upper half's middle and tip, where `upper` has turned them.
        for along in [0.6, 0.9] {
            assert!(at(upper_point(turn, along)), "t = {time}: the upper half at {:?}", upper_point(turn, along));
        }
        if turn > 0.0 {
            assert!(!at(upper_point(0.0, 0.9)), "t = {time}: the upper half has left the upright");
        }
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn animated_morph_weights_reshape_the_mesh_every_frame() {
    let _ = gpu_or_skip!();
    // One unit tall at weight 0, two at 1; the weight runs from 0 to 1 over a second. The
    // quad's foot is at y = -1; the camera's half extents are 2 (16 pixels a unit).
    for (time, tall) in [(0.0, 1.0), (0.25, 1.25), (0.75, 1.75)] {
        let img = flat("morph_animated.gltf", time);
        let (_, rows) = lit_columns_and_rows(&img, 0..64);
        let expected = (tall * 16.0f32).round() as u32;
        assert!(rows.abs_diff(expected) <= 1, "t = {time}: {rows} rows, expected {expected}");
    }
}

#[test]
fn a_skin_that_nothing_animates_is_posed_once_at_load() {
    // skinned.gltf without its animation, `upper` turned 90 degrees at rest: the upper
    // vertices are posed on the CPU (no deformer), the lower ones stay.
    let text = std::fs::read_to_string(content("skinned.gltf")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("animations");
    let s = std::f32::consts::FRAC_PI_4.sin();
    v["nodes"][1]["rotation"] = serde_json::json!([0.0, 0.0, s, s]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("still.gltf");
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let m = tidegraph::gltf::load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(m.deformers.is_empty());
    let mesh = &m.meshes[m.objects[0].mesh];
    let turn = glam::Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    // The rows at y 0 and 0.5 follow `lower`; the top row (y 2) is `upper`'s alone.
    for (i, vert) in mesh.vertices.iter().enumerate() {
        let rest = glam::Vec3::new(if i % 2 == 0 { -0.2 } else { 0.2 }, [0.0, 0.5, 0.9, 1.1, 1.5, 2.0][i / 2], 0.0);
        let expected = match i / 2 {
            0 | 1 => rest,
            4 | 5 => turn * (rest - glam::Vec3::Y) + glam::Vec3::Y,
            _ => continue,
        };
        assert!(
            (glam::Vec3::from(vert.position) - expected).length() < 1e-4,
            "vertex {i}: {:?}, expected {expected}",
            vert.position
        );
    }
    assert_eq!(m.objects[0].world, glam::Mat4::IDENTITY, "the mesh's node transform is ignored");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_folder_of_models_becomes_one_labelled_sheet_its_failures_marked() {
    let ctx = gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(content("unlit.gltf"), dir.path().join("a_unlit.gltf")).unwrap();
    std::fs::write(dir.path().join("b_broken.gltf"), "{ not json").unwrap();
    std::fs::write(dir.path().join("c_notes.txt"), "not a model").unwrap();
    let graph = common::repo().join("graphs/pbr.ron");
    let tile = (32, 32);
    let broken =
        tidegraph::model_sheet::model_tile(ctx, &graph, &dir.path().join("b_broken.gltf"), tile, &Settings::none());
    assert_eq!(broken.0, "b_broken.gltf: E0110", "the failing tile names the first error's code");
    let (sheet, count) = tidegraph::model_sheet::model_sheet(ctx, &graph, dir.path(), tile, &Settings::none()).unwrap();
    assert_eq!(count, 2, "the two glTF files, not the text file");
    // Two tiles of 32x32 in a row, 4 pixels apart, each with a 9-pixel label beneath.
    assert_eq!(sheet.dimensions(), (4 + 2 * 36, 4 + 32 + 9 + 4));
    write_for_looking("sheet.png", &sheet);
    let (a, b) =
        (tidegraph::contact_sheet::tile_origin_with(0, tile), tidegraph::contact_sheet::tile_origin_with(1, tile));
    // The unlit square shows its base colour at its tile's centre; the broken file is dark red.
    let p = sheet.get_pixel(a.0 + 16, a.1 + 16);
    assert!(p[2] > 200 && p[1] > 140 && p[0] < 140, "unlit tile {p:?}");
    assert_eq!(sheet.get_pixel(b.0 + 16, b.1 + 16).0, [90, 16, 16, 255]);
    // Each tile has its label: light ink in the rows beneath it.
    for (x0, y0) in [a, b] {
        let ink = (x0..x0 + 32).flat_map(|x| (y0 + 33..y0 + 41).map(move |y| (x, y)));
        assert!(ink.filter(|&(x, y)| sheet.get_pixel(x, y)[0] > 200).count() > 10, "label under ({x0}, {y0})");
    }
}
