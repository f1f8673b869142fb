//! Valid graphs that once broke: each test is the smallest graph that showed the bug.

mod common;

use tidegraph::gpu::RenderOptions;

fn regression(name: &str) -> std::path::PathBuf {
    common::repo().join("tests/graphs/regressions").join(name)
}

/// An image file declared in any colour format is uploaded converted to it: copied texel for
/// texel into an 8-bit target, every format gives the file's own values in the channels it
/// keeps (16-bit floats hold 8-bit values exactly enough to round back). 32-bit floats are not
/// filterable, so this shader cannot bind them; the conversion's unit tests cover them.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn image_textures_upload_in_every_colour_format() {
    let ctx = gpu_or_skip!();
    let file = image::open(common::repo().join("assets/textures/water_normal.png")).unwrap().to_rgba8();
    let text = std::fs::read_to_string(regression("image_as.ron")).unwrap();
    for (format, channels) in [
        ("R8Unorm", 1),
        ("Rg8Unorm", 2),
        ("Rgba8Unorm", 4),
        ("Bgra8Unorm", 4),
        ("R16Float", 1),
        ("Rg16Float", 2),
        ("Rgba16Float", 4),
    ] {
        let path = regression(&format!("image_as_{format}.ron"));
        std::fs::write(&path, text.replace("FORMAT", format)).unwrap();
        let c = tidegraph::compile(&path, None);
        let _ = std::fs::remove_file(&path);
        let c = c.unwrap_or_else(|e| panic!("{format}: {e}"));
        let (_, out) = common::render_with(ctx, c, (64, 64), 0.0, RenderOptions::default());
        for (x, y, p) in out.enumerate_pixels() {
            let f = file.get_pixel(x, y);
            let want = [
                f[0],
                if channels >= 2 { f[1] } else { 0 },
                if channels >= 3 { f[2] } else { 0 },
                if channels == 4 { f[3] } else { 255 },
            ];
            assert_eq!(p.0, want, "{format}: texel ({x}, {y})");
        }
    }
}

/// The showcase renders with its normal map in any colour format (once a wgpu panic).
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_showcase_renders_with_its_normal_map_in_other_formats() {
    let ctx = gpu_or_skip!();
    let from = r#"(name: "water_normal", format: Rgba8Unorm,"#;
    for format in ["Rgba16Float", "R8Unorm", "Bgra8UnormSrgb"] {
        let to = format!(r#"(name: "water_normal", format: {format},"#);
        let g = common::shipped_variant("water.ron", &[(from, &to)]);
        let (_, img) = common::render(ctx, &g.path, None, (96, 54), 1.0);
        assert!(common::distinct_colors(&img) > 50, "{format}: a flat picture");
    }
}

/// An image texture in a depth format is refused where it is declared.
#[test]
fn an_image_in_a_depth_format_is_a_located_error() {
    let g = common::shipped_variant(
        "water.ron",
        &[(r#"(name: "water_normal", format: Rgba8Unorm,"#, r#"(name: "water_normal", format: Depth32Float,"#)],
    );
    let e = tidegraph::compile(&g.path, None).expect_err("a depth image must not validate").to_string();
    assert!(e.contains(":20:") && e.contains("error[E0304]"), "{e}");
    assert!(e.contains("which no image file converts to"), "{e}");
}

/// An sRGB render target and a later linear storage texture of the same size share memory,
/// and the frame is the one rendered without sharing.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn srgb_and_storage_textures_share_memory_and_render() {
    let ctx = gpu_or_skip!();
    let path = regression("srgb_then_storage.ron");
    let c = common::compile(&path, None);
    let t = |n: &str| c.graph.textures[n];
    let plan = c.memory_plan((32, 8), true);
    assert_eq!(plan.slot_of[t("painted")], plan.slot_of[t("stored")], "the two should share one texture");
    let shared = common::render_with(ctx, c, (32, 8), 0.0, RenderOptions::default()).1;
    let own = common::render_with(
        ctx,
        common::compile(&path, None),
        (32, 8),
        0.0,
        RenderOptions { reuse: false, ..Default::default() },
    )
    .1;
    assert!(shared == own, "sharing memory changed the picture");
    // Red is x / 32 at the pixel centre, through sRGB storage and back: within 8-bit rounding.
    for (x, _, p) in shared.enumerate_pixels() {
        let want = (x as f32 + 0.5) / 32.0 * 255.0;
        assert!((f32::from(p[0]) - want).abs() <= 3.0, "x {x}: red {} for {want}", p[0]);
        assert!(p[1].abs_diff(128) <= 2 && p[2].abs_diff(64) <= 2, "x {x}: {p:?}");
    }
}

/// A multisampled attachment resolved into another texture draws no "never read" warning,
/// and its resolve is the picture.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_resolved_msaa_attachment_is_not_unread() {
    let ctx = gpu_or_skip!();
    let c = common::compile(&regression("msaa_resolve.ron"), None);
    assert!(c.warnings.is_empty(), "{}", c.warnings);
    let (_, img) = common::render_with(ctx, c, (32, 8), 0.0, RenderOptions::default());
    let p = img.get_pixel(16, 4);
    assert!(p[0].abs_diff(131) <= 2 && p[1].abs_diff(128) <= 2 && p[2].abs_diff(64) <= 2, "{p:?}");
}

/// Nine colour targets, or more bytes per sample than WebGPU allows, are refused where the
/// pipeline declares them (the recorder once cut such passes to eight attachments).
#[test]
fn colour_target_limits_are_located_errors() {
    for (file, message) in [
        ("too_many_targets.ron", "has 9 colour targets; at most 8 are allowed"),
        ("too_many_target_bytes.ron", "take 48 bytes per sample; at most 32 are allowed"),
    ] {
        let e = tidegraph::check(common::repo().join("tests/bad").join(file)).expect_err(file).to_string();
        assert!(e.contains("error[E0600]") && e.contains(message), "{file}: {e}");
    }
}

/// A texture whose level 0 only a copy writes, then `GenerateMips`: validated, it once failed
/// at render with a raw wgpu error, since usage inference left out that mip generation draws
/// into the levels. The 1x1 level is the mean of the copied 8x8 ramps and checkerboard
/// (`fill.wgsl`: red and green (x + 0.5) / 16, blue 0 or 1), about (0.25, 0.25, 0.5).
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_copied_level_0_gets_its_mips_generated() {
    let ctx = gpu_or_skip!();
    let (_, out) = common::render(ctx, &regression("copy_then_mips.ron"), None, (1, 1), 0.0);
    let want = [0.25 * 255.0, 0.25 * 255.0, 0.5 * 255.0, 255.0];
    for (c, (&got, want)) in out.get_pixel(0, 0).0.iter().zip(want).enumerate() {
        // Three levels of 8-bit rounding at most.
        assert!((f32::from(got) - want).abs() <= 3.0, "channel {c}: {got}, expected about {want}");
    }
}
