//! Golden images, compared with FLIP. A missing golden fails; `TIDEGRAPH_BLESS=1` (re)writes
//! them, within a bound: each golden's move from old to new is printed and logged in
//! `tests/golden/blessed.log`, and a move beyond [`BLESS_MEAN_BOUND`] is refused unless
//! `TIDEGRAPH_BLESS=force`. On failure the actual image and a FLIP error map are written beside
//! the golden as `<name>-actual.png` and `<name>-diff.png` (git-ignored).
//!
//! Two bounds: the mean FLIP error, which catches a change spread over the picture, and the
//! share of pixels above a per-pixel FLIP error, which catches a small local defect that the
//! mean averages away (a 16x16 patch is 0.7% of a 256x144 frame). Colour and alpha are each
//! compared (alpha as a grey image), and both must pass.

mod common;

use std::io::Write;
use std::path::Path;

use image::RgbaImage;

/// Mean FLIP error above which an image fails. Lavapipe renders deterministically, so this
/// only absorbs rounding differences between driver builds and CPUs.
const MEAN_FLIP_THRESHOLD: f32 = 0.01;
/// A pixel whose FLIP error exceeds this is a visibly wrong pixel; rounding differences of a
/// few levels stay far below it.
const PIXEL_FLIP_THRESHOLD: f32 = 0.1;
/// At most this share of pixels may be visibly wrong: 0.2%, about 74 pixels of a 256x144
/// frame, a third of a 16x16 patch. The shipped goldens are at 0% on lavapipe.
const MAX_SHARE_ABOVE: f32 = 0.002;
/// Blessing refuses to move a golden further than this mean FLIP error (colour or alpha)
/// unless forced: a larger move is a different picture, to be looked at, not re-blessed
/// in passing.
const BLESS_MEAN_BOUND: f32 = 0.05;
/// `1` writes the goldens from this run within the bound; `force` writes them whatever moved.
const BLESS_ENV: &str = "TIDEGRAPH_BLESS";
const SIZE: (u32, u32) = (256, 144);

/// What FLIP found between two images, in colour and in alpha.
struct Comparison {
    mean: f32,
    /// Share of pixels whose error exceeds [`PIXEL_FLIP_THRESHOLD`].
    share_above: f32,
    alpha_mean: f32,
    alpha_share_above: f32,
    error: nv_flip::FlipImageFloat,
}

impl Comparison {
    /// Ok if every bound holds, else what was exceeded.
    fn verdict(&self) -> Result<(), String> {
        let mut broken = Vec::new();
        for (what, mean, share) in
            [("", self.mean, self.share_above), ("alpha: ", self.alpha_mean, self.alpha_share_above)]
        {
            if mean > MEAN_FLIP_THRESHOLD {
                broken.push(format!("{what}mean FLIP error {mean:.4} exceeds {MEAN_FLIP_THRESHOLD}"));
            }
            if share > MAX_SHARE_ABOVE {
                broken.push(format!(
                    "{what}{:.2}% of pixels have a FLIP error above {PIXEL_FLIP_THRESHOLD} (at most {:.2}% may)",
                    share * 100.0,
                    MAX_SHARE_ABOVE * 100.0
                ));
            }
        }
        if broken.is_empty() {
            Ok(())
        } else {
            Err(broken.join("; "))
        }
    }
}

/// FLIP of two RGB images: the error map, its mean and the share of pixels above the
/// per-pixel bound.
fn flip(w: u32, h: u32, expected: &[u8], actual: &[u8]) -> (nv_flip::FlipImageFloat, f32, f32) {
    let error = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, expected),
        nv_flip::FlipImageRgb8::with_data(w, h, actual),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let values = error.to_vec();
    let above = values.iter().filter(|&&e| e > PIXEL_FLIP_THRESHOLD).count();
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    (error, mean, above as f32 / values.len() as f32)
}

fn compare(expected: &RgbaImage, actual: &RgbaImage) -> Result<Comparison, String> {
    if expected.dimensions() != actual.dimensions() {
        return Err(format!("size {:?} differs from the golden's {:?}", actual.dimensions(), expected.dimensions()));
    }
    let (w, h) = expected.dimensions();
    let rgb = |i: &RgbaImage| i.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect::<Vec<u8>>();
    let alpha = |i: &RgbaImage| i.pixels().flat_map(|p| [p[3]; 3]).collect::<Vec<u8>>();
    let (error, mean, share_above) = flip(w, h, &rgb(expected), &rgb(actual));
    let (_, alpha_mean, alpha_share_above) = flip(w, h, &alpha(expected), &alpha(actual));
    Ok(Comparison { mean, share_above, alpha_mean, alpha_share_above, error })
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

/// Whether blessing may replace `old` by `new`: the line to log, or why not.
fn bless_move(name: &str, old: Option<&RgbaImage>, new: &RgbaImage, force: bool) -> Result<String, String> {
    let Some(old) = old else { return Ok(format!("{name}: new golden")) };
    let c = match compare(old, new) {
        Ok(c) => c,
        Err(e) if force => return Ok(format!("{name}: {e} (forced)")),
        Err(e) => return Err(format!("{name}: {e}; {BLESS_ENV}=force replaces it")),
    };
    let line = format!(
        "{name}: mean FLIP old to new {:.5} ({:.3}% of pixels above {PIXEL_FLIP_THRESHOLD}), alpha {:.5}",
        c.mean,
        c.share_above * 100.0,
        c.alpha_mean
    );
    let moved = c.mean.max(c.alpha_mean);
    if moved > BLESS_MEAN_BOUND && !force {
        return Err(format!("{line}: beyond the bound {BLESS_MEAN_BOUND}; look at it, then {BLESS_ENV}=force"));
    }
    Ok(if moved > BLESS_MEAN_BOUND { format!("{line} (forced)") } else { line })
}

/// Writes golden `name` under `TIDEGRAPH_BLESS`, within the bound; logs the move.
fn bless(name: &str, actual: &RgbaImage, force: bool) -> Result<(), String> {
    let golden = golden_path(name);
    let old = image::open(&golden).ok().map(|i| i.to_rgba8());
    let line = bless_move(name, old.as_ref(), actual, force)?;
    actual.save(&golden).map_err(|e| format!("{}: {e}", golden.display()))?;
    eprintln!("blessed {line}");
    let log = golden.with_file_name("blessed.log");
    let mut f = std::fs::OpenOptions::new().create(true).append(true).open(&log).map_err(|e| e.to_string())?;
    writeln!(f, "{line}").map_err(|e| e.to_string())
}

/// Compares `actual` with golden `name`; on failure writes the actual image and the error map
/// beside the golden and says what failed. With `TIDEGRAPH_BLESS`, writes the golden.
fn check(name: &str, actual: &RgbaImage) -> Result<(), String> {
    match std::env::var(BLESS_ENV).as_deref() {
        Ok("1") => return bless(name, actual, false),
        Ok("force") => return bless(name, actual, true),
        _ => {}
    }
    let golden = golden_path(name);
    let c = compare(&load_golden(name)?, actual).map_err(|e| format!("{name}: {e}"))?;
    eprintln!(
        "{name}: mean FLIP {:.5}, {:.3}% of pixels above {PIXEL_FLIP_THRESHOLD}; alpha {:.5}",
        c.mean,
        c.share_above * 100.0,
        c.alpha_mean
    );
    c.verdict().map_err(|e| {
        let dir = golden.parent().unwrap();
        actual.save(dir.join(format!("{name}-actual.png"))).unwrap();
        let diff = c.error.apply_color_lut(&nv_flip::magma_lut());
        let (w, h) = actual.dimensions();
        image::RgbImage::from_raw(w, h, diff.to_vec()).unwrap().save(dir.join(format!("{name}-diff.png"))).unwrap();
        format!("{name}: {e}; see {name}-actual.png and {name}-diff.png in {}", dir.display())
    })
}

/// A texture of the graph to compare: `name`, or `name.layer<L>` for one layer.
fn read_key_texture(ctx: &tidegraph::GpuContext, r: &tidegraph::Renderer, key: &str) -> RgbaImage {
    let Some((name, layer)) = key.split_once(".layer") else { return common::texture(ctx, r, key) };
    let texture = r.texture(name).unwrap_or_else(|| panic!("no texture `{name}`"));
    let level = tidegraph::gpu::Level { mip: 0, layer: layer.parse().unwrap() };
    tidegraph::gpu::read_texture_at(&ctx.device, &ctx.queue, texture, level).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders `frames` frames of a shipped graph, 1/30 s apart and ending at 3 s, and compares
/// the last frame and the key textures with their goldens.
fn graph_goldens(graph: &str, frames: u32, textures: &[&str]) {
    let ctx = gpu_or_skip!();
    let path = common::repo().join("graphs").join(graph);
    let options = tidegraph::gpu::RenderOptions { reuse: false, ..Default::default() };
    let mut r = tidegraph::Renderer::with_options(&ctx.device, &ctx.queue, common::compile(&path, None), SIZE, options)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut frame = None;
    for i in 0..frames {
        let time = 3.0 - (frames - 1 - i) as f32 / 30.0;
        let f = tidegraph::Frame { time, camera: None };
        frame = Some(tidegraph::headless::render_frame(ctx, &mut r, &f).unwrap_or_else(|e| panic!("{e}")));
    }
    let stem = Path::new(graph).file_stem().unwrap().to_string_lossy().into_owned();
    let mut failures = Vec::new();
    failures.extend(check(&format!("{stem}_frame"), &frame.unwrap()).err());
    for t in textures {
        failures.extend(check(&format!("{stem}_{t}"), &read_key_texture(ctx, &r, t)).err());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn water_frame_reflection_and_refraction() {
    graph_goldens("water.ron", 1, &["reflection", "refraction"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn postprocess_frame_and_glow() {
    graph_goldens("postprocess.ron", 1, &["glow"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn mirror_floor_frame() {
    graph_goldens("mirror_floor.ron", 1, &["reflection"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn harbour_frame_and_key_textures() {
    graph_goldens("harbour.ron", 1, &["reflection", "refraction", "quay_reflection", "glow"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn pbr_frame() {
    graph_goldens("pbr.ron", 1, &[]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn shadows_frame_a_cascade_and_a_cube_face() {
    graph_goldens("shadows.ron", 1, &["sun_shadow.layer1", "lamp_shadow.layer3"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn temporal_frame_and_motion_after_eight_frames() {
    graph_goldens("temporal.ron", 8, &["motion"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn ponds_frame_and_both_reflections() {
    graph_goldens("ponds.ron", 1, &["pond_reflection", "mirror_reflection", "pond_refraction"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn gpu_culling_frame() {
    graph_goldens("gpu_culling.ron", 1, &[]);
}

#[test]
fn blessing_refuses_a_large_move_unless_forced() {
    let old = RgbaImage::from_pixel(64, 64, image::Rgba([40, 90, 200, 255]));
    let mut near = old.clone();
    near.get_pixel_mut(3, 3).0 = [41, 90, 200, 255];
    let far = RgbaImage::from_pixel(64, 64, image::Rgba([200, 40, 40, 255]));
    let line = bless_move("g", Some(&old), &near, false).expect("a small move is blessed");
    assert!(line.contains("mean FLIP old to new"), "{line}");
    let refused = bless_move("g", Some(&old), &far, false).expect_err("a large move is refused");
    assert!(refused.contains("beyond the bound"), "{refused}");
    assert!(bless_move("g", Some(&old), &far, true).unwrap().ends_with("(forced)"));
    assert_eq!(bless_move("g", None, &far, false).unwrap(), "g: new golden");
    // Alpha counts: the same colours with another alpha are a large move.
    let mut clear = old.clone();
    clear.pixels_mut().for_each(|p| p[3] = 0);
    assert!(bless_move("g", Some(&old), &clear, false).is_err(), "an alpha change is caught");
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

/// A patch's edge: 144 pixels, 0.39% of the frame, twice the share bound.
const PATCH: u32 = 12;

/// The frame with a patch at `(x, y)` replaced by the complement of its colours.
fn with_patch(img: &RgbaImage, x: u32, y: u32) -> RgbaImage {
    let mut out = img.clone();
    for py in y..y + PATCH {
        for px in x..x + PATCH {
            let p = out.get_pixel_mut(px, py);
            p.0 = [255 - p[0], 255 - p[1], 255 - p[2], 255];
        }
    }
    out
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_small_local_defect_fails_the_comparison() {
    // A 12x12 patch of complemented colour, at the centre and in two corners: the share bound
    // must catch it, though the mean alone would let it pass. The patch's effect is measured
    // against this machine's own render, so it is the patch alone whatever the rasterizer
    // drew. FLIP's filters spread it a little: measured on lavapipe, the mean moves by at most
    // about 0.005 (half the mean bound) and 0.46% to 0.85% of pixels exceed the per-pixel bound
    // (two to four times the share bound); neither depends on the scene but at the patch.
    let ctx = gpu_or_skip!();
    let (_, frame) = common::render(ctx, &common::repo().join("graphs/water.ron"), None, SIZE, 3.0);
    compare(&frame, &frame).unwrap().verdict().expect("an image equals itself");
    for (x, y) in [(SIZE.0 / 2 - PATCH / 2, SIZE.1 / 2 - PATCH / 2), (0, 0), (SIZE.0 - PATCH, SIZE.1 - PATCH)] {
        let c = compare(&frame, &with_patch(&frame, x, y)).unwrap();
        eprintln!("patch at ({x}, {y}): mean FLIP {:.4}, {:.2}% above", c.mean, c.share_above * 100.0);
        let verdict = c.verdict();
        assert!(verdict.is_err(), "a patch at ({x}, {y}) passed: mean {}, share {}", c.mean, c.share_above);
        assert!(verdict.unwrap_err().contains("of pixels have a FLIP error above"), "the share bound caught it");
        assert!(c.mean <= MEAN_FLIP_THRESHOLD, "the mean alone ({}) catches a patch at ({x}, {y})", c.mean);
    }
}
