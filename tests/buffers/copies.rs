//! Copy passes with buffer ends: bytes between buffers, rows of texels between buffers and
//! textures. The bytes read back are compared with what the test computes from the fill
//! pattern itself.

use crate::{common, gpu_or_skip};

/// What `copy_fill.wgsl` writes: byte j is j % 251.
fn source_byte(j: usize) -> u8 {
    (j % 251) as u8
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn copies_move_the_bytes_between_buffers_and_textures() {
    let ctx = gpu_or_skip!();
    let path = common::repo().join("tests/graphs/buffers/copies.ron");
    let (r, _) = common::render(ctx, &path, None, (4, 4), 0.0);
    let read = |name: &str| r.read_buffer(&ctx.device, &ctx.queue, name).unwrap().unwrap();

    // 16 bytes from offset 8 of `source` at offset 4 of `words`; the rest stays zero.
    let words = read("words");
    let mut want = vec![0u8; 64];
    for k in 0..16 {
        want[4 + k] = source_byte(8 + k);
    }
    assert_eq!(words, want);

    // `source` into the 5x3 image: row y starts at 256 * y (a row's 20 bytes rounded up).
    let image = common::texture(ctx, &r, "image");
    for (x, y, p) in image.enumerate_pixels() {
        let at = 256 * y as usize + 4 * x as usize;
        let want: Vec<u8> = (0..4).map(|k| source_byte(at + k)).collect();
        assert_eq!(p.0.to_vec(), want, "texel ({x}, {y})");
    }

    // The image's 3x2 texels from (1, 1) into `rows` at offset 4, rows 512 bytes apart.
    let rows = read("rows");
    let mut want = vec![0u8; 2048];
    for r in 0..2 {
        for c in 0..3 {
            let (x, y) = (1 + c, 1 + r);
            for k in 0..4 {
                want[4 + 512 * r + 4 * c + k] = source_byte(256 * y + 4 * x + k);
            }
        }
    }
    assert_eq!(rows, want);
}

#[test]
fn copies_are_ordered_as_readers_of_the_source_and_writers_of_the_destination() {
    let c = common::compile(&common::repo().join("tests/graphs/buffers/copies.ron"), None);
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    let at = |n: &str| order.iter().position(|p| *p == n).unwrap_or_else(|| panic!("{n} not scheduled: {order:?}"));
    assert!(at("fill") < at("some_words") && at("fill") < at("upload"), "{order:?}");
    assert!(at("upload") < at("download"), "{order:?}");
    assert!(at("download") < at("gather") && at("some_words") < at("gather"), "{order:?}");
}
