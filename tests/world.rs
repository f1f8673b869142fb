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
    b.set_world(world).unwrap();
    assert!(is_red(&frame(&mut b), pixel_of(Vec3::ZERO)));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_still_world_uploads_the_frame_block_and_moving_k_objects_uploads_k_blocks() {
    let shared = gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let (device, queue) = common::traced_device(shared, dir.path());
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
        let before = common::trace_actions(dir.path()).len();
        let mut encoder = device.create_command_encoder(&Default::default());
        r.render(&queue, &mut encoder, &Frame::default(), None);
        queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        common::trace_actions(dir.path()).split_off(before)
    };
    draw(&mut r);
    let writes = |a: &[(String, u64)]| a.iter().filter(|x| x.0 == "WriteBuffer").map(|x| x.1).collect::<Vec<_>>();
    let created = |a: &[(String, u64)]| a.iter().filter(|x| x.0.starts_with("Create")).count();
    // Still: one upload, of the frame's block (and parameters: none here), every frame.
    let still = draw(&mut r);
    assert_eq!((created(&still), writes(&still).len()), (0, 1), "{still:?}");
    let frame_bytes = writes(&still)[0];
    // A block alone (scattered moves: no two consecutive) is written without the padding
    // that aligns the next: `TgObject`'s 224 bytes.
    let block = 224u64;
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

/// The water graph at 256x144 with its pool, and things added to the pool from code.
const WATER: (u32, u32) = (256, 144);

fn water() -> Renderer {
    let ctx = common::gpu().unwrap();
    let c = common::compile(&common::repo().join("graphs/water.ron"), None);
    Renderer::with_options(&ctx.device, &ctx.queue, c, WATER, RenderOptions { reuse: false, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The pool's camera (assets/scenes/pool.ron's "main") at an aspect.
fn pool_view_proj(aspect: f32) -> Mat4 {
    Mat4::perspective_rh(50f32.to_radians(), aspect, 0.1, 60.0)
        * Mat4::look_at_rh(Vec3::new(0.0, 4.2, 10.5), Vec3::new(0.0, 0.3, 0.0), Vec3::Y)
}

/// Pixel bounds of a sphere's surface points that `keep` selects, moved by `place`.
fn sphere_bounds(
    c: Vec3,
    r: f32,
    size: (u32, u32),
    keep: impl Fn(Vec3) -> bool,
    place: impl Fn(Vec3) -> Vec3,
) -> [f32; 4] {
    let vp = pool_view_proj(size.0 as f32 / size.1 as f32);
    let mut b = [f32::MAX, f32::MAX, f32::MIN, f32::MIN];
    for i in 0..=48 {
        for j in 0..96 {
            let (t, f) = (std::f32::consts::PI * i as f32 / 48.0, std::f32::consts::TAU * j as f32 / 96.0);
            let p = c + r * Vec3::new(t.sin() * f.cos(), t.cos(), t.sin() * f.sin());
            if keep(p) {
                let ndc = vp.project_point3(place(p));
                let (x, y) = ((ndc.x * 0.5 + 0.5) * size.0 as f32, (0.5 - ndc.y * 0.5) * size.1 as f32);
                b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
            }
        }
    }
    b
}

/// Bounds (min x, min y, max x, max y) of the magenta pixels, edges included.
fn magenta_bounds(img: &Image) -> Option<[f32; 4]> {
    let px: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| {
            let (r, g, b) = (u32::from(p[0]), u32::from(p[1]), u32::from(p[2]));
            r > 70 && b > 50 && r > 2 * g + 30 && b > 2 * g + 20
        })
        .map(|(x, y, _)| (x, y))
        .collect();
    (px.len() > 30).then(|| common::pixel_bounds(&px))
}

/// A magenta ball added from code across the waterline: in the frame where it projects, in
/// the reflection mirrored below the plane, in the refraction only its submerged part, as the
/// water graph's mirror and clip put them (computed here with glam).
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_object_added_to_the_water_is_reflected_and_refracted_where_mirroring_predicts() {
    let ctx = gpu_or_skip!();
    let mut r = water();
    let (c, radius) = (Vec3::new(0.9, 0.25, 3.2), 0.55);
    let w = r.world_mut();
    let ball = w.add_mesh(tidegraph::scene::MeshData::generate(
        "ball",
        &tidegraph::desc::Shape::Sphere { radius: 1.0, segments: 32, rings: 16 },
    ));
    let mut magenta = w.material(w.material_named("red").unwrap()).unwrap().clone();
    magenta.name = "magenta".into();
    magenta.color = [1.0, 0.0, 1.0, 1.0];
    magenta.textures.clear();
    let magenta = w.add_material(magenta);
    let at = Mat4::from_translation(c) * Mat4::from_scale(Vec3::splat(radius));
    w.add_object(ObjectSpec::new(ball, magenta).named("buoy").at(at).tagged(["solid"])).unwrap();
    let frame = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let (reflection, refraction) = (common::texture(ctx, &r, "reflection"), common::texture(ctx, &r, "refraction"));

    let whole = sphere_bounds(c, radius, WATER, |_| true, |p| p);
    let got = magenta_bounds(&frame).expect("the ball is drawn in the frame");
    assert!(common::inside(got, whole, 2.0), "frame: {got:?} outside {whole:?}");
    let size = reflection.dimensions();
    let mirrored = sphere_bounds(c, radius, size, |p| p.y >= 0.0, |p| Vec3::new(p.x, -p.y, p.z));
    let got = magenta_bounds(&reflection).expect("the ball is drawn in the reflection");
    assert!(common::inside(got, mirrored, 1.5), "reflection: {got:?} outside its mirror image {mirrored:?}");
    let upright = sphere_bounds(c, radius, size, |p| p.y >= 0.0, |p| p);
    assert!(got[3] > upright[3] + 2.0, "reflection {got:?} not below the upright ball {upright:?}");
    let under = sphere_bounds(c, radius, refraction.dimensions(), |p| p.y <= 0.08, |p| p);
    let got = magenta_bounds(&refraction).expect("the ball is drawn in the refraction");
    assert!(common::inside(got, under, 1.5), "refraction: {got:?} outside its submerged part {under:?}");
    assert!(whole[1] < under[1] - 4.0, "the test cannot tell a clipped ball: {whole:?} vs {under:?}");
}

/// A pillar added from code onto a slab added from code casts its shadow where the pool's
/// sun (direction (-0.35, -0.8, -0.5)) puts it: darker there than without the pillar, the
/// same beside it.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_object_added_from_code_casts_its_shadow_where_the_sun_puts_it() {
    let ctx = gpu_or_skip!();
    let mut r = water();
    let w = r.world_mut();
    let (cube, stone) = (w.mesh_named("cube").unwrap(), w.material_named("stone").unwrap());
    let top = 0.6;
    let slab = Mat4::from_translation(Vec3::new(-1.0, top - 0.1, 3.0)) * Mat4::from_scale(Vec3::new(4.0, 0.2, 2.5));
    w.add_object(ObjectSpec::new(cube, stone).at(slab).tagged(["solid"])).unwrap();
    let without = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let base = Vec3::new(-0.4, top, 3.4);
    let height = 1.2;
    let pillar =
        Mat4::from_translation(base + Vec3::Y * height * 0.5) * Mat4::from_scale(Vec3::new(0.25, height, 0.25));
    r.world_mut().add_object(ObjectSpec::new(cube, stone).at(pillar).tagged(["solid"])).unwrap();
    let with = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    // The shadow of the pillar's upper half lands along the sun's direction on the slab.
    let sun = Vec3::new(-0.35, -0.8, -0.5).normalize();
    let from = base + Vec3::Y * height * 0.7;
    let shadow = from + sun * ((top - from.y) / sun.y);
    let beside = shadow + Vec3::new(0.0, 0.0, 0.9);
    let px = |p: Vec3| {
        let ndc = pool_view_proj(WATER.0 as f32 / WATER.1 as f32).project_point3(p);
        (((ndc.x * 0.5 + 0.5) * WATER.0 as f32) as u32, ((0.5 - ndc.y * 0.5) * WATER.1 as f32) as u32)
    };
    let luma = |img: &Image, p: Vec3| {
        let (x, y) = px(p);
        let q = img.get_pixel(x, y).0;
        0.2126 * f32::from(q[0]) + 0.7152 * f32::from(q[1]) + 0.0722 * f32::from(q[2])
    };
    let (a, b) = (luma(&with, shadow), luma(&without, shadow));
    assert!(a < 0.8 * b, "in the shadow: {a} with the pillar, {b} without");
    let (a, b) = (luma(&with, beside), luma(&without, beside));
    assert!((a - b).abs() <= 0.05 * b + 2.0, "beside the shadow: {a} with the pillar, {b} without");
}

/// Changes the graph cannot draw are refused when they are made, as typed errors naming
/// the item, and leave the world and its frame as they were: a mesh lacking the normals
/// the water graph's lit passes read (it has positions only), a handle whose object was removed (its slot reused),
/// a light past the eight a frame carries (graph-format.md, "At most 8 lights").
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn bad_changes_are_typed_errors_that_keep_the_last_frame() {
    use tidegraph::world::{LightSpec, WorldError};
    let ctx = gpu_or_skip!();
    let mut r = water();
    let first = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let before = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let settled = first.pixels().zip(before.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(settled, 0, "two frames of an unchanged world are equal");
    let w = r.world_mut();
    let revision = w.revision();
    let bare = MeshBuilder::new("bare", vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).build().unwrap();
    let bare = w.add_mesh(bare);
    let red = w.material_named("red").unwrap();
    let err = w.add_object(ObjectSpec::new(bare, red).named("flat").tagged(["solid"])).unwrap_err();
    match &err {
        WorldError::MissingAttribute { object, mesh, attribute, .. } => {
            assert_eq!((object.as_str(), mesh.as_str()), ("flat", "bare"), "{err}");
            let lacking = [tidegraph::desc::Semantic::Normal, tidegraph::desc::Semantic::Uv0];
            assert!(lacking.contains(attribute), "{err}");
        }
        other => panic!("expected a missing attribute, got {other}"),
    }
    assert!(w.object_named("flat").is_none(), "a refused object is not added");

    let first = w.object(w.objects().next().unwrap()).unwrap().mesh;
    let cube = w.mesh_named(&w.scene().meshes[first].name.clone()).unwrap();
    let gone =
        w.add_object(ObjectSpec::new(cube, red).named("gone").at(Mat4::from_translation(Vec3::Y * 50.0))).unwrap();
    w.remove_object(gone).unwrap();
    let again =
        w.add_object(ObjectSpec::new(cube, red).named("again").at(Mat4::from_translation(Vec3::Y * 50.0))).unwrap();
    assert_eq!(again.index(), gone.index(), "the slot is reused");
    let err = w.set_transform(gone, Mat4::IDENTITY).unwrap_err();
    assert!(matches!(err, WorldError::Stale { kind: "object", .. }), "{err}");
    assert_eq!(w.transform(again).unwrap(), Mat4::from_translation(Vec3::Y * 50.0), "the new object is untouched");
    w.remove_object(again).unwrap();

    w.remove_mesh(bare).unwrap();
    let after = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let differing = before.pixels().zip(after.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "the refused object (and the objects undone) leave the frame as it was");

    let w = r.world_mut();
    let light = tidegraph::scene::Light::Point { position: Vec3::new(0.0, 40.0, 0.0), color: Vec3::ZERO, range: 1.0 };
    let mut added = Vec::new();
    let err = loop {
        match w.add_light(LightSpec::new(light)) {
            Ok(l) => added.push(l),
            Err(e) => break e,
        }
        assert!(added.len() <= 8, "more than eight lights were taken");
    };
    let count = w.lights().count();
    assert_eq!(count, 8, "lights are taken up to the limit");
    assert!(matches!(err, WorldError::TooManyLights { limit: 8, .. }), "{err}");
    for l in added {
        w.remove_light(l).unwrap();
    }
    assert!(w.revision() > revision);
    let after = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let differing = before.pixels().zip(after.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "the refused light (and the dark lights undone) leave the frame as it was");
}

/// An object moved from above the water to below it leaves the reflection and enters the
/// refraction, by the move alone: the sync uploads its blocks, not the whole arena again.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_object_moved_across_the_water_changes_sides_by_a_move() {
    let ctx = gpu_or_skip!();
    let mut r = water();
    let radius = 0.5;
    let above = Mat4::from_translation(Vec3::new(0.9, 0.7, 3.2)) * Mat4::from_scale(Vec3::splat(radius));
    let below = Mat4::from_translation(Vec3::new(0.9, -0.8, 3.2)) * Mat4::from_scale(Vec3::splat(radius));
    let w = r.world_mut();
    let ball = w.add_mesh(tidegraph::scene::MeshData::generate(
        "ball",
        &tidegraph::desc::Shape::Sphere { radius: 1.0, segments: 16, rings: 8 },
    ));
    let mut magenta = w.material(w.material_named("red").unwrap()).unwrap().clone();
    magenta.name = "magenta".into();
    magenta.color = [1.0, 0.0, 1.0, 1.0];
    magenta.textures.clear();
    let magenta = w.add_material(magenta);
    let buoy = w.add_object(ObjectSpec::new(ball, magenta).named("buoy").at(above).tagged(["solid"])).unwrap();
    render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let rebuilt = r.last_sync_bytes();
    let (reflection, refraction) = (common::texture(ctx, &r, "reflection"), common::texture(ctx, &r, "refraction"));
    assert!(magenta_bounds(&reflection).is_some(), "above the water, the ball is reflected");
    assert!(magenta_bounds(&refraction).is_none(), "above the water, the ball is not refracted");

    r.world_mut().set_transform(buoy, below).unwrap();
    render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let moved = r.last_sync_bytes();
    let (reflection, refraction) = (common::texture(ctx, &r, "reflection"), common::texture(ctx, &r, "refraction"));
    assert!(magenta_bounds(&reflection).is_none(), "below the water, the ball is not reflected");
    assert!(magenta_bounds(&refraction).is_some(), "below the water, the ball is refracted");
    assert!(moved > 0 && moved * 8 < rebuilt, "the move uploaded {moved} bytes, a rebuild {rebuilt}");
}
