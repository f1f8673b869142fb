//! Golden images, compared with FLIP. A missing golden fails; `TIDEGRAPH_BLESS=1` (re)writes
//! them. On failure the actual image and a FLIP error map are written beside the golden as
//! `<name>-actual.png` and `<name>-diff.png` (git-ignored).
//!
//! Two bounds: the mean FLIP error, which catches a change spread over the picture, and the
//! share of pixels above a per-pixel FLIP error, which catches a small local defect that the
//! mean averages away (a 16x16 patch is 0.7% of a 256x144 frame and moves the mean by about
//! 0.005).

mod common;

use std::path::Path;

use image::RgbaImage;

/// Mean FLIP error above which an image fails. Lavapipe renders deterministically, so this
/// only absorbs rounding differences between driver builds.
const MEAN_FLIP_THRESHOLD: f32 = 0.01;
/// A pixel whose FLIP error exceeds this is a visibly wrong pixel; rounding differences of a
/// few levels stay far below it.
const PIXEL_FLIP_THRESHOLD: f32 = 0.1;
/// At most this share of pixels may be visibly wrong: 0.2%, about 74 pixels of a 256x144
/// frame, a third of a 16x16 patch. The shipped goldens are at 0% on lavapipe.
const MAX_SHARE_ABOVE: f32 = 0.002;
/// Set to 1 to write the goldens from this run.
const BLESS_ENV: &str = "TIDEGRAPH_BLESS";
const SIZE: (u32, u32) = (256, 144);

/// What FLIP found between two images.
struct Comparison {
    mean: f32,
    /// Share of pixels whose error exceeds [`PIXEL_FLIP_THRESHOLD`].
    share_above: f32,
    error: nv_flip::FlipImageFloat,
}

impl Comparison {
    /// Ok if both bounds hold, else what was exceeded.
    fn verdict(&self) -> Result<(), String> {
        let mut broken = Vec::new();
        if self.mean > MEAN_FLIP_THRESHOLD {
            broken.push(format!("mean FLIP error {:.4} exceeds {MEAN_FLIP_THRESHOLD}", self.mean));
        }
        if self.share_above > MAX_SHARE_ABOVE {
            broken.push(format!(
                "{:.2}% of pixels have a FLIP error above {PIXEL_FLIP_THRESHOLD} (at most {:.2}% may)",
                self.share_above * 100.0,
                MAX_SHARE_ABOVE * 100.0
            ));
        }
        if broken.is_empty() {
            Ok(())
        } else {
            Err(broken.join("; "))
        }
    }
}

fn compare(expected: &RgbaImage, actual: &RgbaImage) -> Result<Comparison, String> {
    if expected.dimensions() != actual.dimensions() {
        return Err(format!("size {:?} differs from the golden's {:?}", actual.dimensions(), expected.dimensions()));
    }
    let (w, h) = expected.dimensions();
    let to_flip = |i: &RgbaImage| {
        let rgb = image::DynamicImage::ImageRgba8(i.clone()).to_rgb8();
        nv_flip::FlipImageRgb8::with_data(w, h, rgb.as_raw())
    };
    let error = nv_flip::flip(to_flip(expected), to_flip(actual), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let values = error.to_vec();
    let above = values.iter().filter(|&&e| e > PIXEL_FLIP_THRESHOLD).count();
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    Ok(Comparison { mean, share_above: above as f32 / values.len() as f32, error })
}

fn golden_path(name: &str) -> std::path::PathBuf {
    common::repo().join("tests/golden").join(format!("{name}.png"))
}

fn load_golden(name: &str) -> Result<RgbaImage, String> {
    let golden = golden_path(name);
    image::open(&golden).map(|i| i.to_rgba8()).map_err(|e| {
        format!("golden `{}` is missing or unreadable ({e}); run with {BLESS_ENV}=1 to write it", golden.display())
    })
}

/// Compares `actual` with golden `name`; on failure writes the actual image and the error map
/// beside the golden and says what failed. With `TIDEGRAPH_BLESS=1`, writes the golden.
fn check(name: &str, actual: &RgbaImage) -> Result<(), String> {
    let golden = golden_path(name);
    if std::env::var(BLESS_ENV).as_deref() == Ok("1") {
        actual.save(&golden).unwrap();
        eprintln!("blessed {}", golden.display());
        return Ok(());
    }
    let c = compare(&load_golden(name)?, actual).map_err(|e| format!("{name}: {e}"))?;
    eprintln!("{name}: mean FLIP {:.5}, {:.3}% of pixels above {PIXEL_FLIP_THRESHOLD}", c.mean, c.share_above * 100.0);
    c.verdict().map_err(|e| {
        let dir = golden.parent().unwrap();
        actual.save(dir.join(format!("{name}-actual.png"))).unwrap();
        let diff = c.error.apply_color_lut(&nv_flip::magma_lut());
        let (w, h) = actual.dimensions();
        image::RgbImage::from_raw(w, h, diff.to_vec()).unwrap().save(dir.join(format!("{name}-diff.png"))).unwrap();
        format!("{name}: {e}; see {name}-actual.png and {name}-diff.png in {}", dir.display())
    })
}

fn graph_goldens(graph: &str, textures: &[&str]) {
    let ctx = gpu_or_skip!();
    let path = common::repo().join("graphs").join(graph);
    let (r, frame) = common::render(ctx, &path, None, SIZE, 3.0);
    let stem = Path::new(graph).file_stem().unwrap().to_string_lossy().into_owned();
    let mut failures = Vec::new();
    failures.extend(check(&format!("{stem}_frame"), &frame).err());
    for t in textures {
        failures.extend(check(&format!("{stem}_{t}"), &common::texture(ctx, &r, t)).err());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn water_frame_reflection_and_refraction() {
    graph_goldens("water.ron", &["reflection", "refraction"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn postprocess_frame_and_glow() {
    graph_goldens("postprocess.ron", &["glow"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn mirror_floor_frame() {
    graph_goldens("mirror_floor.ron", &["reflection"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn harbour_frame_and_key_textures() {
    graph_goldens("harbour.ron", &["reflection", "refraction", "quay_reflection", "glow"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_changed_picture_fails_the_comparison() {
    // The comparison itself must be able to fail: a visibly different image exceeds it.
    let ctx = gpu_or_skip!();
    let (_, a) = common::render(ctx, &common::repo().join("graphs/water.ron"), None, SIZE, 3.0);
    let mut b = a.clone();
    for p in b.pixels_mut().take((SIZE.0 * SIZE.1 / 4) as usize) {
        p.0 = [255, 0, 255, 255];
    }
    let c = compare(&a, &b).unwrap();
    assert!(c.mean > MEAN_FLIP_THRESHOLD, "mean {}", c.mean);
    assert!(c.verdict().is_err());
}

/// The frame with a 16x16 patch at `(x, y)` replaced by the complement of its colours.
fn with_patch(img: &RgbaImage, x: u32, y: u32) -> RgbaImage {
    let mut out = img.clone();
    for py in y..y + 16 {
        for px in x..x + 16 {
            let p = out.get_pixel_mut(px, py);
            p.0 = [255 - p[0], 255 - p[1], 255 - p[2], 255];
        }
    }
    out
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_small_local_defect_fails_the_comparison() {
    // A 16x16 patch of changed colour in the rendered frame, at the centre and in a corner,
    // compared against the real golden: the share bound must catch it, though the mean
    // alone would let it pass.
    let ctx = gpu_or_skip!();
    let (_, frame) = common::render(ctx, &common::repo().join("graphs/water.ron"), None, SIZE, 3.0);
    let golden = load_golden("water_frame").unwrap();
    compare(&golden, &frame).unwrap().verdict().expect("the unchanged frame passes");
    for (x, y) in [(SIZE.0 / 2 - 8, SIZE.1 / 2 - 8), (0, 0), (SIZE.0 - 16, SIZE.1 - 16)] {
        let c = compare(&golden, &with_patch(&frame, x, y)).unwrap();
        eprintln!("patch at ({x}, {y}): mean FLIP {:.4}, {:.2}% above", c.mean, c.share_above * 100.0);
        let verdict = c.verdict();
        assert!(verdict.is_err(), "a 16x16 patch at ({x}, {y}) passed: mean {}, share {}", c.mean, c.share_above);
        assert!(verdict.unwrap_err().contains("of pixels have a FLIP error above"), "the share bound caught it");
        assert!(c.mean <= MEAN_FLIP_THRESHOLD, "the mean alone ({}) catches a 16x16 patch at ({x}, {y})", c.mean);
    }
}
