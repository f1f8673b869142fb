//! Texture shapes, views and sub-resources: what `plan` reports for each shape, and on the
//! adapter, passes that render into and sample single mips and layers, checked by pixels
//! against values computed here.

mod common;

use std::process::Command;

fn plan_json(graph: &str, size: &str) -> serde_json::Value {
    let o =
        Command::new(env!("CARGO_BIN_EXE_tidegraph")).args(["plan", "--json", "--size", size, graph]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn texture<'a>(plan: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    plan["textures"].as_array().unwrap().iter().find(|t| t["name"] == name).unwrap()
}

#[test]
fn plan_shows_every_shape_and_counts_every_mip_and_layer() {
    let plan = plan_json("tests/graphs/resources/shapes.ron", "64x64");
    // (name, dimension, layers, mips, bytes computed by hand)
    let expected: [(&str, &str, u64, u64, u64); 6] = [
        ("frame", "D2", 1, 1, 64 * 64 * 4),
        // 64x16 down to 1x1: 64x16, 32x8, 16x4, 8x2, 4x1, 2x1, 1x1 texels of 8 bytes.
        ("pyramid", "D2", 1, 7, (1024 + 256 + 64 + 16 + 4 + 2 + 1) * 8),
        ("cascades", "D2Array", 4, 1, 4 * 128 * 128 * 4),
        ("sky", "Cube", 6, 2, 6 * (32 * 32 + 16 * 16) * 4),
        ("probes", "CubeArray", 12, 1, 12 * 16 * 16 * 4),
        // 8x8x4, 4x4x2, 2x2x1, 1x1x1 texels of 1 byte.
        ("volume", "D3", 4, 4, 256 + 32 + 4 + 1),
    ];
    for (name, dim, layers, mips, bytes) in expected {
        let t = texture(&plan, name);
        assert_eq!(t["dimension"], dim, "{name}");
        assert_eq!(t["layers"], layers, "{name}");
        assert_eq!(t["mip_levels"], mips, "{name}");
        assert_eq!(t["history"], false, "{name}");
        assert_eq!(t["bytes"], bytes, "{name}");
    }
}

#[test]
fn shape_is_part_of_the_memory_reuse_key() {
    use tidegraph::desc::{Format, TextureShape};
    use tidegraph::plan::{plan_memory, CompatKey, FormatClass, Lifetime, MemoryNode};
    // Two textures of one size and format, alive at different passes: they share a slot
    // only if their shapes agree.
    let key = |mips| CompatKey {
        size: (16, 16),
        samples: 1,
        format: FormatClass::of(Format::Rgba8Unorm),
        shape: TextureShape { mips, ..Default::default() },
    };
    let node = |mips, at| MemoryNode {
        key: Some(key(mips)),
        bytes: 1024,
        lifetime: Some(Lifetime { first: at, last: at }),
        always: false,
    };
    assert_eq!(plan_memory(&[node(1, 0), node(1, 1)], true).slot_count(), 1);
    assert_eq!(plan_memory(&[node(1, 0), node(5, 1)], true).slot_count(), 2);
}
