//! The water graph floats glTF models: `assets/scenes/buoy.ron` places `buoy.glb` across the
//! waterline of `graphs/water.ron`'s pool. Where the model must appear in the frame, in the
//! reflection (mirrored, below the plane) and in the refraction (only its submerged part) is
//! computed here from the scene file, the glTF file's nodes (read with the `gltf` crate) and
//! the camera, with glam's matrices.

mod common;

use glam::{Mat4, Vec3};

const SIZE: (u32, u32) = (256, 144);

/// The numbers of the tuple after `field: (` on the first line of `text` holding `line`.
fn tuple(text: &str, line: &str, field: &str) -> Vec<f32> {
    let l = text.lines().find(|l| l.contains(line)).unwrap_or_else(|| panic!("no line with {line}"));
    let start = l.find(&format!("{field}: (")).unwrap_or_else(|| panic!("no {field} in {l}")) + field.len() + 3;
    let end = start + l[start..].find(')').unwrap();
    l[start..end].split(',').map(|n| n.trim().parse().unwrap()).collect()
}

fn number(text: &str, line: &str, field: &str) -> f32 {
    let l = text.lines().find(|l| l.contains(line)).unwrap();
    let start = l.find(&format!("{field}: ")).unwrap() + field.len() + 2;
    let end = start + l[start..].find([',', ')']).unwrap();
    l[start..end].trim().parse().unwrap()
}

fn vec3(v: Vec<f32>) -> Vec3 {
    Vec3::new(v[0], v[1], v[2])
}

/// The buoy's ball in the world: its centre and radius.
fn ball() -> (Vec3, f32) {
    let scene = std::fs::read_to_string(common::repo().join("assets/scenes/buoy.ron")).unwrap();
    let at = vec3(tuple(&scene, "file: \"../models/buoy.glb\"", "translation"));
    let turn = tuple(&scene, "file: \"../models/buoy.glb\"", "rotation");
    assert_eq!(&turn[..2], [0.0, 0.0], "the test turns the model about z only");
    let model = Mat4::from_translation(at) * Mat4::from_rotation_z(turn[2].to_radians());
    let file = gltf::Gltf::open(common::repo().join("assets/models/buoy.glb")).unwrap();
    let node = |n: &str| file.nodes().find(|x| x.name() == Some(n)).unwrap().transform().decomposed();
    let (buoy, ball) = (node("buoy"), node("ball"));
    assert_eq!(ball.0, [0.0; 3], "the ball is centred on its parent");
    // A unit sphere under the ball node's scale.
    let mesh = file.meshes().find(|m| m.name() == Some("ball")).unwrap();
    let bounds = mesh.primitives().next().unwrap().bounding_box();
    assert_eq!((bounds.min, bounds.max), ([-1.0; 3], [1.0; 3]));
    let centre = model.transform_point3(Vec3::from(buoy.0));
    (centre, ball.2[0] * buoy.2[0])
}

/// The scene camera's view-projection at an aspect.
fn view_proj(aspect: f32) -> Mat4 {
    let scene = std::fs::read_to_string(common::repo().join("assets/scenes/buoy.ron")).unwrap();
    let (eye, target) = (vec3(tuple(&scene, "name: \"main\"", "eye")), vec3(tuple(&scene, "name: \"main\"", "target")));
    let fov = number(&scene, "name: \"main\"", "fov_y").to_radians();
    let (near, far) = (number(&scene, "name: \"main\"", "near"), number(&scene, "name: \"main\"", "far"));
    Mat4::perspective_rh(fov, aspect, near, far) * Mat4::look_at_rh(eye, target, Vec3::Y)
}

/// Pixel bounds (min x, min y, max x, max y) of the ball's surface points that `keep`
/// selects, moved by `place`, projected into an image of `size`.
fn projected(size: (u32, u32), keep: impl Fn(Vec3) -> bool, place: impl Fn(Vec3) -> Vec3) -> [f32; 4] {
    let (c, r) = ball();
    let vp = view_proj(size.0 as f32 / size.1 as f32);
    let mut b = [f32::MAX, f32::MAX, f32::MIN, f32::MIN];
    for i in 0..=64 {
        for j in 0..128 {
            let (theta, phi) = (std::f32::consts::PI * i as f32 / 64.0, std::f32::consts::TAU * j as f32 / 128.0);
            let p = c + r * Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            if !keep(p) {
                continue;
            }
            let ndc = vp.project_point3(place(p));
            let (x, y) = ((ndc.x * 0.5 + 0.5) * size.0 as f32, (0.5 - ndc.y * 0.5) * size.1 as f32);
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
        }
    }
    b
}

/// Pixels of the buoy's magenta (red and blue, little green).
fn magenta(img: &tidegraph::gpu::Image) -> Vec<(u32, u32)> {
    img.enumerate_pixels()
        .filter(|(_, _, p)| {
            let (r, g, b) = (u32::from(p[0]), u32::from(p[1]), u32::from(p[2]));
            r > 70 && b > 50 && r > 2 * g + 30 && b > 2 * g + 20
        })
        .map(|(x, y, _)| (x, y))
        .collect()
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_gltf_model_floats_in_the_water_reflected_and_refracted() {
    let ctx = gpu_or_skip!();
    let (graph, scene) = (common::repo().join("graphs/water.ron"), common::repo().join("assets/scenes/buoy.ron"));
    let (r, frame) = common::render(ctx, &graph, Some(&scene), SIZE, 0.0);
    let (reflection, refraction) = (common::texture(ctx, &r, "reflection"), common::texture(ctx, &r, "refraction"));
    for (name, img) in [("frame", &frame), ("reflection", &reflection), ("refraction", &refraction)] {
        img.save(format!("/tmp/tidegraph_buoy_{name}.png")).ok();
    }
    let (c, radius) = ball();
    assert!(c.y > 0.0 && c.y < radius, "the ball must cross the waterline: centre {c}, radius {radius}");

    // The frame: the ball above the water, where it projects, up to its top.
    let whole = projected(SIZE, |_| true, |p| p);
    let seen = magenta(&frame);
    assert!(seen.len() > 150, "only {} magenta pixels in the frame", seen.len());
    let got = common::pixel_bounds(&seen);
    assert!(common::inside(got, whole, 2.0), "the ball's pixels {got:?} fall outside its projection {whole:?}");
    assert!(got[1] <= whole[1] + 2.0, "the ball's top at row {} should reach row {}", got[1], whole[1]);

    // The reflection: what is above the plane, mirrored across it, at the reflection's size.
    let size = reflection.dimensions();
    let mirrored = projected(size, |p| p.y >= 0.0, |p| Vec3::new(p.x, -p.y, p.z));
    let seen = magenta(&reflection);
    assert!(seen.len() > 40, "only {} magenta pixels in the reflection", seen.len());
    let got = common::pixel_bounds(&seen);
    assert!(
        common::inside(got, mirrored, 1.5),
        "the reflected ball {got:?} falls outside its mirror image {mirrored:?}"
    );
    // The mirror image hangs down: its lowest row is the ball's mirrored top, below where the
    // ball itself would stand in that texture.
    let upright = projected(size, |p| p.y >= 0.0, |p| p);
    assert!(got[3] >= mirrored[3] - 2.0, "the mirrored top should reach row {}, got {}", mirrored[3], got[3]);
    assert!(got[3] > upright[3] + 3.0, "the reflection {got:?} is not below the upright ball {upright:?}");

    // The refraction: only what lies below the water (and the clip's bias, 0.08, above it).
    let under = projected(SIZE, |p| p.y <= 0.08, |p| p);
    let seen = magenta(&refraction);
    assert!(seen.len() > 40, "only {} magenta pixels in the refraction", seen.len());
    let got = common::pixel_bounds(&seen);
    assert!(common::inside(got, under, 1.5), "the refracted ball {got:?} falls outside its submerged part {under:?}");
    // The clip matters here: the whole ball reaches well above the submerged part.
    assert!(whole[1] < under[1] - 6.0, "the test cannot tell a clipped ball: {whole:?} vs {under:?}");
}
