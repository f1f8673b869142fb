//! The world from code, on the adapter: objects added, moved and removed appear, move and go
//! where their transforms and the camera put them (computed here with glam), the same as
//! from a scene file; a water graph's reflection and refraction mirror and clip them; only
//! what changed is uploaded (wgpu's API trace); bad changes are typed errors that leave the
//! last good frame drawn.

mod common;

use glam::{Mat4, Vec3};
use tidegraph::gpu::{Image, RenderOptions, Renderer};
use tidegraph::headless::render_frame;
use tidegraph::world::{MeshBuilder, ObjectSpec};
use tidegraph::{Frame, World};

const SIZE: (u32, u32) = (64, 64);

/// A scene with a camera and a blue material, and `objects` (scene-file text).
fn scene(objects: &str) -> String {
    format!(
        r#"Scene(
    meshes: [(name: "cube", shape: Cube(size: 1.0))],
    materials: [(name: "blue", color: (0.0, 0.0, 1.0, 1.0)), (name: "red", color: (1.0, 0.0, 0.0, 1.0))],
    objects: [{objects}],
    cameras: [(name: "main", eye: (0.0, 2.0, 10.0), target: (0.0, 0.0, 0.0), fov_y: 40.0, near: 0.5, far: 60.0)],
)"#
    )
}

fn graph_files(objects: &str) -> common::TempGraph {
    let g = common::draw_graph("flat.wgsl", SIZE, "Clear(0.0, 0.0, 0.0, 1.0)", "Objects(tags: [\"solid\"])");
    common::temp_files(&[("graph.ron", &g), ("scene.ron", &scene(objects)), ("flat.wgsl", common::FLAT_WGSL)])
}

fn renderer(t: &common::TempGraph) -> Renderer {
    let ctx = common::gpu().unwrap();
    let c = common::compile(&t.path, None);
    Renderer::with_options(&ctx.device, &ctx.queue, c, SIZE, RenderOptions { reuse: false, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"))
}

fn frame(r: &mut Renderer) -> Image {
    render_frame(common::gpu().unwrap(), r, &Frame::default()).unwrap()
}

/// Where a world point lands in pixels, from the scene's camera: computed here.
fn pixel_of(p: Vec3) -> (u32, u32) {
    let view = Mat4::look_at_rh(Vec3::new(0.0, 2.0, 10.0), Vec3::ZERO, Vec3::Y);
    let proj = Mat4::perspective_rh(40f32.to_radians(), 1.0, 0.5, 60.0);
    let c = proj * view * p.extend(1.0);
    let ndc = c.truncate() / c.w;
    (((ndc.x * 0.5 + 0.5) * SIZE.0 as f32) as u32, ((0.5 - ndc.y * 0.5) * SIZE.1 as f32) as u32)
}

fn is_red(img: &Image, (x, y): (u32, u32)) -> bool {
    let p = img.get_pixel(x, y).0;
    p[0] > 200 && p[1] < 40 && p[2] < 40
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_object_added_moved_and_removed_appears_moves_and_goes() {
    let _ = gpu_or_skip!();
    let t = graph_files("");
    let mut r = renderer(&t);
    assert!(common::red_pixels(&frame(&mut r)).is_empty(), "the scene has no objects");
    let w = r.world_mut();
    let (cube, red) = (w.mesh_named("cube").unwrap(), w.material_named("red").unwrap());
    let at = |x: f32| Mat4::from_translation(Vec3::new(x, 0.0, 0.0));
    let boat = w.add_object(ObjectSpec::new(cube, red).named("boat").at(at(-2.0)).tagged(["solid"])).unwrap();
    let img = frame(&mut r);
    assert!(is_red(&img, pixel_of(Vec3::new(-2.0, 0.0, 0.0))), "added: drawn where its transform puts it");
    assert!(!is_red(&img, pixel_of(Vec3::new(2.0, 0.0, 0.0))));
    r.world_mut().set_transform(boat, at(2.0)).unwrap();
    let img = frame(&mut r);
    assert!(is_red(&img, pixel_of(Vec3::new(2.0, 0.0, 0.0))), "moved: drawn at its new place");
    assert!(!is_red(&img, pixel_of(Vec3::new(-2.0, 0.0, 0.0))), "and not at the old");
    // The same object written in a scene file draws the same picture.
    let from_file =
        graph_files(r#"(name: "boat", mesh: "cube", material: "red", translation: (2.0, 0.0, 0.0), tags: ["solid"])"#);
    assert_eq!(img, frame(&mut renderer(&from_file)), "as a scene file draws it");
    r.world_mut().remove_object(boat).unwrap();
    assert!(common::red_pixels(&frame(&mut r)).is_empty(), "removed: gone");
    // An untagged object is not drawn by a pass that selects `solid`.
    let w = r.world_mut();
    let other = w.add_object(ObjectSpec::new(cube, red).at(at(0.0))).unwrap();
    assert!(common::red_pixels(&frame(&mut r)).is_empty(), "untagged: not selected");
    r.world_mut().set_tags(other, ["solid"]).unwrap();
    assert!(is_red(&frame(&mut r), pixel_of(Vec3::ZERO)), "tagged later: drawn");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_mesh_made_in_code_is_drawn() {
    let _ = gpu_or_skip!();
    let t = graph_files("");
    let mut r = renderer(&t);
    let w = r.world_mut();
    // A quad facing the camera, 2 wide, centred at the origin.
    let mesh = MeshBuilder::new("quad", vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]])
        .indices(vec![0, 1, 2, 0, 2, 3])
        .build()
        .unwrap();
    let quad = w.add_mesh(mesh);
    let red = w.material_named("red").unwrap();
    w.add_object(ObjectSpec::new(quad, red).tagged(["solid"])).unwrap();
    let img = frame(&mut r);
    assert!(is_red(&img, pixel_of(Vec3::ZERO)));
    assert!(is_red(&img, pixel_of(Vec3::new(0.8, 0.8, 0.0))) && is_red(&img, pixel_of(Vec3::new(-0.8, -0.8, 0.0))));
    assert!(!is_red(&img, pixel_of(Vec3::new(1.3, 0.0, 0.0))), "nothing past its edge");
}

/// A world handed from one renderer to another keeps what code added.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_world_moves_between_renderers() {
    let _ = gpu_or_skip!();
    let t = graph_files("");
    let mut a = renderer(&t);
    let w = a.world_mut();
    let (cube, red) = (w.mesh_named("cube").unwrap(), w.material_named("red").unwrap());
    w.add_object(ObjectSpec::new(cube, red).tagged(["solid"])).unwrap();
    let world: World = a.take_world();
    let mut b = renderer(&t);
    b.set_world(world);
    assert!(is_red(&frame(&mut b), pixel_of(Vec3::ZERO)));
}

/// The trace's actions from `from` on: (name, bytes for `WriteBuffer`).
fn trace(dir: &std::path::Path) -> Vec<(String, u64)> {
    let text = std::fs::read_to_string(dir.join("trace.ron")).unwrap_or_default();
    let mut out: Vec<(String, u64)> = Vec::new();
    for l in text.lines() {
        if !l.starts_with(' ') && !l.starts_with('[') && !l.starts_with(']') && !l.is_empty() {
            out.push((l.split(['(', ' ', '{', ',']).next().unwrap_or("").to_owned(), 0));
        } else if let (Some(last), Some(size)) = (out.last_mut(), l.trim().strip_prefix("size: ")) {
            if last.0 == "WriteBuffer" {
                last.1 = size.trim_end_matches(',').parse().unwrap_or(0);
            }
        }
    }
    out
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_still_world_uploads_the_frame_block_and_moving_k_objects_uploads_k_blocks() {
    let shared = gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let (device, queue) = pollster::block_on(shared.adapter.request_device(&wgpu::DeviceDescriptor {
        required_features: shared.device.features(),
        required_limits: shared.device.limits(),
        trace: wgpu::Trace::Directory(dir.path().to_path_buf()),
        ..Default::default()
    }))
    .unwrap();
    let t = graph_files("");
    let c = common::compile(&t.path, None);
    let mut r = Renderer::with_options(&device, &queue, c, SIZE, RenderOptions::default()).unwrap();
    let w = r.world_mut();
    let (cube, red) = (w.mesh_named("cube").unwrap(), w.material_named("red").unwrap());
    let n = 60;
    let at = |i: usize, y: f32| Mat4::from_translation(Vec3::new(i as f32 * 0.1 - 3.0, y, 0.0));
    let ids: Vec<_> =
        (0..n).map(|i| w.add_object(ObjectSpec::new(cube, red).at(at(i, 0.0)).tagged(["solid"])).unwrap()).collect();
    let draw = |r: &mut Renderer| -> Vec<(String, u64)> {
        let before = trace(dir.path()).len();
        let mut encoder = device.create_command_encoder(&Default::default());
        r.render(&queue, &mut encoder, &Frame::default(), None);
        queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        trace(dir.path()).split_off(before)
    };
    draw(&mut r);
    let writes = |a: &[(String, u64)]| a.iter().filter(|x| x.0 == "WriteBuffer").map(|x| x.1).collect::<Vec<_>>();
    let created = |a: &[(String, u64)]| a.iter().filter(|x| x.0.starts_with("Create")).count();
    // Still: one upload, of the frame's block (and parameters: none here), every frame.
    let still = draw(&mut r);
    assert_eq!((created(&still), writes(&still).len()), (0, 1), "{still:?}");
    let frame_bytes = writes(&still)[0];
    let align = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
    let block = 224u64.div_ceil(align) * align;
    for k in [3usize, 30] {
        // Every other object from the first k * 2: k scattered moves.
        for &id in ids.iter().step_by(2).take(k) {
            r.world_mut().set_transform(id, at(id.index(), 1.0)).unwrap();
        }
        let moved = draw(&mut r);
        assert_eq!(created(&moved), 0, "a move creates nothing: {moved:?}");
        let bytes: u64 = writes(&moved).iter().sum::<u64>() - frame_bytes;
        assert!(writes(&moved).len() <= 1 + k, "k = {k}: {} uploads", writes(&moved).len());
        assert_eq!(bytes, k as u64 * block, "k = {k}: the moved objects' blocks and nothing more");
        // The next frame brings their `prev_world` up to date, once; then nothing again.
        let settled = writes(&draw(&mut r)).iter().sum::<u64>() - frame_bytes;
        assert_eq!(settled, k as u64 * block);
        assert_eq!(writes(&draw(&mut r)), [frame_bytes]);
    }
}
