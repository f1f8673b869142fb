//! Golden images, compared with FLIP. A missing golden fails; `TIDEGRAPH_BLESS=1` (re)writes
//! them. On failure the actual image and a FLIP error map are written beside the golden as
//! `<name>-actual.png` and `<name>-diff.png` (git-ignored).

mod common;

use std::path::Path;

/// Mean FLIP error above which an image fails. Lavapipe renders deterministically, so this
/// only absorbs rounding differences between driver builds.
const MEAN_FLIP_THRESHOLD: f32 = 0.01;
/// Set to 1 to write the goldens from this run.
const BLESS_ENV: &str = "TIDEGRAPH_BLESS";
const SIZE: (u32, u32) = (256, 144);

fn check(name: &str, actual: &image::RgbaImage) {
    let dir = common::repo().join("tests/golden");
    let golden = dir.join(format!("{name}.png"));
    if std::env::var(BLESS_ENV).as_deref() == Ok("1") {
        actual.save(&golden).unwrap();
        eprintln!("blessed {}", golden.display());
        return;
    }
    let expected = match image::open(&golden) {
        Ok(i) => i.to_rgb8(),
        Err(e) => {
            panic!("golden `{}` is missing or unreadable ({e}); run with {BLESS_ENV}=1 to write it", golden.display())
        }
    };
    let actual_rgb = image::DynamicImage::ImageRgba8(actual.clone()).to_rgb8();
    assert_eq!(expected.dimensions(), actual_rgb.dimensions(), "{name}: size differs from the golden");
    let (w, h) = expected.dimensions();
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, expected.as_raw());
    let test = nv_flip::FlipImageRgb8::with_data(w, h, actual_rgb.as_raw());
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    if mean > MEAN_FLIP_THRESHOLD {
        actual.save(dir.join(format!("{name}-actual.png"))).unwrap();
        let diff = error.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(w, h, diff.to_vec()).unwrap().save(dir.join(format!("{name}-diff.png"))).unwrap();
        panic!("{name}: mean FLIP error {mean:.4} exceeds {MEAN_FLIP_THRESHOLD}; see {name}-actual.png and {name}-diff.png in {}", dir.display());
    }
}

fn graph_goldens(graph: &str, textures: &[&str]) {
    let ctx = gpu_or_skip!();
    let path = common::repo().join("graphs").join(graph);
    let (r, frame) = common::render(ctx, &path, None, SIZE, 3.0);
    let stem = Path::new(graph).file_stem().unwrap().to_string_lossy().into_owned();
    check(&format!("{stem}_frame"), &frame);
    for t in textures {
        check(&format!("{stem}_{t}"), &common::texture(ctx, &r, t));
    }
}

#[test]
fn water_frame_reflection_and_refraction() {
    graph_goldens("water.ron", &["reflection", "refraction"]);
}

#[test]
fn postprocess_frame_and_glow() {
    graph_goldens("postprocess.ron", &["blur_v"]);
}

#[test]
fn mirror_floor_frame() {
    graph_goldens("mirror_floor.ron", &["reflection"]);
}

#[test]
fn a_changed_picture_fails_the_comparison() {
    // The comparison itself must be able to fail: a visibly different image exceeds it.
    let ctx = gpu_or_skip!();
    let path = common::repo().join("graphs/water.ron");
    let (_, a) = common::render(ctx, &path, None, SIZE, 3.0);
    let mut b = a.clone();
    for p in b.pixels_mut().take((SIZE.0 * SIZE.1 / 4) as usize) {
        p.0 = [255, 0, 255, 255];
    }
    let to_flip = |i: &image::RgbaImage| {
        let rgb = image::DynamicImage::ImageRgba8(i.clone()).to_rgb8();
        nv_flip::FlipImageRgb8::with_data(SIZE.0, SIZE.1, rgb.as_raw())
    };
    let error = nv_flip::flip(to_flip(&a), to_flip(&b), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    assert!(nv_flip::FlipPool::from_image(&error).mean() > MEAN_FLIP_THRESHOLD);
}
