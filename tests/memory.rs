//! The memory planner: planned bytes equal the optimum, and no two textures alive at one
//! pass share a slot, on synthetic graphs and random ones; on the adapter, reuse changes no
//! pixel and no texture that keeps its own memory.
//!
//! The optimum and the lifetimes are computed here, not by the planner's code: lifetimes
//! from the schedule's order and each pass's reads and writes ([`own_lifetimes`]), the
//! optimum by trying every assignment of textures to slots ([`brute_force_optimum`]).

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
                shape: Default::default(),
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
    let touches: Vec<Vec<usize>> = s.passes.iter().map(|(_, p)| touched(p)).collect();
    let life = own_lifetimes(&touches, &plan.order, s.textures.len());
    for (t, l) in life.iter().enumerate() {
        let expected = plan.lifetimes[t].map(|l| (l.first, l.last));
        assert_eq!(*l, expected, "t{t}: the planner's lifetime differs from the one computed here");
        assert_eq!(m.slot_of[t].is_some(), l.is_some() || t == s.output, "t{t}: allocated iff used (or the output)");
    }
    for slot in m.slots() {
        for (i, &a) in slot.iter().enumerate() {
            for &b in &slot[i + 1..] {
                let (la, lb) = (life[a].unwrap(), life[b].unwrap());
                assert!(disjoint(la, lb), "t{a} {la:?} and t{b} {lb:?} share a slot");
                assert_eq!(s.textures[a].0, s.textures[b].0, "different sizes share a slot");
                assert_eq!(own_class(s.textures[a].1), own_class(s.textures[b].1), "t{a} and t{b}: formats differ");
            }
        }
    }
    let shareable = (0..s.textures.len()).filter(|&t| shareable(s, t) && life[t].is_some()).count();
    if shareable <= 9 {
        let (fixed, items) = search_items(s, &life);
        let best = fixed + brute_force_optimum(&items);
        assert_eq!(m.planned_bytes, best, "planned {} bytes, the exhaustive search finds {best}", m.planned_bytes);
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
    let writes = writes.iter().map(|&t| (t.into(), WriteMode::Clear)).collect();
    let reads = reads.iter().map(|&t| t.into()).collect();
    (name, PassNode { reads, writes, after: Default::default() })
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

/// Textures a pass reads or writes.
fn touched(p: &PassNode) -> Vec<usize> {
    p.reads.iter().map(|r| r.texture).chain(p.writes.iter().map(|w| w.0.texture)).collect()
}

/// First and last position in the schedule.
type Life = (usize, usize);

/// Per texture, the first and last position in `order` of a pass that touches it.
fn own_lifetimes(touches: &[Vec<usize>], order: &[usize], textures: usize) -> Vec<Option<Life>> {
    let mut out = vec![None; textures];
    for (pos, &p) in order.iter().enumerate() {
        for &t in &touches[p] {
            let l: &mut Life = out[t].get_or_insert((pos, pos));
            l.1 = pos;
        }
    }
    out
}

fn disjoint(a: Life, b: Life) -> bool {
    a.1 < b.0 || b.1 < a.0
}

/// A format up to sRGB-ness (such formats are view-compatible), by its name.
fn own_class(f: Format) -> String {
    format!("{f:?}").trim_end_matches("Srgb").to_string()
}

/// Bytes per texel of the formats these tests use.
fn texel_bytes(f: Format) -> u64 {
    match format!("{f:?}").as_str() {
        "R8Unorm" => 1,
        "Rg8Unorm" | "R16Float" | "Depth16Unorm" => 2,
        "Rgba8Unorm" | "Rgba8UnormSrgb" | "Bgra8Unorm" | "Bgra8UnormSrgb" | "R32Float" | "Rg16Float" => 4,
        "Depth24Plus" | "Depth32Float" => 4,
        "Rgba16Float" => 8,
        "Rgba32Float" => 16,
        other => panic!("no texel size for {other} in this test's table"),
    }
}

fn shareable(s: &Synthetic, t: usize) -> bool {
    s.textures[t].2 == Residency::Transient && t != s.output
}

/// A texture the search may place: its class (only equal classes share), bytes, lifetime.
type Item = (String, u64, Life);

/// The bytes of unshareable allocated textures, and the shareable ones for the search.
fn search_items(s: &Synthetic, life: &[Option<Life>]) -> (u64, Vec<Item>) {
    let (mut fixed, mut items) = (0, Vec::new());
    for (t, &(size, format, _)) in s.textures.iter().enumerate() {
        let bytes = u64::from(size) * u64::from(size) * texel_bytes(format);
        match life[t] {
            Some(l) if shareable(s, t) => items.push((format!("{size} {}", own_class(format)), bytes, l)),
            Some(_) => fixed += bytes,
            None if t == s.output => fixed += bytes,
            None => {}
        }
    }
    (fixed, items)
}

/// The fewest bytes over every assignment of `items` to slots, where a slot holds items of
/// one class whose lifetimes are pairwise disjoint and costs one item's bytes: each item in
/// turn joins each slot it fits or opens a new one (all set partitions that are valid).
fn brute_force_optimum(items: &[Item]) -> u64 {
    fn go(items: &[Item], i: usize, slots: &mut Vec<Vec<usize>>, cost: u64, best: &mut u64) {
        if i == items.len() {
            *best = (*best).min(cost);
            return;
        }
        for s in 0..slots.len() {
            let fits = slots[s].iter().all(|&j| items[j].0 == items[i].0 && disjoint(items[j].2, items[i].2));
            if fits {
                slots[s].push(i);
                go(items, i + 1, slots, cost, best);
                slots[s].pop();
            }
        }
        slots.push(vec![i]);
        go(items, i + 1, slots, cost + items[i].1, best);
        slots.pop();
    }
    let mut best = u64::MAX;
    go(items, 0, &mut Vec::new(), 0, &mut best);
    best
}

#[test]
fn the_brute_force_search_finds_known_optima() {
    // Its own check: a chain of three textures of one class fits two slots; two classes never
    // share; overlapping lifetimes never share.
    let item = |c: &str, l: Life| (c.to_string(), 100, l);
    assert_eq!(brute_force_optimum(&[item("a", (0, 1)), item("a", (1, 2)), item("a", (2, 3))]), 200);
    assert_eq!(brute_force_optimum(&[item("a", (0, 0)), item("b", (1, 1))]), 200);
    assert_eq!(brute_force_optimum(&[item("a", (0, 5)), item("a", (2, 3)), item("a", (6, 7))]), 200);
    assert_eq!(brute_force_optimum(&[]), 0);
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
fn small_random_graphs_match_the_brute_force_optimum() {
    // Up to 7 shareable textures of 2 or 3 classes (size, format up to sRGB), sometimes a
    // persistent one, passes reading random earlier textures (some culled): small enough to
    // try every assignment. `check` compares the planner with the search.
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let classes = [
        (16, Format::Rgba8Unorm),
        (16, Format::Rgba8UnormSrgb), // the class of the one above
        (16, Format::Rgba16Float),
        (32, Format::Rgba8Unorm),
        (16, Format::R32Float),
    ];
    let (mut graphs, mut saving) = (0, 0);
    for _ in 0..3000 {
        // 2 or 3 classes (entries 0 and 1 are one class).
        let pools: [&[usize]; 5] = [&[0, 1, 2], &[0, 3], &[1, 2, 3], &[0, 2, 4], &[2, 3, 4]];
        let pool: Vec<(u32, Format)> = pools[rng.below(5)].iter().map(|&c| classes[c]).collect();
        let n = 2 + rng.below(7);
        let mut textures: Vec<(u32, Format, Residency)> = (0..n)
            .map(|_| {
                // Half of them in the pool's first class, so that there is something to share.
                let (size, format) = pool[if rng.below(2) == 0 { 0 } else { rng.below(pool.len()) }];
                let r = if rng.below(12) == 0 { Residency::Persistent } else { Residency::Transient };
                (size, format, r)
            })
            .collect();
        textures[n - 1].2 = Residency::Transient;
        let passes: Vec<(String, PassNode)> = (0..n)
            .map(|i| {
                // Mostly the texture just before (short lifetimes, which can share), some
                // earlier ones (long lifetimes, which cannot); the last pass reads more, so
                // that fewer passes are culled.
                let odds = if i == n - 1 { 2 } else { 5 };
                let reads: Vec<usize> = (0..i)
                    .rev()
                    .filter(|&j| (j + 1 == i && rng.below(4) > 0) || rng.below(odds) == 0)
                    .take(3)
                    .collect();
                pass(format!("p{:02}{i}", rng.below(100)), &reads, &[i])
            })
            .collect();
        let s = Synthetic { textures, passes, output: n - 1 };
        let m = check(&s);
        graphs += 1;
        saving += usize::from(m.planned_bytes < m.naive_bytes);
    }
    eprintln!("{saving} of {graphs} small random graphs reuse memory");
    // Many of them must share memory, or the comparison proves little.
    assert!(saving * 4 > graphs, "only {saving} of {graphs} graphs reuse any memory");
}

/// A shipped graph's textures, passes and schedule as this test sees them, read from the
/// description: what each pass touches (attachments, resolves, depth, inputs), each texture's
/// class and bytes at `size`, and whether it may share.
fn shipped_search(c: &tidegraph::Compiled, size: (u32, u32)) -> (u64, Vec<Item>, Vec<Option<Life>>) {
    use tidegraph::desc::{Input, Mips, PassDesc, SizeDesc, TextureKind};
    let g = &c.graph.desc;
    let index = |name: &str| g.textures.iter().position(|t| t.name == name).unwrap();
    let touches: Vec<Vec<usize>> = g
        .passes
        .iter()
        .map(|p| {
            let mut t: Vec<usize> = p
                .inputs()
                .iter()
                .filter_map(|i| match i {
                    Input::Texture { texture, .. } | Input::Storage { texture, .. } => Some(index(texture)),
                    _ => None,
                })
                .collect();
            if let PassDesc::Render(r) = p {
                for a in &r.color {
                    t.push(index(&a.texture));
                    t.extend(a.resolve.as_deref().map(index));
                }
                t.extend(r.depth.as_ref().map(|d| index(&d.texture)));
            }
            t
        })
        .collect();
    // Pass ids in the plan are positions in the description's pass list.
    let life = own_lifetimes(&touches, &c.plan.order, g.textures.len());
    let output = index(&g.output);
    let (mut fixed, mut items) = (0, Vec::new());
    for (t, d) in g.textures.iter().enumerate() {
        let (w, h) = match (&d.kind, d.size) {
            (TextureKind::Image(_), _) => image::image_dimensions(c.graph.image_paths[t].as_ref().unwrap()).unwrap(),
            (_, SizeDesc::Output) => size,
            (_, SizeDesc::Scale(f)) => ((size.0 as f32 * f).ceil() as u32, (size.1 as f32 * f).ceil() as u32),
            (_, SizeDesc::Fixed(w, h)) => (w, h),
        };
        // Every mip level counts: each halves the edges, rounding down, down to 1.
        let mips = match d.mips {
            Mips::Levels(n) => n,
            Mips::Full => 32 - w.max(h).leading_zeros(),
        };
        let texels: u64 = (0..mips).map(|m| u64::from((w >> m).max(1)) * u64::from((h >> m).max(1))).sum();
        // A history texture is two copies.
        let copies = if matches!(d.kind, TextureKind::History { .. }) { 2 } else { 1 };
        // Every layer (cube faces, cascades) counts too; textures share only with their shape.
        let layers = u64::from(d.layer_count());
        let bytes = texels * layers * texel_bytes(d.format) * u64::from(d.samples) * copies;
        let image = matches!(d.kind, TextureKind::Image(_));
        match life[t] {
            Some(l) if d.kind == TextureKind::Transient && t != output => items.push((
                format!("{w}x{h}x{} {} {mips} mips {:?} {layers}", d.samples, own_class(d.format), d.dimension),
                bytes,
                l,
            )),
            Some(_) => fixed += bytes,
            None if t == output || image => fixed += bytes,
            None => {}
        }
    }
    (fixed, items, life)
}

fn shipped_graphs() -> Vec<std::path::PathBuf> {
    let mut graphs: Vec<_> = std::fs::read_dir(common::repo().join("graphs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    graphs.sort();
    assert!(graphs.len() >= 3);
    graphs
}

#[test]
fn shipped_graphs_match_the_brute_force_optimum() {
    for path in shipped_graphs() {
        let c = common::compile(&path, None);
        for size in [(3840, 2160), (160, 90), (33, 17)] {
            let (fixed, items, life) = shipped_search(&c, size);
            let m = c.memory_plan(size, true);
            let best = fixed + brute_force_optimum(&items);
            assert_eq!(m.planned_bytes, best, "{} at {size:?}", path.display());
            for slot in m.slots() {
                for (i, &a) in slot.iter().enumerate() {
                    for &b in &slot[i + 1..] {
                        let (la, lb) = (life[a].unwrap(), life[b].unwrap());
                        assert!(disjoint(la, lb), "{}: textures {a} and {b} overlap and share", path.display());
                    }
                }
            }
        }
    }
}

#[test]
fn shipped_graphs_plan_optimally_and_one_saves_memory() {
    let mut saved = false;
    for path in shipped_graphs() {
        let g = path.display();
        let c = common::compile(&path, None);
        let m = c.memory_plan((3840, 2160), true);
        assert_eq!(m.planned_bytes, m.optimal_bytes, "{g}");
        saved |= m.planned_bytes < m.naive_bytes;
        assert_eq!(c.memory_plan((3840, 2160), false).planned_bytes, m.naive_bytes, "{g}");
    }
    assert!(saved, "no shipped graph finds any reuse");
}

/// Renders with reuse on and off; the outputs must be identical, and so must every texture
/// that holds its own memory with reuse on (read from both renderers). Returns the two
/// renderers.
fn render_on_and_off(
    ctx: &tidegraph::GpuContext,
    path: &std::path::Path,
    size: (u32, u32),
) -> (tidegraph::Renderer, tidegraph::Renderer) {
    let on = tidegraph::gpu::RenderOptions::default();
    let off = tidegraph::gpu::RenderOptions { reuse: false, ..on };
    let (r_on, a) = common::render_with(ctx, common::compile(path, None), size, 2.0, on);
    let (r_off, b) = common::render_with(ctx, common::compile(path, None), size, 2.0, off);
    let g = path.display();
    assert!(a == b, "{g}: reuse changed the output");
    for t in &r_on.compiled().graph.desc.textures {
        let Some(texture) = r_on.texture(&t.name) else { continue };
        // Multisampled textures cannot be copied, and only Depth32Float depth is read back.
        let depth = matches!(t.format, tidegraph::desc::Format::Depth16Unorm | tidegraph::desc::Format::Depth24Plus);
        if texture.sample_count() != 1 || depth {
            continue;
        }
        let (x, y) = (common::texture(ctx, &r_on, &t.name), common::texture(ctx, &r_off, &t.name));
        assert!(x == y, "{g}: texture `{}` differs with reuse on", t.name);
    }
    (r_on, r_off)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn reuse_changes_no_pixel_of_any_shipped_graph() {
    let ctx = gpu_or_skip!();
    for path in shipped_graphs() {
        let (r, _) = render_on_and_off(ctx, &path, (160, 90));
        if path.ends_with("postprocess.ron") {
            assert!(r.memory_plan().slots().any(|s| s.len() > 1), "the bloom chain should share a texture");
            assert!(r.texture("bright").is_none(), "a shared texture is not offered for reading");
        }
    }
}

/// A random graph of full-screen passes for the GPU: pass i writes texture i (in an 8-bit
/// format) with its own level, plus the levels it reads from up to 3 earlier textures (see
/// tests/shaders/sum*.wgsl); the last texture is the output.
struct LevelGraph {
    formats: Vec<&'static str>,
    reads: Vec<Vec<usize>>,
    own: Vec<u32>,
}

impl LevelGraph {
    fn random(rng: &mut Rng) -> LevelGraph {
        let n = 2 + rng.below(7);
        // Three classes that share nothing with each other; most textures in one of them.
        let classes = ["Rgba8Unorm", "R8Unorm", "Bgra8Unorm"];
        let main = rng.below(3);
        let formats: Vec<&str> = (0..n)
            .map(|i| match (i == n - 1, rng.below(3)) {
                (true, _) => "Rgba8Unorm",
                (false, 0) => classes[rng.below(3)],
                _ => classes[main],
            })
            .collect();
        let shape = rng.below(3);
        let reads = (0..n)
            .map(|i| match shape {
                // A chain: each pass reads the one before.
                0 => (i.saturating_sub(1)..i).collect(),
                // Fans: independent passes, each later pass gathering up to 3 of the textures
                // before it that nothing has read yet.
                1 => {
                    let k = if i == n - 1 { 3 } else { rng.below(3) };
                    (0..i).rev().filter(|_| rng.below(3) > 0).take(k).collect()
                }
                // Anything acyclic.
                _ => (0..i).filter(|_| rng.below(3) == 0).take(3).collect(),
            })
            .collect();
        // Distinct levels: 53 is odd, so i -> 53 i is one to one modulo 256.
        let base = rng.below(256) as u32;
        let own = (0..n as u32).map(|i| (base + 53 * i) % 256).collect();
        LevelGraph { formats, reads, own }
    }

    fn text(&self) -> String {
        let n = self.formats.len();
        let textures: Vec<String> = (0..n).map(|i| format!("(name: \"t{i}\", format: {})", self.formats[i])).collect();
        let mut pipelines = std::collections::BTreeSet::new();
        let mut passes = Vec::new();
        for i in 0..n {
            let k = self.reads[i].len();
            let pipeline = format!("sum{k}_{}", self.formats[i]);
            pipelines.insert(format!(
                "Render(name: \"{pipeline}\", shader: \"{{repo}}/tests/shaders/sum{k}.wgsl\", vertex_layout: None, cull: None, targets: [(format: {})])",
                self.formats[i]
            ));
            let inputs: Vec<String> = std::iter::once("Params(binding: 0)".to_string())
                .chain(
                    self.reads[i]
                        .iter()
                        .enumerate()
                        .map(|(j, t)| format!("Texture(binding: {}, texture: \"t{t}\")", j + 1)),
                )
                .collect();
            passes.push(format!(
                "Render(name: \"p{i}\", pipeline: \"{pipeline}\", color: [(texture: \"t{i}\", load: Clear(0.0, 0.0, 0.0, 0.0))], inputs: [{}], params: {{\"own\": {}.0}})",
                inputs.join(", "),
                self.own[i]
            ));
        }
        let list = |v: Vec<String>| v.iter().map(|x| format!("        {x},\n")).collect::<String>();
        format!(
            "Graph(\n    output: \"t{}\",\n    textures: [\n{}    ],\n    pipelines: [\n{}    ],\n    passes: [\n{}    ],\n)\n",
            n - 1,
            list(textures),
            list(pipelines.into_iter().collect()),
            list(passes)
        )
    }

    /// Per texture: its expected pixel as read back, if its pass reaches the output.
    fn expected(&self) -> Vec<Option<[u8; 4]>> {
        let n = self.formats.len();
        let mut level = vec![0u32; n];
        for i in 0..n {
            level[i] = (self.own[i] + self.reads[i].iter().map(|&j| level[j]).sum::<u32>()) % 256;
        }
        let mut reaches = vec![false; n];
        reaches[n - 1] = true;
        for i in (0..n).rev() {
            if reaches[i] {
                for &j in &self.reads[i] {
                    reaches[j] = true;
                }
            }
        }
        (0..n)
            .map(|i| {
                let (v, own) = (level[i] as u8, self.own[i] as u8);
                reaches[i].then_some(if self.formats[i] == "R8Unorm" { [v, v, v, 255] } else { [v, own, 0, 255] })
            })
            .collect()
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn aliased_textures_never_corrupt_each_other_in_random_graphs() {
    // Every texture's level is known here: with reuse off each one must hold it; with reuse
    // on, the output and every texture that keeps its own memory must hold it too. A texture
    // overwritten while still needed would change a level downstream.
    let ctx = gpu_or_skip!();
    let mut rng = Rng(0x0bad_5eed_1234_5678);
    let (mut graphs_sharing, mut shared_textures) = (0, 0);
    for case in 0..24 {
        let g = LevelGraph::random(&mut rng);
        let text = g.text();
        let file = common::temp_files(&[("levels.ron", &text)]);
        let (on, off) = render_on_and_off(ctx, &file.path, (32, 18));
        for (i, want) in g.expected().into_iter().enumerate() {
            let name = format!("t{i}");
            let Some(want) = want else { continue };
            let got = common::texture(ctx, &off, &name);
            assert!(
                got.pixels().all(|p| p.0 == want),
                "case {case}, {name} without reuse: {:?} != {want:?}\n{text}",
                got.get_pixel(0, 0)
            );
            match on.texture(&name) {
                Some(_) => {
                    let got = common::texture(ctx, &on, &name);
                    assert!(
                        got.pixels().all(|p| p.0 == want),
                        "case {case}, {name} with reuse: {:?} != {want:?}\n{text}",
                        got.get_pixel(0, 0)
                    );
                }
                None => shared_textures += 1,
            }
        }
        graphs_sharing += usize::from(on.memory_plan().slots().any(|s| s.len() > 1));
    }
    assert!(graphs_sharing >= 8, "only {graphs_sharing} of 24 random graphs share memory");
    eprintln!("{graphs_sharing} of 24 graphs share memory; {shared_textures} textures were shared");
}
