//! Every documented feature drawn on a real adapter at a tiny size, each checked pixel by pixel
//! against values computed here: blend equations, sample coverage, projections, primitive
//! assembly, dispatch sizes.

mod common;

use std::path::PathBuf;

use glam::{Mat4, Vec2, Vec3};
use tidegraph::gpu::{read_depth, Image, RenderOptions, Renderer};
use tidegraph::headless::render_frame;
use tidegraph::Frame;

const SIZE: (u32, u32) = (32, 32);

fn graph(name: &str) -> PathBuf {
    common::repo().join("tests/graphs/features").join(name)
}

fn render(name: &str, size: (u32, u32)) -> (Renderer, Image) {
    let ctx = common::gpu().unwrap();
    common::render(ctx, &graph(name), None, size, 0.0)
}

fn px(img: &Image, x: u32, y: u32) -> [u8; 4] {
    img.get_pixel(x, y).0
}

/// Whether an 8-bit pixel is a linear colour after rounding (within one step, since the
/// device may round halves either way).
fn near(actual: [u8; 4], expected: [f32; 4]) -> bool {
    actual.iter().zip(expected).all(|(&a, e)| (f32::from(a) - e.clamp(0.0, 1.0) * 255.0).abs() <= 1.0)
}

/// A colour as an 8-bit texel stores it.
fn quantize(c: [f32; 4]) -> [f32; 4] {
    c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() / 255.0)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn msaa_resolves_edge_pixels_to_their_sample_coverage() {
    let _ = gpu_or_skip!();
    let (_, img) = render("msaa.ron", SIZE);
    // triangle.wgsl's corners in pixels at 32x32: (4, 4), (28, 4), (4, 20). Its inside:
    // right of x = 4, below y = 4, and above the line through (28, 4) and (4, 20).
    let inside = |x: f32, y: f32| x > 4.0 && y > 4.0 && 2.0 * x + 3.0 * y < 68.0;
    // The standard 4x sample positions within a pixel (Vulkan, D3D and Metal agree).
    const SAMPLES: [(f32, f32); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];
    let mut partial = [0usize; 5];
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let k = SAMPLES.iter().filter(|(sx, sy)| inside(x as f32 + sx, y as f32 + sy)).count();
            // A resolve averages the samples: white on the covered ones, the black clear on
            // the others.
            let v = k as f32 / 4.0;
            let got = px(&img, x, y);
            if k == 0 || k == 4 {
                let want = if k == 4 { 255 } else { 0 };
                assert_eq!(got, [want, want, want, 255], "pixel ({x}, {y}) has {k} of 4 samples covered");
            } else {
                partial[k] += 1;
                assert!(near(got, [v, v, v, 1.0]), "edge pixel ({x}, {y}): {got:?}, {k} of 4 samples covered");
            }
        }
    }
    assert!(partial[1] > 0 && partial[3] > 0, "the slanted edge crosses pixels with 1 and 3 samples: {partial:?}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn alpha_and_additive_blending_follow_their_equations() {
    let _ = gpu_or_skip!();
    let (_, img) = render("blend.ron", SIZE);
    // The constants of blend.ron.
    let clear = [0.2, 0.4, 0.6, 0.5];
    let translucent = [1.0, 0.5, 0.0, 0.25];
    let added = [0.3, 0.2, 0.1, 0.5];
    // Alpha: rgb = src * src.a + dst * (1 - src.a); both blend modes compose alpha the same
    // way: a = src.a + dst.a * (1 - src.a).
    let alpha = |s: [f32; 4], d: [f32; 4]| {
        let a = s[3];
        [s[0] * a + d[0] * (1.0 - a), s[1] * a + d[1] * (1.0 - a), s[2] * a + d[2] * (1.0 - a), a + d[3] * (1.0 - a)]
    };
    // Additive: rgb = src + dst.
    let additive = |s: [f32; 4], d: [f32; 4]| [s[0] + d[0], s[1] + d[1], s[2] + d[2], s[3] + d[3] * (1.0 - s[3])];
    // Each pass reads what the previous one stored in 8 bits.
    let dst = quantize(clear);
    let over_clear = quantize(alpha(translucent, dst));
    let expected = |x: u32| match x {
        0..8 => over_clear,
        8..16 => additive(added, over_clear),
        _ => additive(added, dst),
    };
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let got = px(&img, x, y);
            assert!(near(got, expected(x)), "pixel ({x}, {y}) is {got:?}, expected {:?} x 255", expected(x));
        }
    }
    // The three bands differ, so a wrong blend in any of them shows.
    assert_ne!(px(&img, 4, 4), px(&img, 12, 4));
    assert_ne!(px(&img, 12, 4), px(&img, 20, 4));
}

/// depth_step.wgsl writes depth 0.25 on the left half; the right half keeps the clear, 1.0.
fn left_half(x: u32) -> bool {
    x < SIZE.0 / 2
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_depth_only_pass_writes_depth_that_a_later_pass_reads() {
    let ctx = gpu_or_skip!();
    let (r, img) = render("depth_only.ron", SIZE);
    let depth = read_depth(&ctx.device, &ctx.queue, r.texture("depth").expect("the depth texture")).unwrap();
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let d = if left_half(x) { 0.25 } else { 1.0 };
            assert_eq!(depth[(y * SIZE.0 + x) as usize], d, "depth at ({x}, {y})");
            let got = px(&img, x, y);
            assert!(near(got, [d, d, d, 1.0]), "the later pass read {got:?} at ({x}, {y}), the depth is {d}");
        }
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_comparison_sampler_gives_0_and_1_on_either_side_of_a_depth_step() {
    let _ = gpu_or_skip!();
    let (_, img) = render("compare.ron", SIZE);
    // `LessEqual` passes where the reference is at most the stored depth: red compares 0.5,
    // green 0.1, against 0.25 (left) and 1.0 (right).
    let pass = |reference: f32, stored: f32| if reference <= stored { 255 } else { 0 };
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let stored = if left_half(x) { 0.25 } else { 1.0 };
            let want = [pass(0.5, stored), pass(0.1, stored), 0, 255];
            assert_eq!(px(&img, x, y), want, "pixel ({x}, {y}), stored depth {stored}");
        }
    }
    assert_ne!(px(&img, 0, 0)[0], px(&img, SIZE.0 - 1, 0)[0], "the step shows in red");
}

/// Signed distance from `p` into a convex polygon (positive inside): the smallest distance to
/// an edge's line. Outside, its magnitude is at most the true distance.
fn depth_in_convex(poly: &[Vec2], p: Vec2) -> f32 {
    let n = poly.len();
    let area: f32 = (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            area.signum() * (b - a).perp_dot(p - a) / (b - a).length()
        })
        .fold(f32::INFINITY, f32::min)
}

/// The convex hull of points (monotone chain).
fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let half = |points: &mut dyn Iterator<Item = Vec2>| {
        let mut h: Vec<Vec2> = Vec::new();
        for p in points {
            while h.len() >= 2 && (h[h.len() - 1] - h[h.len() - 2]).perp_dot(p - h[h.len() - 2]) <= 0.0 {
                h.pop();
            }
            h.push(p);
        }
        h.pop(); // the next half starts there
        h
    };
    let mut hull = half(&mut points.iter().copied());
    hull.extend(half(&mut points.iter().rev().copied()));
    hull
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn mirror_camera_shows_the_box_where_its_reflection_projects() {
    let _ = gpu_or_skip!();
    let size = (64, 64);
    let (_, img) = render("mirror_camera.ron", size);
    // mirror_scene.ron: a unit box centred at (0.5, 1.5, 0), the camera at (0, 1, 6) looking
    // at the origin, fov 50, near 0.1, far 50. Reflecting the camera across y = 0 shows what
    // the unreflected camera would see of the box reflected: its corners with y negated.
    let view_proj = Mat4::perspective_rh(50f32.to_radians(), 1.0, 0.1, 50.0)
        * Mat4::look_at_rh(Vec3::new(0.0, 1.0, 6.0), Vec3::ZERO, Vec3::Y);
    let mut corners = Vec::new();
    for i in 0..8 {
        let c =
            Vec3::new(0.5, 1.5, 0.0) + 0.5 * Vec3::new([-1., 1.][i & 1], [-1., 1.][(i >> 1) & 1], [-1., 1.][i >> 2]);
        let ndc = view_proj.project_point3(Vec3::new(c.x, -c.y, c.z));
        corners.push(Vec2::new((ndc.x + 1.0) * 0.5 * size.0 as f32, (1.0 - ndc.y) * 0.5 * size.1 as f32));
    }
    let hull = convex_hull(corners);
    let (mut red, mut black) = (0, 0);
    for y in 0..size.1 {
        for x in 0..size.0 {
            let d = depth_in_convex(&hull, Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let got = px(&img, x, y);
            if d > 0.75 {
                assert_eq!(got, [255, 0, 0, 255], "({x}, {y}) is inside the reflected box's image");
                red += 1;
            } else if d < -0.75 {
                assert_eq!(got, [0, 0, 0, 255], "({x}, {y}) is outside the reflected box's image");
                black += 1;
            }
        }
    }
    assert!(red > 30 && black > 30, "{red} red and {black} black pixels checked");
    // The reflection is below the middle of the picture (the box itself would be above).
    assert!(hull.iter().all(|p| p.y > size.1 as f32 / 2.0), "{hull:?}");
}

/// The texels a compute pass writes with mark.wgsl: red = x, green = y, blue = `blue`;
/// those no invocation reaches keep the zeroes a new texture starts with.
fn assert_marked(img: &Image, covered: (u32, u32), blue: u8) {
    for y in 0..img.height() {
        for x in 0..img.width() {
            let want = if x < covered.0 && y < covered.1 { [x as u8, y as u8, blue, 255] } else { [0; 4] };
            assert_eq!(px(img, x, y), want, "texel ({x}, {y}); the dispatch covers {covered:?}");
        }
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_fixed_dispatch_writes_exactly_the_texels_its_workgroups_cover() {
    let _ = gpu_or_skip!();
    let (_, img) = render("fixed.ron", SIZE);
    // fixed.ron dispatches 3 x 2 workgroups; mark.wgsl's are 4 x 4.
    assert_marked(&img, (3 * 4, 2 * 4), 255);
}

/// A storage write that reaches part of its texture is a partial write: the scheduler orders
/// it as one, and memory reuse keeps the texture apart, so the texels it leaves hold the
/// zeroes a new texture starts with, never the red of `filler` that lived before it (once,
/// every storage write counted as writing everything, and they did with reuse on).
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_partial_storage_write_keeps_its_texture_out_of_shared_memory() {
    let ctx = gpu_or_skip!();
    let compiled = common::compile(&graph("partial_storage.ron"), None);
    let t = |n: &str| *compiled.graph.textures.get(n).unwrap();
    let mark = compiled.graph.passes.get("c_mark").copied().unwrap();
    let (w, mode) = compiled.graph.pass_nodes[mark].writes[0];
    assert_eq!((w.texture, mode), (t("partial"), tidegraph::plan::WriteMode::Partial));
    let memory = compiled.memory_plan((16, 16), true);
    let slot = memory.slot_of[t("partial")].unwrap();
    assert_eq!(memory.slot(slot), &[t("partial")], "`partial` shares no memory");
    let mut frames = Vec::new();
    for reuse in [true, false] {
        let options = RenderOptions { reuse, ..Default::default() };
        let (_, img) = common::render_with(ctx, compiled.clone(), (16, 16), 0.0, options);
        assert_marked(&img, (8, 8), 255);
        frames.push(img);
    }
    assert_eq!(frames[0], frames[1], "memory reuse changes no pixel");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_cover_dispatch_of_an_image_covers_the_image_not_the_output() {
    let _ = gpu_or_skip!();
    let (w, h) = image::image_dimensions(graph("cover.png")).unwrap();
    let (_, img) = render("cover_image.ron", SIZE);
    // Whole 4 x 4 workgroups over the image.
    let covered = (w.div_ceil(4) * 4, h.div_ceil(4) * 4);
    assert!(covered.0 < SIZE.0 && covered.1 < SIZE.1, "the image must be smaller than the output");
    assert_marked(&img, covered, w as u8);
}

/// A primitive in pixel coordinates.
enum Primitive {
    Triangle([Vec2; 3]),
    Line(Vec2, Vec2),
    Point(Vec2),
}

/// What a pixel must be: drawn, clear, or too close to an edge to say.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Expect {
    Drawn,
    Clear,
    Either,
}

/// How a pixel centre relates to one primitive, leaving a margin where rasterization rules
/// (top-left ties, line ends) decide.
fn expect_for(prim: &Primitive, c: Vec2) -> Expect {
    match *prim {
        Primitive::Triangle(t) => {
            let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
            if area.abs() < 1e-3 {
                return Expect::Clear; // degenerate: no fragments
            }
            match depth_in_convex(&t, c) {
                d if d > 0.25 => Expect::Drawn,
                d if d < -0.25 => Expect::Clear,
                _ => Expect::Either,
            }
        }
        Primitive::Line(a, b) => {
            let len = (b - a).length();
            if len < 1e-3 {
                return Expect::Clear;
            }
            let along = (c - a).dot(b - a) / len;
            let dist = (c - (a + (b - a) * (along / len).clamp(0.0, 1.0))).length();
            if dist < 0.25 && along >= 1.0 && along <= len - 1.0 {
                Expect::Drawn
            } else if dist > 1.0 {
                Expect::Clear
            } else {
                Expect::Either
            }
        }
        // One-pixel points, placed on pixel centres.
        Primitive::Point(p) => match (c - p).abs().max_element() {
            d if d < 0.25 => Expect::Drawn,
            d if d > 0.75 => Expect::Clear,
            _ => Expect::Either,
        },
    }
}

/// Draws a topology graph and checks every pixel against the primitives assembled here from
/// the mesh's index buffer, with topology.wgsl's placement of each index.
fn check_topology(file: &str, assemble: fn(&[Vec2]) -> Vec<Primitive>, extra: Vec2) -> (usize, Image) {
    let (r, img) = render(file, SIZE);
    let corners = [Vec2::new(8.5, 8.5), Vec2::new(23.5, 8.5), Vec2::new(8.5, 23.5), Vec2::new(23.5, 23.5)];
    let vertices: Vec<Vec2> = r.compiled().scene.meshes[0]
        .indices
        .iter()
        .map(|&i| corners.get(i as usize).copied().unwrap_or(extra))
        .collect();
    let prims = assemble(&vertices);
    let mut drawn = 0;
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let each: Vec<Expect> = prims.iter().map(|p| expect_for(p, c)).collect();
            let expect = if each.contains(&Expect::Drawn) {
                Expect::Drawn
            } else if each.iter().all(|e| *e == Expect::Clear) {
                Expect::Clear
            } else {
                Expect::Either
            };
            let got = px(&img, x, y);
            match expect {
                Expect::Drawn => {
                    drawn += 1;
                    assert_eq!(got, [255; 4], "{file}: ({x}, {y}) is on a primitive");
                }
                Expect::Clear => assert_eq!(got, [0, 0, 0, 255], "{file}: ({x}, {y}) is off every primitive"),
                Expect::Either => {}
            }
        }
    }
    (drawn, img)
}

/// The extra point of topology_list/strip/points.ron.
const EXTRA: Vec2 = Vec2::new(16.5, 29.5);

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn triangle_lists_and_strips_assemble_their_own_triangles() {
    let _ = gpu_or_skip!();
    let list = |v: &[Vec2]| v.chunks_exact(3).map(|t| Primitive::Triangle([t[0], t[1], t[2]])).collect();
    let strip = |v: &[Vec2]| v.windows(3).map(|t| Primitive::Triangle([t[0], t[1], t[2]])).collect();
    let (list_drawn, list_img) = check_topology("topology_list.ron", list, EXTRA);
    let (strip_drawn, strip_img) = check_topology("topology_strip.ron", strip, EXTRA);
    assert!(list_drawn > 100, "{list_drawn} pixels drawn by the list");
    // The strip joins the first face's last two indices to the next face's first: a triangle
    // down to the extra point that the list does not have.
    let below = (16, 27);
    assert_eq!(px(&strip_img, below.0, below.1), [255; 4]);
    assert_eq!(px(&list_img, below.0, below.1), [0, 0, 0, 255]);
    assert!(strip_drawn > list_drawn);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn line_lists_draw_their_segments() {
    let _ = gpu_or_skip!();
    let lines = |v: &[Vec2]| v.chunks_exact(2).map(|l| Primitive::Line(l[0], l[1])).collect();
    // topology_lines.ron puts the extra point off the target.
    let (drawn, _) = check_topology("topology_lines.ron", lines, Vec2::new(-64.0, -64.0));
    // Three 15-pixel segments (the first face's edges 0-1, 2-0 and 2-3), less their ends.
    assert!(drawn >= 3 * 13, "{drawn} line pixels");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn point_lists_draw_one_pixel_per_point() {
    let _ = gpu_or_skip!();
    let points = |v: &[Vec2]| v.iter().map(|&p| Primitive::Point(p)).collect();
    let (drawn, img) = check_topology("topology_points.ron", points, EXTRA);
    // The four corners and the extra point.
    assert_eq!(drawn, 5);
    assert_eq!(img.pixels().filter(|p| p.0 == [255; 4]).count(), 5);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn transient_attachments_change_no_pixel() {
    let ctx = gpu_or_skip!();
    let size = (64, 64);
    let compile = || common::compile(&graph("transient.ron"), None);
    let plain = RenderOptions { reuse: false, ..Default::default() };
    let (r_plain, img_plain) = common::render_with(ctx, compile(), size, 0.0, plain);
    let transient = RenderOptions { transient_attachments: true, ..plain };
    let (r_transient, img_transient) = common::render_with(ctx, compile(), size, 0.0, transient);
    for name in ["msaa", "msaa_depth"] {
        assert!(r_plain.texture(name).is_some(), "`{name}` is an ordinary texture without the option");
        assert!(r_transient.texture(name).is_none(), "`{name}` is a transient attachment with the option");
    }
    assert!(img_plain == img_transient, "transient attachments changed the picture");

    // The picture depends on the depth attachment: two_boxes.ron draws the green box (front
    // face 0.5 wide at distance 3.5) and then the blue one behind it (1 wide at distance 5),
    // seen straight on from fov 50.
    let to_pixel =
        |half_width: f32, distance: f32| size.0 as f32 * 0.5 * (1.0 + half_width / distance / 25f32.to_radians().tan());
    let ring = ((to_pixel(0.5, 3.5) + to_pixel(1.0, 5.0)) * 0.5) as u32;
    assert_eq!(px(&img_plain, size.0 / 2, size.1 / 2), [0, 255, 0, 255], "the near box is in front");
    assert_eq!(px(&img_plain, ring, size.1 / 2), [0, 0, 255, 255], "the far box shows around it, at x = {ring}");
}

/// A pass that writes only a persistent texture no pass reads this frame is kept (once it was
/// culled as if its result died with the frame): after 3 frames the tally holds 3 steps.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_pass_writing_only_a_persistent_texture_is_not_culled() {
    let ctx = gpu_or_skip!();
    let (mut r, _) = render("persistent_unread.ron", (8, 8));
    assert!(r.compiled().plan.culled.is_empty(), "culled: {:?}", r.compiled().plan.culled);
    for frame in 2..=3 {
        render_frame(ctx, &mut r, &Frame { time: frame as f32, camera: None }).unwrap();
    }
    let tally = common::texture(ctx, &r, "tally");
    assert!(tally.pixels().all(|p| p.0 == [48, 24, 0, 255]), "{:?}", tally.get_pixel(0, 0));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_persistent_texture_accumulates_across_frames() {
    let ctx = gpu_or_skip!();
    let (mut r, mut img) = render("persistent.ron", (8, 8));
    // persistent.ron adds (16, 8, 0, 1) / 255 per frame to a texture that starts at zero;
    // alpha composes as src.a + dst.a * (1 - src.a) = 1.
    for frames in 1..=5u8 {
        if frames > 1 {
            img = render_frame(ctx, &mut r, &Frame { time: f32::from(frames), camera: None }).unwrap();
        }
        let want = [16 * frames, 8 * frames, 0, 255];
        assert!(
            img.pixels().all(|p| p.0 == want),
            "after {frames} frames: {:?}, expected {want:?}",
            img.get_pixel(0, 0)
        );
    }
}
