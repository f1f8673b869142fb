//! Cameras and the part of the target a pass draws into, by pixels on the adapter with
//! expectations computed here: an orthographic camera keeps an object's size whatever its
//! distance (a perspective one does not), a camera that looks along a direction sees what one
//! looking at the same point sees, motion through `prev_view_proj` is right under an
//! orthographic camera that moves, and viewports and scissors confine drawing.

mod common;

use tidegraph::gpu::{Image, RenderOptions, Renderer};
use tidegraph::headless::render_frame;
use tidegraph::Frame;

const SIZE: (u32, u32) = (64, 64);

/// The screen-space movement of each object's origin since last frame, from this frame's and
/// last frame's view-projection: 0.5 + d in red and green (NDC units).
const SCREEN_MOTION: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@vertex fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}
@fragment fn fs_main() -> @location(0) vec4f {
    let now = frame.view_proj * object.world * vec4f(0.0, 0.0, 0.0, 1.0);
    let before = frame.prev_view_proj * object.prev_world * vec4f(0.0, 0.0, 0.0, 1.0);
    let d = now.xy / now.w - before.xy / before.w;
    return vec4f(0.5 + d, frame.time.w, 1.0);
}
"#;

/// The one-pass graph drawing the scene's objects with `shader`, `pass_extra` appended to the pass.
fn graph(shader: &str, pass_extra: &str, clear: &str) -> String {
    common::draw_graph(shader, SIZE, clear, &format!("Objects(){pass_extra}"))
}

fn files(shader: &str, scene: &str, pass_extra: &str) -> common::TempGraph {
    let text = if shader == "motion.wgsl" { SCREEN_MOTION } else { common::FLAT_WGSL };
    let g = graph(shader, pass_extra, "Clear(0.0, 0.0, 0.0, 1.0)");
    common::temp_files(&[("graph.ron", &g), ("scene.ron", scene), (shader, text)])
}

/// A red cube of edge 1 at `z`, seen from (0, 0, 10) with `camera` fields.
fn cube_scene(z: f32, camera: &str) -> String {
    format!(
        r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 1.0))],
    materials: [(name: "red", color: (1.0, 0.0, 0.0, 1.0))],
    objects: [(name: "cube", mesh: "cube", material: "red", translation: (0.0, 0.0, {z:.1}))],
    cameras: [(name: "main", eye: (0.0, 0.0, 10.0), {camera}, near: 0.5, far: 60.0)],
)"#
    )
}

/// The width and height in pixels of what is red.
fn red_extent(img: &Image) -> (u32, u32) {
    let red = common::red_pixels(img);
    assert!(!red.is_empty(), "nothing red is drawn");
    let w = red.iter().map(|p| p.0).max().unwrap() - red.iter().map(|p| p.0).min().unwrap() + 1;
    let h = red.iter().map(|p| p.1).max().unwrap() - red.iter().map(|p| p.1).min().unwrap() + 1;
    (w, h)
}

fn render(g: &common::TempGraph) -> Image {
    common::render(common::gpu().unwrap(), &g.path, None, SIZE, 0.0).1
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_orthographic_camera_keeps_sizes_whatever_the_distance() {
    let _ = gpu_or_skip!();
    // 8 units tall over 64 pixels: the cube's face, 1 unit, is 8 pixels at any distance.
    let ortho = r#"target: (0.0, 0.0, 0.0), projection: Orthographic(8.0)"#;
    for z in [5.0, 0.0, -20.0, -45.0] {
        let img = render(&files("flat.wgsl", &cube_scene(z, ortho), ""));
        assert_eq!(red_extent(&img), (8, 8), "orthographic, cube at z = {z}");
    }
    // The box form: x from -2 to 6 and y from -4 to 4 puts the cube left of centre.
    let boxed =
        r#"target: (0.0, 0.0, 0.0), projection: OrthographicBox(left: -2.0, right: 6.0, bottom: -4.0, top: 4.0)"#;
    let img = render(&files("flat.wgsl", &cube_scene(-10.0, boxed), ""));
    let at = common::centroid(&common::red_pixels(&img));
    assert!((at.0 - (2.0 / 8.0 * 64.0 - 0.5)).abs() < 0.6 && (at.1 - 31.5).abs() < 0.6, "{at:?}");
    // Under perspective the same cube shrinks with distance: what the test would see if the
    // projection were ignored.
    let persp = r#"target: (0.0, 0.0, 0.0), fov_y: 40.0"#;
    let near = red_extent(&render(&files("flat.wgsl", &cube_scene(0.0, persp), "")));
    let far = red_extent(&render(&files("flat.wgsl", &cube_scene(-20.0, persp), "")));
    assert!(near.0 > 2 * far.0, "perspective: {near:?} near, {far:?} far");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_camera_looking_along_a_direction_sees_what_one_looking_at_a_target_sees() {
    let _ = gpu_or_skip!();
    for (target, direction) in [("(1.0, 0.5, 0.0)", "(1.0, 0.5, -10.0)"), ("(0.0, 0.0, 0.0)", "(0.0, 0.0, -3.0)")] {
        let a = render(&files("flat.wgsl", &cube_scene(0.0, &format!("target: {target}, fov_y: 40.0")), ""));
        let b = render(&files("flat.wgsl", &cube_scene(0.0, &format!("direction: {direction}, fov_y: 40.0")), ""));
        assert!(!common::red_pixels(&a).is_empty());
        assert!(a == b, "target {target} and direction {direction} differ");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn motion_is_right_under_a_moving_orthographic_camera() {
    let ctx = gpu_or_skip!();
    // The camera slides along +x at 2 units a second, looking down -z; the cube stands still.
    let scene = r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 2.0))],
    materials: [(name: "red", color: (1.0, 0.0, 0.0, 1.0))],
    objects: [(name: "cube", mesh: "cube", material: "red")],
    cameras: [(name: "main", eye: (0.0, 0.0, 10.0), direction: (0.0, 0.0, -1.0), projection: Orthographic(8.0), near: 0.5, far: 20.0)],
    animations: [(target: Camera("main"), translation: (times: [0.0, 1.0], values: [(0.0, 0.0, 10.0), (2.0, 0.0, 10.0)]), looping: false)],
)"#;
    let g = files("motion.wgsl", scene, "");
    let c = common::compile(&g.path, None);
    let mut r = Renderer::with_options(&ctx.device, &ctx.queue, c, SIZE, RenderOptions::default()).unwrap();
    render_frame(ctx, &mut r, &Frame { time: 0.25, camera: None }).unwrap();
    let img = render_frame(ctx, &mut r, &Frame { time: 0.5, camera: None }).unwrap();
    // The camera moved 0.5 to the right: the cube moves 0.5 left, of a half width of 4 units
    // (NDC runs -1 to 1 over 8 units): -0.125 in NDC.
    let expected = (0.5 - 0.125) * 255.0;
    // At 0.5 s the eye is at x = 1: the cube's centre is 1 left of the view's, at pixel
    // (-1 / 8 + 0.5) * 64 = 24.
    let x = ((-1.0 / 8.0 + 0.5) * 64.0) as u32;
    let p = img.get_pixel(x, 32).0;
    assert!((f32::from(p[0]) - expected).abs() <= 1.5, "{p:?}: expected red {expected}");
    assert!(p[1].abs_diff(128) <= 1, "{p:?}: no vertical motion");
    // TgFrame.time.w says the projection is orthographic.
    assert_eq!(p[2], 255, "{p:?}");
    // And it is drawn there: 8 pixels left of the centre.
    let red: Vec<(u32, u32)> =
        img.enumerate_pixels().filter(|q| q.2[3] == 255 && q.2[2] == 255).map(|q| (q.0, q.1)).collect();
    let at = common::centroid(&red);
    assert!((at.0 - (31.5 - 8.0)).abs() < 0.6, "cube centre at {at:?}");
}

/// What a viewport or scissor test draws: one cube filling the view, on grey.
fn region_graph(pass_extra: &str) -> common::TempGraph {
    let scene = cube_scene(0.0, r#"target: (0.0, 0.0, 0.0), projection: Orthographic(0.5)"#);
    let g = graph("flat.wgsl", pass_extra, "Clear(0.5, 0.5, 0.5, 1.0)");
    common::temp_files(&[("graph.ron", &g), ("scene.ron", &scene), ("flat.wgsl", common::FLAT_WGSL)])
}

/// The bounding box (x0, y0, x1, y1), exclusive, of the red pixels.
fn red_box(img: &Image) -> (u32, u32, u32, u32) {
    let red = common::red_pixels(img);
    assert!(!red.is_empty());
    let x0 = red.iter().map(|p| p.0).min().unwrap();
    let y0 = red.iter().map(|p| p.1).min().unwrap();
    let x1 = red.iter().map(|p| p.0).max().unwrap() + 1;
    let y1 = red.iter().map(|p| p.1).max().unwrap() + 1;
    (x0, y0, x1, y1)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn viewports_and_scissors_confine_drawing() {
    let _ = gpu_or_skip!();
    // Without either, the cube (larger than the view) covers everything.
    let full = render(&region_graph(""));
    assert_eq!(common::red_pixels(&full).len(), 64 * 64);
    let cases = [
        (", viewport: Pixels(x: 8, y: 16, width: 24, height: 32)", (8, 16, 32, 48)),
        (", viewport: Fraction(x: 0.5, y: 0.0, width: 0.5, height: 0.25)", (32, 0, 64, 16)),
        (", scissor: Pixels(x: 40, y: 4, width: 10, height: 50)", (40, 4, 50, 54)),
        // Both: the scissor cuts the viewport.
        (", viewport: Fraction(x: 0.0, y: 0.0, width: 0.5, height: 0.5), scissor: Pixels(x: 16, y: 16, width: 32, height: 32)", (16, 16, 32, 32)),
    ];
    for (extra, expected) in cases {
        let img = render(&region_graph(extra));
        assert_eq!(red_box(&img), expected, "{extra}");
        let (x0, y0, x1, y1) = expected;
        // Everything inside is drawn, the rest keeps the clear colour.
        assert_eq!(common::red_pixels(&img).len() as u32, (x1 - x0) * (y1 - y0), "{extra}");
        assert_eq!(img.get_pixel(63, 63).0, [128, 128, 128, 255], "{extra}: outside is not the clear colour");
    }
    // A viewport maps the whole view into its rectangle: the view's aspect is the viewport's,
    // so a cube smaller than the view keeps its shape.
    let scene = cube_scene(0.0, r#"target: (0.0, 0.0, 0.0), projection: Orthographic(4.0)"#);
    let g = graph("flat.wgsl", ", viewport: Pixels(x: 0, y: 0, width: 64, height: 32)", "Clear(0.0, 0.0, 0.0, 1.0)");
    let g = common::temp_files(&[("graph.ron", &g), ("scene.ron", &scene), ("flat.wgsl", common::FLAT_WGSL)]);
    // 4 units over 32 pixels: the unit cube is 8 x 8, centred at (32, 16).
    let (x0, y0, x1, y1) = red_box(&render(&g));
    assert_eq!((x1 - x0, y1 - y0), (8, 8));
    assert_eq!(((x0 + x1) / 2, (y0 + y1) / 2), (32, 16));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_camera_with_a_target_keeps_looking_at_it_as_its_eye_moves() {
    let ctx = gpu_or_skip!();
    // The eye moves from +z to +x; the cube at the target stays in the middle, and a marker
    // cube at (3, 0, 0) moves from the right of the picture (seen from +z) to its middle, in
    // front of the cube (seen from +x).
    let scene = r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 1.0))],
    materials: [(name: "red", color: (1.0, 0.0, 0.0, 1.0)), (name: "blue", color: (0.0, 0.0, 1.0, 1.0))],
    objects: [(name: "cube", mesh: "cube", material: "red"), (name: "marker", mesh: "cube", material: "blue", translation: (3.0, 0.0, 0.0), scale: (0.5, 0.5, 0.5))],
    cameras: [(name: "main", eye: (0.0, 0.0, 10.0), target: (0.0, 0.0, 0.0), fov_y: 40.0, near: 0.5, far: 30.0)],
    animations: [(target: Camera("main"), translation: (times: [0.0, 1.0], values: [(0.0, 0.0, 10.0), (10.0, 0.0, 0.0)]), looping: false)],
)"#;
    let g = files("flat.wgsl", scene, "");
    let blue = |img: &Image| -> Vec<(u32, u32)> {
        img.enumerate_pixels().filter(|q| q.2[2] > 200 && q.2[0] < 50).map(|q| (q.0, q.1)).collect()
    };
    for t in [0.0, 0.5, 1.0] {
        let img = common::render(ctx, &g.path, None, SIZE, t).1;
        let at = common::centroid(&common::red_pixels(&img));
        assert!((at.0 - 31.5).abs() < 0.6 && (at.1 - 31.5).abs() < 0.6, "t = {t}: the target is at {at:?}");
        let b = blue(&img);
        match t {
            0.0 => assert!(common::centroid(&b).0 > 40.0, "t = 0: marker at {:?}", common::centroid(&b)),
            // Seen from +x the marker is in front of the cube, in the middle.
            _ if t == 1.0 => {
                assert!((common::centroid(&b).0 - 31.5).abs() < 0.6, "t = 1: marker at {:?}", common::centroid(&b))
            }
            _ => assert!(!b.is_empty()),
        }
    }
}
