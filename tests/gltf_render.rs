//! glTF scenes drawn on the adapter and checked by pixels, expectations computed here: a
//! normal map's lighting direction, base colour decoded from sRGB, alpha mask and blend, and
//! the shipped PBR graph on its scene and on the test files.

mod common;

use tidegraph::gpu::Image;

/// Lambert lighting through the material's normal map, with the first light's direction; the
/// base colour texture unlit otherwise. Written to a linear target, so values read back are
/// the shader's own.
const LAMBERT: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var<uniform> material: TgMaterial;
@group(1) @binding(2) var base_map: texture_2d<f32>;
@group(1) @binding(3) var base_sampler: sampler;
@group(1) @binding(4) var normal_map: texture_2d<f32>;
struct VsIn { @location(0) position: vec3f, @location(1) normal: vec3f, @location(2) tangent: vec4f, @location(3) uv: vec2f }
struct VsOut { @builtin(position) clip: vec4f, @location(0) normal: vec3f, @location(1) tangent: vec4f, @location(2) uv: vec2f }
@vertex fn vs_main(v: VsIn) -> VsOut {
    let w = object.world;
    return VsOut(frame.view_proj * w * vec4f(v.position, 1.0), (object.normal_world * vec4f(v.normal, 0.0)).xyz, vec4f((w * vec4f(v.tangent.xyz, 0.0)).xyz, v.tangent.w), v.uv);
}
@fragment fn fs_main(in: VsOut) -> @location(0) vec4f {
    let base = textureSample(base_map, base_sampler, in.uv);
    let t = textureSample(normal_map, base_sampler, in.uv).xyz * 2.0 - 1.0;
    let n = normalize(in.normal);
    let tg = normalize(in.tangent.xyz);
    let b = cross(n, tg) * in.tangent.w;
    let mapped = normalize(tg * t.x + b * t.y + n * t.z);
    return vec4f(base.rgb * max(dot(mapped, frame.lights[0].position.xyz), 0.0), 1.0);
}
"#;

fn lambert_scene(light_dir: &str) -> common::TempGraph {
    let scene = format!(
        r#"Scene(
    models: [(name: "quad", file: "{{repo}}/tests/gltf/normal_quad.glb")],
    lights: [Directional(direction: {light_dir})],
    cameras: [(name: "top", eye: (0.0, 4.0, 0.0), target: (0.0, 0.0, 0.0), up: (0.0, 0.0, -1.0), fov_y: 40.0)],
)"#
    );
    let graph = r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(32, 32)), (name: "depth", format: Depth32Float, size: Fixed(32, 32))],
    samplers: [(name: "near", filter: Nearest, address: Repeat)],
    pipelines: [Render(name: "lambert", shader: "lambert.wgsl", depth: (format: Depth32Float),
        vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: Normal, location: 1), (semantic: Tangent, location: 2), (semantic: Uv0, location: 3)]),
        targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object],
        material: [Factors(binding: 1), Texture(binding: 2, slot: "base_color"), Sampler(binding: 3, sampler: "near"), Texture(binding: 4, slot: "normal")])],
    passes: [Render(name: "draw", pipeline: "lambert", color: [(texture: "frame", load: Clear(0.0, 0.0, 1.0, 1.0))], depth: (texture: "depth"), draw: Objects())],
)"#;
    common::temp_files(&[("graph.ron", graph), ("scene.ron", &scene), ("lambert.wgsl", LAMBERT)])
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_normal_map_tilts_the_lighting_towards_its_tangent() {
    let ctx = gpu_or_skip!();
    // The quad faces +y; u runs along +x, so the map's normal, tilted 30 degrees towards +u,
    // is (sin 30, cos 30, 0) in the world. Light coming from +x (travelling towards -x) and
    // from -x, both 45 degrees up.
    let mapped = glam::Vec3::new(0.5, 0.866_025_4, 0.0);
    let albedo = srgb_to_linear(200.0 / 255.0);
    for (dir, towards) in
        [("(-1.0, -1.0, 0.0)", glam::Vec3::new(1.0, 1.0, 0.0)), ("(1.0, -1.0, 0.0)", glam::Vec3::new(-1.0, 1.0, 0.0))]
    {
        let g = lambert_scene(dir);
        let (_, img) = common::render(ctx, &g.path, None, (32, 32), 0.0);
        let expected = (albedo * mapped.dot(towards.normalize()).max(0.0) * 255.0).round();
        let p = img.get_pixel(16, 16);
        assert!((f32::from(p[0]) - expected).abs() <= 3.0 && p[0] == p[1], "light {dir}: {p:?}, expected {expected}");
    }
}

/// Base colour times its texture, alpha as the material says: mask cuts, blend blends.
const UNLIT: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(1) var<uniform> material: TgMaterial;
@group(1) @binding(2) var base_map: texture_2d<f32>;
@group(1) @binding(3) var base_sampler: sampler;
struct VsOut { @builtin(position) clip: vec4f, @location(0) uv: vec2f }
@vertex fn vs_main(@location(0) position: vec3f, @location(3) uv: vec2f) -> VsOut {
    return VsOut(frame.view_proj * object.world * vec4f(position, 1.0), uv);
}
@fragment fn fs_main(in: VsOut) -> @location(0) vec4f {
    let c = material.base_color * textureSample(base_map, base_sampler, tg_material_uv(material.textures[0], in.uv, in.uv));
    if material.alpha.y == 1.0 && c.a < material.alpha.x { discard; }
    return vec4f(c.rgb, select(1.0, c.a, material.alpha.y == 2.0));
}
"#;

fn alpha_graph(blended: bool) -> common::TempGraph {
    let blend_pass = if blended {
        r#"Render(name: "blended", pipeline: "blend", color: [(texture: "frame", load: Load)], depth: (texture: "depth", load: Load), draw: Objects(alpha: [Blend])),"#
    } else {
        ""
    };
    let graph = format!(
        r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(64, 64)), (name: "depth", format: Depth32Float, size: Fixed(64, 64))],
    pipelines: [
        Render(name: "solid", shader: "unlit.wgsl", cull: None, depth: (format: Depth32Float),
            vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: Uv0, location: 3)]),
            targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object],
            material: [Factors(binding: 1), Texture(binding: 2, slot: "base_color"), TextureSampler(binding: 3, slot: "base_color")]),
        Render(name: "blend", shader: "unlit.wgsl", cull: None, depth: (format: Depth32Float, write: false),
            vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: Uv0, location: 3)]),
            targets: [(format: Rgba8Unorm, blend: Alpha)], uniforms: [Frame, Object],
            material: [Factors(binding: 1), Texture(binding: 2, slot: "base_color"), TextureSampler(binding: 3, slot: "base_color")]),
    ],
    passes: [
        Render(name: "opaque", pipeline: "solid", color: [(texture: "frame", load: Clear(0.0, 0.0, 0.0, 1.0))], depth: (texture: "depth"), draw: Objects(alpha: [Opaque, Mask])),
        {blend_pass}
    ],
)"#
    );
    let scene = r#"Scene(
    models: [(name: "a", file: "{repo}/tests/gltf/alpha.gltf")],
    cameras: [(name: "front", eye: (0.0, 0.0, 5.0), target: (0.0, 0.0, 0.0), fov_y: 40.0)],
)"#;
    common::temp_files(&[("graph.ron", &graph), ("scene.ron", scene), ("unlit.wgsl", UNLIT)])
}

fn rgb(img: &Image, x: u32, y: u32) -> [i32; 3] {
    let p = img.get_pixel(x, y);
    [p[0] as i32, p[1] as i32, p[2] as i32]
}

fn close(a: [i32; 3], b: [f32; 3]) -> bool {
    a.iter().zip(b).all(|(&x, y)| (x as f32 - y * 255.0).abs() <= 3.0)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn alpha_mask_cuts_and_blended_objects_blend_over_the_rest() {
    let ctx = gpu_or_skip!();
    // The masked quad's texture is transparent on its left half (u < 0.5): cut there, green
    // (0.1, 0.9, 0.1) on the right. The blue glass (0.1, 0.2, 1.0, alpha 0.5) lies in front.
    let (_, solid) = common::render(ctx, &alpha_graph(false).path, None, (64, 64), 0.0);
    let (_, both) = common::render(ctx, &alpha_graph(true).path, None, (64, 64), 0.0);
    let (left, right, y) = (32 - 8, 32 + 8, 32);
    assert!(close(rgb(&solid, left, y), [0.0, 0.0, 0.0]), "cut out: {:?}", rgb(&solid, left, y));
    assert!(close(rgb(&solid, right, y), [0.1, 0.9, 0.1]), "kept: {:?}", rgb(&solid, right, y));
    // Straight alpha over what is there.
    assert!(close(rgb(&both, left, y), [0.05, 0.1, 0.5]), "glass over nothing: {:?}", rgb(&both, left, y));
    assert!(close(rgb(&both, right, y), [0.1, 0.55, 0.55]), "glass over green: {:?}", rgb(&both, right, y));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_pbr_graph_draws_its_scene_and_any_test_file() {
    let ctx = gpu_or_skip!();
    let graph = common::repo().join("graphs/pbr.ron");
    let (_, img) = common::render(ctx, &graph, None, (160, 90), 0.0);
    // The red sphere (second from the left, in the upper middle): clearly red pixels there
    // (red well above green and blue: the environment's light and its reflection of the sky
    // lighten the sphere, so not twice them as `red_pixels` asks).
    let red: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| {
            p[0] > 110 && i32::from(p[0]) > i32::from(p[1]) + 50 && i32::from(p[0]) > i32::from(p[2]) + 50
        })
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(red.len() > 100, "{} red pixels", red.len());
    let (cx, cy) = common::centroid(&red);
    assert!((40.0..80.0).contains(&cx) && (20.0..55.0).contains(&cy), "red at ({cx}, {cy})");
    for file in ["tests/gltf/hierarchy.gltf", "tests/gltf/normal_quad.glb", "tests/gltf/alpha.gltf"] {
        let (_, img) = common::render(ctx, &graph, Some(&common::repo().join(file)), (64, 64), 0.0);
        let clear = img.get_pixel(0, 0);
        let drawn = img.pixels().filter(|p| *p != clear).count();
        assert!(drawn > 64 * 64 / 20, "{file}: only {drawn} pixels show the model");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn blended_objects_are_drawn_farthest_first_whatever_their_order_in_the_scene() {
    let ctx = gpu_or_skip!();
    // The near green square comes first in the file, the far red one second.
    let scene = r#"Scene(
    meshes: [(name: "square", shape: Plane(size: 2.0))],
    materials: [
        (name: "green", color: (0.0, 1.0, 0.0, 0.5), alpha: Blend),
        (name: "red", color: (1.0, 0.0, 0.0, 0.5), alpha: Blend),
    ],
    objects: [
        (name: "near", mesh: "square", material: "green", translation: (0.0, 0.0, 1.0), rotation: (90.0, 0.0, 0.0)),
        (name: "far", mesh: "square", material: "red", rotation: (90.0, 0.0, 0.0)),
    ],
    cameras: [(name: "front", eye: (0.0, 0.0, 5.0), target: (0.0, 0.0, 0.0), fov_y: 40.0)],
)"#;
    let g = alpha_graph(true);
    std::fs::write(g.dir.path().join("scene.ron"), scene).unwrap();
    let (_, img) = common::render(ctx, &g.path, None, (64, 64), 0.0);
    // Red over black, then green over that.
    assert!(close(rgb(&img, 32, 32), [0.25, 0.5, 0.0]), "{:?}", rgb(&img, 32, 32));
}
