//! The memory planner: planned bytes equal the optimum, and no two textures alive at one
//! pass share a slot, on synthetic graphs and random ones; on the adapter, reuse changes no
//! pixel.

mod common;

use tidegraph::desc::Format;
use tidegraph::plan::{
    peak, plan_memory, schedule, CompatKey, FormatClass, MemoryNode, MemoryPlan, NameOrder, PassNode, Residency,
    TextureNode, WriteMode,
};

/// A synthetic graph: textures with a size class and residency, passes over them.
struct Synthetic {
    textures: Vec<(u32, Format, Residency)>,
    passes: Vec<(String, PassNode)>,
    output: usize,
}

fn plan(s: &Synthetic) -> (tidegraph::plan::Plan, MemoryPlan) {
    let nodes: Vec<TextureNode> = s.textures.iter().map(|t| TextureNode { residency: t.2 }).collect();
    let passes: Vec<PassNode> = s.passes.iter().map(|p| p.1.clone()).collect();
    let names = NameOrder::new(s.passes.iter().map(|p| p.0.as_str()));
    let plan = schedule(&nodes, &passes, s.output, &names).unwrap_or_else(|e| panic!("{e:?}"));
    let memory: Vec<MemoryNode> = s
        .textures
        .iter()
        .enumerate()
        .map(|(i, &(size, format, residency))| MemoryNode {
            key: (residency == Residency::Transient && i != s.output).then(|| CompatKey {
                size: (size, size),
                samples: 1,
                format: FormatClass::of(format),
            }),
            bytes: u64::from(size) * u64::from(size) * format.bytes_per_texel(),
            lifetime: plan.lifetimes[i],
            always: i == s.output,
        })
        .collect();
    let m = plan_memory(&memory, true);
    (plan, m)
}

/// The two properties, checked independently of the planner's own arithmetic.
fn check(s: &Synthetic) -> MemoryPlan {
    let (plan, m) = plan(s);
    for slot in m.slots() {
        for (i, &a) in slot.iter().enumerate() {
            for &b in &slot[i + 1..] {
                let (la, lb) = (plan.lifetimes[a].unwrap(), plan.lifetimes[b].unwrap());
                assert!(!la.overlaps(&lb), "t{a} {la:?} and t{b} {lb:?} share a slot");
                assert_eq!(s.textures[a].0, s.textures[b].0, "different sizes share a slot");
                assert_eq!(FormatClass::of(s.textures[a].1), FormatClass::of(s.textures[b].1));
            }
        }
    }
    // The optimum, recomputed here from the lifetimes: per compatible group, its peak.
    let mut optimal = 0;
    let mut groups: std::collections::BTreeMap<(u32, FormatClass), Vec<usize>> = Default::default();
    for (i, t) in s.textures.iter().enumerate() {
        if plan.lifetimes[i].is_none() && i != s.output {
            continue;
        }
        let bytes = u64::from(t.0) * u64::from(t.0) * t.1.bytes_per_texel();
        if t.2 == Residency::Transient && i != s.output {
            groups.entry((t.0, FormatClass::of(t.1))).or_default().push(i);
        } else {
            optimal += bytes;
        }
    }
    for ((size, _), members) in &groups {
        let bytes = u64::from(*size) * u64::from(*size) * s.textures[members[0]].1.bytes_per_texel();
        optimal += peak(members.iter().map(|&t| plan.lifetimes[t].unwrap())) as u64 * bytes;
    }
    assert_eq!(m.optimal_bytes, optimal);
    assert_eq!(m.planned_bytes, m.optimal_bytes, "planned {} is not the optimum {}", m.planned_bytes, m.optimal_bytes);
    assert!(m.planned_bytes <= m.naive_bytes);
    m
}

fn pass(name: String, reads: &[usize], writes: &[usize]) -> (String, PassNode) {
    let writes = writes.iter().map(|&t| (t, WriteMode::Clear)).collect();
    (name, PassNode { reads: reads.into(), writes, after: Default::default() })
}

const RGBA: Format = Format::Rgba8Unorm;

#[test]
fn chain_reuses_two_textures() {
    let n = 20;
    let mut s = Synthetic { textures: vec![(64, RGBA, Residency::Transient); n + 1], passes: vec![], output: n };
    s.passes.push(pass("p00".into(), &[], &[0]));
    for i in 1..=n {
        s.passes.push(pass(format!("p{i:02}"), &[i - 1], &[i]));
    }
    let m = check(&s);
    assert_eq!(m.slot_count(), 3, "two ping-pong slots plus the output");
}

#[test]
fn diamond_and_wide_fan() {
    // a -> (b, c) -> d
    let s = Synthetic {
        textures: vec![(32, RGBA, Residency::Transient); 4],
        passes: vec![
            pass("a".into(), &[], &[0]),
            pass("b".into(), &[0], &[1]),
            pass("c".into(), &[0], &[2]),
            pass("d".into(), &[1, 2], &[3]),
        ],
        output: 3,
    };
    check(&s);
    // 50 independent passes feeding one: all alive at the end, no reuse possible.
    let n = 50;
    let mut s = Synthetic { textures: vec![(16, RGBA, Residency::Transient); n + 1], passes: vec![], output: n };
    for i in 0..n {
        s.passes.push(pass(format!("w{i:02}"), &[], &[i]));
    }
    s.passes.push(pass("final".into(), &(0..n).collect::<Vec<_>>(), &[n]));
    let m = check(&s);
    assert_eq!(m.planned_bytes, m.naive_bytes);
}

#[test]
fn formats_sizes_and_persistence_keep_textures_apart() {
    let s = Synthetic {
        textures: vec![
            (64, Format::Rgba8Unorm, Residency::Transient),
            (64, Format::Rgba8UnormSrgb, Residency::Transient), // view-compatible with 0
            (64, Format::Rgba16Float, Residency::Transient),
            (32, Format::Rgba8Unorm, Residency::Transient),
            (64, Format::Rgba8Unorm, Residency::Persistent),
            (64, Format::Rgba8Unorm, Residency::Transient),
        ],
        passes: vec![
            pass("a".into(), &[], &[0]),
            pass("b".into(), &[0], &[1]),
            pass("c".into(), &[1], &[2]),
            pass("d".into(), &[2], &[3]),
            pass("e".into(), &[3], &[4]),
            pass("f".into(), &[4], &[5]),
        ],
        output: 5,
    };
    let m = check(&s);
    assert_eq!(m.slot_of[4], m.slots().position(|sl| sl == [4]), "a persistent texture is never shared");
}

/// xorshift, so the property test is the same on every run.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

#[test]
fn random_graphs_plan_optimally_without_overlaps() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let sizes = [16, 32, 64];
    let formats = [Format::Rgba8Unorm, Format::Rgba8UnormSrgb, Format::Rgba16Float, Format::R32Float];
    for _ in 0..300 {
        let n = 2 + rng.below(40);
        // Texture i is written by pass i and read by some later passes: always a DAG.
        let mut textures: Vec<(u32, Format, Residency)> = (0..n)
            .map(|_| {
                let r = if rng.below(10) == 0 { Residency::Persistent } else { Residency::Transient };
                (sizes[rng.below(3)], formats[rng.below(4)], r)
            })
            .collect();
        textures[n - 1].2 = Residency::Transient;
        let passes: Vec<(String, PassNode)> = (0..n)
            .map(|i| {
                let reads: Vec<usize> = (0..i).filter(|_| rng.below(4) == 0).take(4).collect();
                pass(format!("p{:03}", rng.below(1000) * 1000 + i), &reads, &[i])
            })
            .collect();
        check(&Synthetic { textures, passes, output: n - 1 });
    }
}

#[test]
fn shipped_graphs_plan_optimally_and_one_saves_memory() {
    let mut saved = false;
    for g in ["water.ron", "postprocess.ron", "mirror_floor.ron"] {
        let c = common::compile(&common::repo().join("graphs").join(g), None);
        let m = c.memory_plan((3840, 2160), true);
        assert_eq!(m.planned_bytes, m.optimal_bytes, "{g}");
        saved |= m.planned_bytes < m.naive_bytes;
        assert_eq!(c.memory_plan((3840, 2160), false).planned_bytes, m.naive_bytes, "{g}");
    }
    assert!(saved, "no shipped graph finds any reuse");
}

#[test]
fn reuse_changes_no_pixel_of_any_shipped_graph() {
    let ctx = gpu_or_skip!();
    for g in ["water.ron", "postprocess.ron", "mirror_floor.ron"] {
        let path = common::repo().join("graphs").join(g);
        let on = tidegraph::gpu::RenderOptions::default();
        let off = tidegraph::gpu::RenderOptions { reuse: false, ..on };
        let (r, a) = common::render_with(ctx, common::compile(&path, None), (160, 90), 2.0, on);
        let (_, b) = common::render_with(ctx, common::compile(&path, None), (160, 90), 2.0, off);
        assert!(a == b, "{g}: reuse changed the image");
        if g == "postprocess.ron" {
            assert!(r.memory_plan().slots().any(|s| s.len() > 1), "the bloom chain should share a texture");
            assert!(r.texture("bright").is_none(), "a shared texture is not offered for reading");
        }
    }
}
