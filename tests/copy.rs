//! Copy passes: regions between mip levels and layers, checked by pixels against values
//! computed here; ordered like other passes; sizes only known at an output size refused on
//! the device with a clear error.

mod common;

fn unorm(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// fill.wgsl's texel (x, y), as 8 bits.
fn fill(x: u32, y: u32) -> [u8; 4] {
    [unorm((x as f32 + 0.5) / 16.0), unorm((y as f32 + 0.5) / 16.0), ((x + y) % 2 * 255) as u8, 255]
}

/// copy.ron with some text replaced, in a temporary directory.
fn variant(edits: &[(&str, &str)]) -> common::TempGraph {
    let mut text = std::fs::read_to_string(common::repo().join("tests/graphs/resources/copy.ron")).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "`{from}` is not in copy.ron");
        text = text.replace(from, to);
    }
    common::temp_files(&[("copy.ron", &text.replace("../../shaders", "{repo}/tests/shaders"))])
}

#[test]
fn copies_are_ordered_by_what_they_read_and_write() {
    let c = common::compile(&common::repo().join("tests/graphs/resources/copy.ron"), None);
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    assert_eq!(order, ["c_fill", "b_whole", "d_clear", "a_region", "e_show"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_region_lands_in_one_mip_of_one_layer_over_what_was_there() {
    let ctx = gpu_or_skip!();
    let (r, img) = common::render(ctx, &common::repo().join("tests/graphs/resources/copy.ron"), None, (8, 8), 0.0);
    let background = [unorm(0.2), unorm(0.4), unorm(0.6), 255];
    for y in 0..8 {
        for x in 0..8 {
            // 6x5 texels from (4, 2) of the whole copy, at (1, 2) of mip 1 of layer 1.
            let inside = (1..7).contains(&x) && (2..7).contains(&y);
            let want = if inside { fill(4 + x - 1, 2 + y - 2) } else { background };
            assert_eq!(img.get_pixel(x, y).0, want, "pixel ({x}, {y})");
        }
    }
    // The whole copy is the source, texel for texel.
    let whole = common::texture(ctx, &r, "whole");
    for y in 0..16 {
        for x in 0..16 {
            assert_eq!(whole.get_pixel(x, y).0, fill(x, y), "whole ({x}, {y})");
        }
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn sizes_known_only_at_an_output_size_are_checked_on_the_device() {
    let ctx = gpu_or_skip!();
    // `whole` follows the output: at 16x16 the copy fits, at 20x16 it does not.
    let g = variant(&[(
        r#"name: "whole", format: Rgba8Unorm, size: Fixed(16, 16)"#,
        r#"name: "whole", format: Rgba8Unorm"#,
    )]);
    let compiled = || tidegraph::compile(&g.path, None).unwrap_or_else(|e| panic!("{e}"));
    let ok = tidegraph::gpu::Renderer::new(&ctx.device, &ctx.queue, compiled(), (16, 16));
    assert!(ok.is_ok(), "{:?}", ok.err().map(|e| e.to_string()));
    let err = tidegraph::gpu::Renderer::new(&ctx.device, &ctx.queue, compiled(), (20, 16)).err().expect("refused");
    let text = err.to_string();
    assert!(
        text.contains("copy `b_whole` from `src` to `whole`") && text.contains("16x16") && text.contains("20x16"),
        "{text}"
    );
}
