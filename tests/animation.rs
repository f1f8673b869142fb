//! Keyframed motion, checked by pixels on the adapter with expectations computed here: an
//! animated object is where its keys put it (projected here) at several times, a time and
//! that time plus the loop period render the same, rotation keys turn it, `prev_world` is
//! last frame's world, lights move, glTF node animations (linear, cubic spline, step, through
//! the hierarchy) play in glTF scenes and in placed models, and objects that do not move cost
//! no per-frame work.

mod common;

use glam::{Mat4, Vec3};
use tidegraph::gpu::{RenderOptions, Renderer};
use tidegraph::headless::render_frame;
use tidegraph::Frame;

const SIZE: (u32, u32) = (64, 64);

/// Each object's origin's movement since last frame (world - prev_world), as 0.5 + d / 4.
const MOTION: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@vertex fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}
@fragment fn fs_main() -> @location(0) vec4f {
    let d = object.world[3].xyz - object.prev_world[3].xyz;
    return vec4f(0.5 + d / 4.0, 1.0);
}
"#;

/// Light 0's `position` (a point light's position) in the left half, light 1's (the direction
/// towards a directional light) in the right, as 0.5 + v / 8.
const LIGHT: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }
@fragment fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let l = frame.lights[u32(p.x >= 2.0)];
    return vec4f(0.5 + l.position.xyz / 8.0, 1.0);
}
"#;

fn files(shader: &str, scene: &str) -> common::TempGraph {
    let (name, text) = match shader {
        "motion" => ("motion.wgsl", MOTION),
        _ => ("flat.wgsl", common::FLAT_WGSL),
    };
    let g = common::draw_graph(name, SIZE, "Clear(0.0, 0.0, 0.0, 1.0)", "Objects()");
    common::temp_files(&[("graph.ron", &g), ("scene.ron", scene), (name, text)])
}

/// A red cube moving through three keys in 2 s (looping), a grey one standing still, a
/// perspective camera.
const MOVING: &str = r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 0.5))],
    materials: [(name: "red", color: (1.0, 0.0, 0.0, 1.0)), (name: "grey", color: (0.3, 0.3, 0.3, 1.0))],
    objects: [
        (name: "mover", mesh: "cube", material: "red"),
        (name: "still", mesh: "cube", material: "grey", translation: (0.0, -1.5, 0.0)),
    ],
    cameras: [(name: "main", eye: (0.0, 0.0, 8.0), target: (0.0, 0.0, 0.0), fov_y: 40.0, near: 0.5, far: 20.0)],
    animations: [(
        target: Object("mover"),
        translation: (times: [0.0, 1.0, 2.0], values: [(-1.5, 1.0, 0.0), (1.5, 0.0, 0.0), (-1.5, 1.0, 0.0)]),
    )],
)"#;

/// Where the test's camera puts a world point, in pixels.
fn project(p: Vec3) -> (f32, f32) {
    let view = Mat4::look_at_rh(Vec3::new(0.0, 0.0, 8.0), Vec3::ZERO, Vec3::Y);
    let proj = Mat4::perspective_rh(40f32.to_radians(), SIZE.0 as f32 / SIZE.1 as f32, 0.5, 20.0);
    let ndc = (proj * view).project_point3(p);
    ((ndc.x * 0.5 + 0.5) * SIZE.0 as f32, (0.5 - ndc.y * 0.5) * SIZE.1 as f32)
}

fn render(g: &common::TempGraph, time: f32) -> tidegraph::gpu::Image {
    common::render(common::gpu().unwrap(), &g.path, None, SIZE, time).1
}

fn near(a: (f32, f32), b: (f32, f32), tolerance: f32) -> bool {
    (a.0 - b.0).abs() <= tolerance && (a.1 - b.1).abs() <= tolerance
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_animated_object_is_where_its_keys_put_it() {
    let _ = gpu_or_skip!();
    let g = files("flat", MOVING);
    // Linear between the keys, written out here.
    let key = |t: f32| -> Vec3 {
        let k = [Vec3::new(-1.5, 1.0, 0.0), Vec3::new(1.5, 0.0, 0.0), Vec3::new(-1.5, 1.0, 0.0)];
        let t = t % 2.0;
        let (i, u) = if t < 1.0 { (0, t) } else { (1, t - 1.0) };
        k[i] + (k[i + 1] - k[i]) * u
    };
    for t in [0.0, 0.5, 1.0, 1.25, 3.75] {
        let img = render(&g, t);
        let red = common::red_pixels(&img);
        assert!(red.len() > 10, "t = {t}: the cube is not drawn");
        let at = common::centroid(&red);
        let expected = project(key(t));
        assert!(
            near(at, (expected.0 - 0.5, expected.1 - 0.5), 1.0),
            "t = {t}: the cube is at {at:?}, its keys put it at {expected:?}"
        );
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_time_and_that_time_plus_the_period_render_the_same() {
    let _ = gpu_or_skip!();
    // Every kind of track and interpolation at once; period 2 s from the last key.
    let scene = MOVING.replace(
        "translation: (times: [0.0, 1.0, 2.0], values: [(-1.5, 1.0, 0.0), (1.5, 0.0, 0.0), (-1.5, 1.0, 0.0)]),",
        r#"translation: (times: [0.0, 1.0, 2.0], values: [(-1.5, 1.0, 0.0), (1.5, 0.0, 0.0), (-1.5, 1.0, 0.0)], interpolation: Cubic),
        rotation: (times: [0.0, 2.0], values: [(0.0, 0.0, 0.0), (30.0, 60.0, 10.0)]),
        scale: (times: [0.0, 0.5, 1.5], values: [(1.0, 1.0, 1.0), (2.0, 1.0, 1.0), (1.0, 3.0, 1.0)], interpolation: Step),"#,
    );
    let g = files("flat", &scene);
    for t in [0.25, 0.75, 1.5] {
        let a = render(&g, t);
        for k in [1.0, 3.0] {
            assert!(a == render(&g, t + 2.0 * k), "t = {t} and t + {} differ", 2.0 * k);
        }
        assert!(a != render(&g, t + 0.5), "t = {t} and t + 0.5 look the same: nothing moves");
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn rotation_keys_turn_an_object() {
    let _ = gpu_or_skip!();
    // A bar along x seen from above (an orthographic camera 8 units tall), turned about y
    // from 0 to 90 degrees over 1 s: wide at 0, square at 45 degrees' diagonal, tall at 1.
    let scene = r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 1.0))],
    materials: [(name: "red", color: (1.0, 0.0, 0.0, 1.0))],
    objects: [(name: "bar", mesh: "cube", material: "red", scale: (4.0, 0.5, 0.5))],
    cameras: [(name: "top", eye: (0.0, 10.0, 0.0), direction: (0.0, -1.0, 0.0), up: (0.0, 0.0, -1.0), projection: Orthographic(8.0), near: 1.0, far: 20.0)],
    animations: [(target: Object("bar"), rotation: (times: [0.0, 1.0], values: [(0.0, 0.0, 0.0), (0.0, 90.0, 0.0)]), looping: false)],
)"#;
    let g = files("flat", scene);
    let extent = |t: f32| {
        let red = common::red_pixels(&render(&g, t));
        let w = red.iter().map(|p| p.0).max().unwrap() - red.iter().map(|p| p.0).min().unwrap() + 1;
        let h = red.iter().map(|p| p.1).max().unwrap() - red.iter().map(|p| p.1).min().unwrap() + 1;
        (w, h)
    };
    // 8 world units over 64 pixels: 8 pixels per unit. The bar is 4 x 0.5.
    assert_eq!(extent(0.0), (32, 4));
    assert_eq!(extent(1.0), (4, 32));
    // Held after the last key (no looping).
    assert_eq!(extent(5.0), (4, 32));
    // At 45 degrees its footprint is (4 + 0.5) / sqrt 2 units square.
    let (w, h) = extent(0.5);
    let d = (4.5 / 2f32.sqrt() * 8.0).round() as u32;
    assert!(w.abs_diff(d) <= 1 && h.abs_diff(d) <= 1, "at 45 degrees: {w} x {h}, expected {d} x {d}");
}

/// The red channel's value where the cube is, in the motion test.
fn motion_at(img: &tidegraph::gpu::Image, p: (f32, f32)) -> [u8; 4] {
    img.get_pixel(p.0 as u32, p.1 as u32).0
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn prev_world_is_last_frames_world() {
    let ctx = gpu_or_skip!();
    let g = files("motion", MOVING);
    let c = common::compile(&g.path, None);
    let mut r = Renderer::with_options(&ctx.device, &ctx.queue, c, SIZE, RenderOptions::default()).unwrap();
    // Frames at 0.5 s and 0.6 s: the keys move it 3 units per second along +x and 1 down.
    render_frame(ctx, &mut r, &Frame { time: 0.5, camera: None }).unwrap();
    let img = render_frame(ctx, &mut r, &Frame { time: 0.6, camera: None }).unwrap();
    let d = Vec3::new(3.0, -1.0, 0.0) * 0.1;
    let expected = (0.5 + d / 4.0) * 255.0;
    let at = project(Vec3::new(0.3, 0.6, 0.0));
    let p = motion_at(&img, at);
    for (c, e) in [(p[0], expected.x), (p[1], expected.y), (p[2], expected.z)] {
        assert!((f32::from(c) - e).abs() <= 1.5, "moving cube: {p:?}, expected {expected}");
    }
    // The still cube: no movement.
    let p = motion_at(&img, project(Vec3::new(0.0, -1.5, 0.0)));
    assert!(p[..3].iter().all(|&c| c.abs_diff(128) <= 1), "still cube: {p:?}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn lights_move_by_their_keys() {
    let ctx = gpu_or_skip!();
    let scene = r#"Scene(
    lights: [Point(position: (0.0, 0.0, 0.0)), Directional(direction: (0.0, -1.0, 0.0))],
    cameras: [(name: "main", eye: (0.0, 0.0, 5.0), target: (0.0, 0.0, 0.0))],
    animations: [
        (target: Light(0), translation: (times: [0.0, 2.0], values: [(-2.0, 0.0, 1.0), (2.0, 2.0, 1.0)])),
        (target: Light(1), rotation: (times: [0.0, 1.0], values: [(0.0, 0.0, 0.0), (0.0, 0.0, 90.0)]), looping: false),
    ],
)"#;
    let graph = r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(4, 4))],
    pipelines: [Render(name: "p", shader: "light.wgsl", vertex_layout: None, targets: [(format: Rgba8Unorm)], uniforms: [Frame])],
    passes: [Render(name: "show", pipeline: "p", color: [(texture: "frame")])],
)"#;
    let g = common::temp_files(&[("graph.ron", graph), ("scene.ron", scene), ("light.wgsl", LIGHT)]);
    let check = |t: f32, point: Vec3, towards: Vec3| {
        let img = common::render(ctx, &g.path, None, (4, 4), t).1;
        for (x, v) in [(1, point), (3, towards)] {
            let p = img.get_pixel(x, 1).0;
            let e = (Vec3::splat(0.5) + v / 8.0) * 255.0;
            assert!((0..3).all(|c| (f32::from(p[c]) - e[c]).abs() <= 1.0), "t = {t}, pixel {x}: {p:?}, expected {e}");
        }
    };
    // The point light moves straight between its keys; the sun's direction (0, -1, 0) turns
    // about z by 90 degrees in the first second, then holds, travelling along
    // (sin a, -cos a, 0).
    for t in [0.0, 0.5, 1.0, 1.5] {
        let point = Vec3::new(-2.0, 0.0, 1.0) + Vec3::new(4.0, 2.0, 0.0) * (t / 2.0);
        let a = (90.0 * t.min(1.0f32)).to_radians();
        check(t, point, -Vec3::new(a.sin(), -a.cos(), 0.0));
    }
}

/// Where the glTF file's orthographic camera (at (0, 0, 10) looking down -z, 6 units square)
/// puts a world point, in pixels.
fn ortho_pixel(p: Vec3) -> (f32, f32) {
    ((p.x + 3.0) / 6.0 * SIZE.0 as f32, (3.0 - p.y) / 6.0 * SIZE.1 as f32)
}

/// The animated glTF's carrier, keyed linearly through three points over 2 s, looping.
fn carrier(t: f32) -> Vec3 {
    let k = [Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
    let t = t % 2.0;
    let (i, u) = if t < 1.0 { (0, t) } else { (1, t - 1.0) };
    k[i] + (k[i + 1] - k[i]) * u
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn gltf_node_animations_play_in_gltf_scenes_and_placed_models() {
    let ctx = gpu_or_skip!();
    let file = common::repo().join("tests/gltf/animated.gltf");
    let g = files("flat", MOVING);
    // The file as the scene, with its own orthographic camera; the box hangs 0.5 above the
    // animated carrier.
    for t in [0.0, 0.5, 1.5, 2.5] {
        let img = common::render(ctx, &g.path, Some(&file), SIZE, t).1;
        let at = common::centroid(&common::red_pixels(&img));
        let e = ortho_pixel(carrier(t) + Vec3::new(0.0, 0.5, 0.0));
        assert!(near(at, (e.0 - 0.5, e.1 - 0.5), 1.0), "glTF scene, t = {t}: box at {at:?}, expected {e:?}");
    }
    // Placed in a RON scene, moved down by 1, under the same camera written in RON.
    let scene = r#"Scene(
    models: [(name: "m", file: "{repo}/tests/gltf/animated.gltf", translation: (0.0, -1.0, 0.0))],
    cameras: [(name: "main", eye: (0.0, 0.0, 10.0), direction: (0.0, 0.0, -1.0), projection: OrthographicBox(left: -3.0, right: 3.0, bottom: -3.0, top: 3.0), near: 0.1, far: 20.0)],
)"#;
    let g = files("flat", scene);
    for t in [0.25, 1.0, 1.75] {
        let img = render(&g, t);
        let at = common::centroid(&common::red_pixels(&img));
        let e = ortho_pixel(carrier(t) + Vec3::new(0.0, -0.5, 0.0));
        assert!(near(at, (e.0 - 0.5, e.1 - 0.5), 1.0), "placed model, t = {t}: box at {at:?}, expected {e:?}");
    }
}

#[test]
fn gltf_cubic_and_step_channels_and_skipped_weights() {
    let file = common::repo().join("tests/gltf/animated.gltf");
    let scene = tidegraph::scene_file::load_scene(&file).unwrap_or_else(|e| panic!("{e}"));
    let rig = &scene.animation.rig;
    let at = |node: usize, t: f32| rig.world(node, Some(t)).transform_point3(Vec3::ZERO);
    // The slider: a Hermite spline with zero tangents from 0 to 1 in x over 1 s, which is
    // 3u^2 - 2u^3.
    for u in [0.25f32, 0.5, 0.8] {
        let x = 3.0 * u * u - 2.0 * u * u * u;
        assert!((at(2, u) - Vec3::new(x, 0.0, 0.0)).length() < 1e-5, "slider at {u}: {}", at(2, u));
    }
    // The stepper jumps at 1 s; the animation (2 s long) loops.
    assert_eq!(at(3, 0.99), Vec3::new(0.0, -1.0, 0.0));
    assert_eq!(at(3, 1.0), Vec3::new(0.0, -2.0, 0.0));
    assert_eq!(at(3, 2.5), Vec3::new(0.0, -1.0, 0.0));
    // The camera is orthographic with the file's extents.
    assert_eq!(
        scene.cameras[0].projection,
        tidegraph::desc::Projection::OrthographicBox { left: -3.0, right: 3.0, bottom: -3.0, top: 3.0 }
    );
    // The weights channel is skipped with a located warning, not an error.
    let w = scene.warnings.to_string();
    assert!(w.contains("warning[W1039]") && w.contains("animations[0].channels[3].target.path"), "{w}");
    assert!(!scene.warnings.has_errors());
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn objects_that_do_not_move_cost_nothing_per_frame() {
    let ctx = gpu_or_skip!();
    let frames = |scene: &str| {
        let g = files("flat", scene);
        let c = common::compile(&g.path, None);
        let mut r = Renderer::with_options(&ctx.device, &ctx.queue, c, SIZE, RenderOptions::default()).unwrap();
        let first = render_frame(ctx, &mut r, &Frame { time: 0.0, camera: None }).unwrap();
        let mut last = first.clone();
        for i in 1..5 {
            last = render_frame(ctx, &mut r, &Frame { time: i as f32 * 0.1, camera: None }).unwrap();
        }
        (r.uploads(), first, last)
    };
    // Four more still cubes beside the moving one.
    let many = MOVING.replace(
        r#"(name: "still", mesh: "cube", material: "grey", translation: (0.0, -1.5, 0.0)),"#,
        r#"(name: "still", mesh: "cube", material: "grey", translation: (0.0, -1.5, 0.0)),
        (name: "s1", mesh: "cube", material: "grey", translation: (-2.0, -1.5, 0.0)),
        (name: "s2", mesh: "cube", material: "grey", translation: (2.0, -1.5, 0.0)),
        (name: "s3", mesh: "cube", material: "grey", translation: (-2.0, 2.0, 0.0)),
        (name: "s4", mesh: "cube", material: "grey", translation: (2.0, 2.0, 0.0)),"#,
    );
    let (moving, first, last) = frames(&many);
    // One pass draws six objects; only the moving one's block is computed and uploaded.
    assert_eq!(moving.objects, 1, "{moving:?}");
    let block = std::mem::size_of::<tidegraph::layouts::ObjectUniforms>();
    assert!(
        moving.arena_bytes - moving.bytes >= 5 * block,
        "the still objects' blocks are uploaded per frame: {moving:?}"
    );
    // Written once, the still cubes are drawn every frame where they stand.
    let grey = |img: &tidegraph::gpu::Image| img.pixels().filter(|p| p[0] > 40 && p[0] == p[1] && p[1] == p[2]).count();
    assert!(
        grey(&first) > 50 && grey(&first) == grey(&last),
        "still cubes: {} then {} grey pixels",
        grey(&first),
        grey(&last)
    );
    // Without animation nothing is written per frame but the pass's frame block.
    let unanimated = format!("{})", &many[..many.find("    animations:").unwrap()]);
    let (still, _, _) = frames(&unanimated);
    assert_eq!(still.objects, 0, "{still:?}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn blended_objects_that_move_are_sorted_where_they_are() {
    let _ = gpu_or_skip!();
    // Two half-transparent squares facing the camera: blue still at z = 0, red keyed from
    // z = -2 (behind) to z = 2 (in front). Drawn farthest first, the one in front tints most.
    let scene = r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 1.0))],
    materials: [(name: "red", color: (1.0, 0.0, 0.0, 0.5), alpha: Blend), (name: "blue", color: (0.0, 0.0, 1.0, 0.5), alpha: Blend)],
    objects: [
        (name: "red", mesh: "cube", material: "red", scale: (2.0, 2.0, 0.01)),
        (name: "blue", mesh: "cube", material: "blue", scale: (2.0, 2.0, 0.01)),
    ],
    cameras: [(name: "main", eye: (0.0, 0.0, 8.0), target: (0.0, 0.0, 0.0), projection: Orthographic(4.0), near: 1.0, far: 20.0)],
    animations: [(target: Object("red"), translation: (times: [0.0, 1.0], values: [(0.0, 0.0, -2.0), (0.0, 0.0, 2.0)]), looping: false)],
)"#;
    let graph = format!(
        r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed({w}, {h}))],
    pipelines: [Render(name: "p", shader: "flat.wgsl",
        vertex_layout: Attributes([(semantic: Position, location: 0)]),
        targets: [(format: Rgba8Unorm, blend: Alpha)], uniforms: [Frame, Object])],
    passes: [Render(name: "draw", pipeline: "p", color: [(texture: "frame", load: Clear(0.0, 0.0, 0.0, 1.0))], draw: Objects())],
)"#,
        w = SIZE.0,
        h = SIZE.1
    );
    let g = common::temp_files(&[("graph.ron", &graph), ("scene.ron", scene), ("flat.wgsl", common::FLAT_WGSL)]);
    // Over black: the far one at half, then the near one over it: near 0.5, far 0.25.
    for (t, red, blue) in [(0.0, 64, 128), (1.0, 128, 64)] {
        let p = common::render(common::gpu().unwrap(), &g.path, None, SIZE, t).1.get_pixel(32, 32).0;
        assert!(
            p[0].abs_diff(red) <= 2 && p[2].abs_diff(blue) <= 2,
            "t = {t}: {p:?}, expected red {red} and blue {blue}"
        );
    }
}
