//! The water technique itself, on small scenes built for each property: the reflection
//! mirrors, the refraction holds only what is below, the cull flip and the mirrored lights
//! matter, and time is periodic.

mod common;

use glam::Vec3;
use tidegraph::gpu::read_depth;
use tidegraph::scene::Camera;

const SIZE: (u32, u32) = (200, 120);

/// A scene with a water plane at y = 0, the given objects (all tagged "solid"), one light.
fn scene(objects: &str, light: &str, eye: (f32, f32, f32), target: (f32, f32, f32)) -> String {
    format!(
        r#"Scene(
    meshes: [(name: "water", shape: Plane(size: 30.0)), (name: "cube", shape: Cube(size: 1.0)), (name: "ball", shape: Sphere(radius: 1.0))],
    materials: [
        (name: "red", color: (1.0, 0.05, 0.05, 1.0), specular: 0.0),
        (name: "white", color: (0.9, 0.9, 0.9, 1.0), specular: 0.0),
        (name: "water"),
    ],
    objects: [
        (name: "water", mesh: "water", material: "water", tags: ["water"]),
        {objects}
    ],
    lights: [{light}],
    cameras: [(name: "main", eye: {eye:?}, target: {target:?}, fov_y: 50.0, near: 0.1, far: 60.0)],
    planes: [(name: "water", normal: (0.0, 1.0, 0.0), point: (0.0, 0.0, 0.0))],
)"#
    )
}

fn camera(eye: (f32, f32, f32), target: (f32, f32, f32)) -> Camera {
    Camera {
        name: "main".into(),
        eye: eye.into(),
        target: target.into(),
        up: Vec3::Y,
        fov_y: 50.0,
        near: 0.1,
        far: 60.0,
        jitter: 0,
        projection: Default::default(),
    }
}

/// Pixel position of a world point for a camera at an image size.
fn project(cam: &Camera, p: Vec3, size: (u32, u32)) -> (f32, f32) {
    let clip = cam.projection(size.0 as f32 / size.1 as f32) * cam.view() * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    ((ndc.x * 0.5 + 0.5) * size.0 as f32, (0.5 - ndc.y * 0.5) * size.1 as f32)
}

fn render(graph: &common::TempGraph, scene_text: &str) -> (tidegraph::Renderer, tidegraph::gpu::Image) {
    let ctx = common::gpu().unwrap();
    let s = common::temp_files(&[("scene.ron", scene_text)]);
    common::render(ctx, &graph.path, Some(&s.path), SIZE, 0.0)
}

const SUN: &str = "Directional(direction: (-0.3, -1.0, -0.4), intensity: 1.0)";
const EYE: (f32, f32, f32) = (0.0, 2.5, 8.0);
const TARGET: (f32, f32, f32) = (0.0, 0.0, 0.0);

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_object_above_the_water_appears_mirrored_in_the_reflection() {
    let ctx = gpu_or_skip!();
    let graph = common::shipped_variant("water.ron", &[]);
    let objects = r#"(name: "box", mesh: "cube", material: "red", translation: (0.0, 1.5, 0.0), tags: ["solid"]),"#;
    let (r, frame) = render(&graph, &scene(objects, SUN, EYE, TARGET));
    let reflection = common::texture(ctx, &r, "reflection");
    let cam = camera(EYE, TARGET);
    let (w, h) = reflection.dimensions();
    let in_reflection = common::red_pixels(&reflection);
    assert!(in_reflection.len() > 20, "no red in the reflection");
    let (rx, ry) = common::centroid(&in_reflection);
    let (ex, ey) = project(&cam, Vec3::new(0.0, -1.5, 0.0), (w, h));
    assert!(
        (rx - ex).abs() < w as f32 * 0.05 && (ry - ey).abs() < h as f32 * 0.06,
        "reflection at ({rx}, {ry}), mirror image projects to ({ex}, {ey})"
    );
    // In the frame the box itself stands above the waterline, its image below.
    let (_, fy) = common::centroid(&common::red_pixels(&frame));
    let (_, wy) = project(&cam, Vec3::ZERO, SIZE);
    assert!(fy < wy, "the box should be above the waterline on screen");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn nothing_above_the_water_reaches_the_refraction() {
    let ctx = gpu_or_skip!();
    let graph = common::shipped_variant("water.ron", &[]);
    let objects = r#"(name: "post", mesh: "cube", material: "red", translation: (0.0, 0.25, 0.0), scale: (1.0, 2.5, 1.0), tags: ["solid"]),
        (name: "floating", mesh: "ball", material: "red", translation: (2.5, 1.5, 0.0), scale: (0.5, 0.5, 0.5), tags: ["solid"]),"#;
    let (r, frame) = render(&graph, &scene(objects, SUN, EYE, TARGET));
    let refraction = common::texture(ctx, &r, "refraction");
    let cam = camera(EYE, TARGET);
    let red = common::red_pixels(&refraction);
    assert!(red.len() > 20, "the post's underwater part is missing from the refraction");
    // The clip keeps a little above the water (the bias, 0.08): nothing from 0.3 up may show.
    let (_, line) = project(&cam, Vec3::new(0.0, 0.3, 0.5), SIZE);
    let top = red.iter().map(|p| p.1).min().unwrap();
    assert!(top as f32 > line, "refraction has red up to row {top}, above the waterline row {line}");
    assert!(
        !red.iter().any(|p| p.0 as f32 > project(&cam, Vec3::new(1.8, 0.0, 0.0), SIZE).0),
        "the floating ball reached the refraction"
    );
    let frame_top = common::red_pixels(&frame).iter().map(|p| p.1).min().unwrap();
    assert!((frame_top as f32) < line - 10.0, "the frame should show the post well above the water");
}

/// Mean depth of the pixels of the reflection that something covers.
fn covered_depth(r: &tidegraph::Renderer) -> (usize, f32) {
    let ctx = common::gpu().unwrap();
    let d = read_depth(&ctx.device, &ctx.queue, r.texture("reflection_depth").unwrap()).unwrap();
    let covered: Vec<f32> = d.into_iter().filter(|&x| x < 1.0).collect();
    (covered.len(), covered.iter().sum::<f32>() / covered.len().max(1) as f32)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_cull_flip_matters() {
    gpu_or_skip!();
    let objects = r#"(name: "box", mesh: "cube", material: "red", translation: (0.0, 1.5, 0.0), rotation: (10.0, 30.0, 0.0), scale: (1.5, 1.5, 1.5), tags: ["solid"]),"#;
    let text = scene(objects, SUN, EYE, TARGET);
    let flipped = common::shipped_variant("water.ron", &[]);
    let unflipped = common::shipped_variant("water.ron", &[("overrides: (cull: Front),", "")]);
    let (a, _) = render(&flipped, &text);
    let (b, _) = render(&unflipped, &text);
    let (na, da) = covered_depth(&a);
    let (nb, db) = covered_depth(&b);
    assert!(na > 50 && nb > 50, "the box covers too little: {na}, {nb}");
    // A convex box covers the same pixels either way; with the right faces culled the visible
    // ones are the near faces, without the flip the far faces show through (inside out).
    assert!(da < db - 1e-4, "flipped depth {da} should be nearer than unflipped {db}");
}

/// Luminance of the upper and lower halves (on screen) of the white object in the reflection.
fn halves(r: &tidegraph::Renderer) -> (f32, f32) {
    let ctx = common::gpu().unwrap();
    let img = common::texture(ctx, r, "reflection");
    let object: Vec<(u32, u32, f32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| p[0].abs_diff(p[1]) < 12 && p[1].abs_diff(p[2]) < 12)
        .map(|(x, y, p)| (x, y, common::luminance(p)))
        .collect();
    assert!(object.len() > 50, "the ball is missing from the reflection");
    let (top, bottom) = (object.iter().map(|o| o.1).min().unwrap(), object.iter().map(|o| o.1).max().unwrap());
    let mid = (top + bottom) / 2;
    let mean = |f: &dyn Fn(u32) -> bool| {
        let v: Vec<f32> = object.iter().filter(|o| f(o.1)).map(|o| o.2).collect();
        v.iter().sum::<f32>() / v.len().max(1) as f32
    };
    (mean(&|y| y < mid), mean(&|y| y > mid))
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn mirrored_lights_light_the_reflected_top() {
    gpu_or_skip!();
    let eye = (0.0, 0.5, 7.0);
    let target = (0.0, 0.0, 0.0);
    let objects = r#"(name: "ball", mesh: "ball", material: "white", translation: (0.0, 1.6, 0.0), tags: ["solid"]),"#;
    let text = scene(objects, "Directional(direction: (0.0, -1.0, 0.0), intensity: 1.0)", eye, target);
    let mirrored = common::shipped_variant("water.ron", &[]);
    let unmirrored = common::shipped_variant("water.ron", &[("mirror_lights: \"$plane\",", "")]);
    let (a, _) = render(&mirrored, &text);
    let (b, _) = render(&unmirrored, &text);
    // Upside down in the reflection, the sunlit top of the ball is at the bottom of its image.
    let (upper, lower) = halves(&a);
    assert!(lower > upper + 10.0, "mirrored lights: lower half {lower} should outshine upper half {upper}");
    let (upper, lower) = halves(&b);
    assert!(upper > lower + 10.0, "without mirroring the wrong half is lit: upper {upper}, lower {lower}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn water_moves_with_time_and_repeats_every_period() {
    let ctx = gpu_or_skip!();
    let path = common::repo().join("graphs/water.ron");
    let at = |t: f32| common::render(ctx, &path, None, (160, 90), t).1;
    let (t0, t10, t40) = (at(0.0), at(10.0), at(40.0));
    assert!(t0 == t40, "the frame at t = period differs from t = 0");
    let changed = t0.pixels().zip(t10.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "only {changed} pixels changed between t = 0 and t = 10");
}
