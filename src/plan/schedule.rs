//! Ordering passes from their resource use, with petgraph.
//!
//! Edges, per part of a texture (mip levels and layers): its clearing pass before each pass
//! that loads it; every writer before every reader; and each pass after those it names in
//! `after`. Several passes that load one
//! texture must be ordered by other edges, or the order is ambiguous and an error. The order is
//! a topological sort whose ties go to the pass whose name sorts first, so it never depends on
//! where a pass stands in the file.
//!
//! The dependency graph is petgraph's compressed sparse row graph, built in one pass from
//! edges generated already sorted; the cost of the whole schedule grows linearly with the
//! passes (see docs/performance.md).

use petgraph::csr::Csr;

use super::lifetimes::lifetimes;
use super::lists::Lists;
use super::ready::ReadySet;
use super::{NameOrder, PassNode, Plan, PlanError, Residency, Sub, TextureNode, WriteMode};

/// The passes' dependencies: an edge runs from a pass to each pass that must follow it.
pub type Dependencies = Csr<(), (), petgraph::Directed, u32>;

/// One pass's use of a texture, in the per-texture lists.
#[derive(Clone, Copy, Debug, Default)]
struct Access {
    pass: u32,
    sub: Sub,
    /// What was there before survives (a load or a partial write).
    load: bool,
    /// It reads what was there, so something must have written it (a load).
    reads: bool,
}

/// Who uses each texture and who follows each pass, in flat per-key lists.
struct Uses {
    /// Per texture: the passes that read it.
    readers: Lists<Access>,
    /// Per texture: the passes that write it (loads included).
    writers: Lists<Access>,
    /// Per pass: the passes that name it in `after`.
    followers: Lists<u32>,
}

/// Orders, culls and measures lifetimes. `names` is the passes' order by name, the
/// tie-break (a graph computes it once, when it is built). All errors are collected.
///
/// Uses are per sub-resource (mip levels and layers): a reader follows the writers of the
/// parts it reads, a load follows the clear of its part, and uses of disjoint parts of one
/// texture order nothing, so a pass may read mip k and write mip k + 1.
pub fn schedule(
    textures: &[TextureNode],
    passes: &[PassNode],
    output: usize,
    names: &NameOrder,
) -> Result<Plan, Vec<PlanError>> {
    let mut errors = Vec::new();
    let n = passes.len();
    let uses = Uses::new(textures, passes, &mut errors);
    let mut unread = Vec::new();
    let mut any_loads = false;
    for (t, node) in textures.iter().enumerate() {
        any_loads |= check_texture_uses(t, node.residency, &uses, &mut errors);
        if is_unread(t, node.residency, &uses, output) {
            unread.push(t);
        }
    }

    let (edges, mut indegree) = dependency_edges(passes, &uses);
    let mut graph = Dependencies::from_sorted_edges(&edges).expect("edges are generated sorted and without repeats");
    while graph.node_count() < n {
        graph.add_node(());
    }
    let order = match topological_order(&graph, &edges, &mut indegree, names) {
        Ok(order) => order,
        Err(cycle) => {
            errors.push(PlanError::Cycle(cycle));
            return Err(errors);
        }
    };
    if any_loads {
        ambiguous_loads(&graph, &order, &uses.writers, textures.len(), &mut errors);
    }

    // Kahn's order left every indegree at zero: the array serves as the flags.
    let keep = &mut indegree;
    if !keep_lasting_writers(textures, &uses.writers, output, keep) {
        errors.push(PlanError::OutputNotWritten);
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let (order, culled) = cull(&graph, order, keep);
    Ok(Plan {
        lifetimes: lifetimes(passes, &order, textures.len()),
        order,
        culled,
        unread,
        buffer_lifetimes: Vec::new(),
    })
}

impl Uses {
    /// The per-texture readers and writers and the per-pass followers, counted in one walk
    /// over the passes, which also reports writes to images and writes over what the same
    /// pass reads.
    fn new(textures: &[TextureNode], passes: &[PassNode], errors: &mut Vec<PlanError>) -> Uses {
        let mut read_counts = vec![0u32; textures.len() + 2];
        let mut write_counts = vec![0u32; textures.len() + 2];
        let mut any_after = false;
        for (p, pass) in passes.iter().enumerate() {
            for r in &pass.reads {
                read_counts[r.texture + 2] += 1;
            }
            any_after |= !pass.after.is_empty();
            for &(w, _) in &pass.writes {
                write_counts[w.texture + 2] += 1;
                if textures[w.texture].residency == Residency::Image {
                    errors.push(PlanError::WritesImage { texture: w.texture, pass: p });
                }
                if pass.reads.iter().any(|r| r.texture == w.texture && r.sub.overlaps(&w.sub)) {
                    errors.push(PlanError::ReadsOwnWrite { texture: w.texture, pass: p });
                }
            }
        }
        let readers = Lists::from_counts(
            read_counts,
            passes.iter().enumerate().flat_map(|(p, pass)| {
                pass.reads
                    .iter()
                    .map(move |r| (r.texture, Access { pass: p as u32, sub: r.sub, load: false, reads: true }))
            }),
        );
        let writers = Lists::from_counts(
            write_counts,
            passes.iter().enumerate().flat_map(|(p, pass)| {
                pass.writes.iter().map(move |&(w, mode)| {
                    (
                        w.texture,
                        Access { pass: p as u32, sub: w.sub, load: mode.keeps(), reads: mode == WriteMode::Load },
                    )
                })
            }),
        );
        let followers = if any_after {
            let pairs = passes.iter().enumerate().flat_map(|(p, pass)| pass.after.iter().map(move |&a| (a, p as u32)));
            Lists::new(passes.len(), pairs)
        } else {
            Lists::empty()
        };
        Uses { readers, writers, followers }
    }
}

/// Texture `t`'s writers and readers agree: no part is cleared by two passes, a transient
/// or history part that is loaded and read was cleared by another pass, and (but for an
/// image) every part read is written. Returns whether any pass loads it.
fn check_texture_uses(t: usize, residency: Residency, uses: &Uses, errors: &mut Vec<PlanError>) -> bool {
    let ws = uses.writers.of(t);
    for (i, a) in ws.iter().enumerate().filter(|(_, a)| !a.load) {
        if let Some(b) = ws[i + 1..].iter().find(|b| !b.load && b.pass != a.pass && b.sub.overlaps(&a.sub)) {
            errors.push(PlanError::TwoClears { texture: t, passes: (a.pass as usize, b.pass as usize) });
        }
    }
    let mut any_loads = false;
    for l in ws.iter().filter(|l| l.load) {
        any_loads = true;
        if !l.reads {
            continue;
        }
        let cleared = ws.iter().any(|c| !c.load && c.pass != l.pass && c.sub.overlaps(&l.sub));
        if !cleared && matches!(residency, Residency::Transient | Residency::History) {
            errors.push(PlanError::LoadWithoutClear { texture: t, pass: l.pass as usize });
        }
    }
    if residency != Residency::Image {
        for r in uses.readers.of(t) {
            if !ws.iter().any(|w| w.sub.overlaps(&r.sub)) {
                errors.push(PlanError::ReadBeforeWrite { texture: t, pass: r.pass as usize });
            }
        }
    }
    any_loads
}

/// Whether texture `t` is cleared and never read: not the output, not kept for the next
/// frame, read by no pass and loaded by none.
fn is_unread(t: usize, residency: Residency, uses: &Uses, output: usize) -> bool {
    let ws = uses.writers.of(t);
    let cleared = ws.iter().any(|w| !w.load);
    let next_frame = matches!(residency, Residency::History | Residency::HistoryBuffer);
    cleared && t != output && !next_frame && uses.readers.of(t).is_empty() && ws.iter().all(|w| !w.load)
}

/// Each pass's successors, sorted and without repeats, as petgraph's CSR wants them: the
/// readers of what it writes, the loads of what it clears, and its followers. Also returns
/// each pass's count of predecessors.
fn dependency_edges(passes: &[PassNode], uses: &Uses) -> (Vec<(u32, u32)>, Vec<u32>) {
    let n = passes.len();
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(n + uses.readers.len());
    let mut indegree = vec![0u32; n];
    let mut next: Vec<u32> = Vec::new();
    for (p, pass) in passes.iter().enumerate() {
        next.clear();
        for &(w, mode) in &pass.writes {
            let me = p as u32;
            let meets = |a: &&Access| a.pass != me && a.sub.overlaps(&w.sub);
            next.extend(uses.readers.of(w.texture).iter().filter(meets).map(|a| a.pass));
            if !mode.keeps() {
                next.extend(uses.writers.of(w.texture).iter().filter(|a| a.load).filter(meets).map(|a| a.pass));
            }
        }
        next.extend_from_slice(uses.followers.of(p));
        if next.len() > 1 {
            next.sort_unstable();
            next.dedup();
        }
        for &s in &next {
            indegree[s as usize] += 1;
            edges.push((p as u32, s));
        }
    }
    (edges, indegree)
}

/// Flags in `keep` the passes that write the output or a resource whose contents outlive
/// the frame (persistent and history ones: a later frame reads them). Returns whether any
/// pass writes the output.
fn keep_lasting_writers(textures: &[TextureNode], writers: &Lists<Access>, output: usize, keep: &mut [u32]) -> bool {
    let mut any = false;
    for w in writers.of(output) {
        keep[w.pass as usize] = 1;
        any = true;
    }
    for (t, node) in textures.iter().enumerate() {
        if matches!(node.residency, Residency::Persistent | Residency::History | Residency::HistoryBuffer) {
            for w in writers.of(t) {
                keep[w.pass as usize] = 1;
            }
        }
    }
    any
}

/// Culling, in reverse order: a pass is kept if it is flagged in `keep` or precedes a kept
/// pass. Returns the kept order and the culled passes.
fn cull(graph: &Dependencies, mut order: Vec<usize>, keep: &mut [u32]) -> (Vec<usize>, Vec<usize>) {
    for &p in order.iter().rev() {
        if keep[p] == 0 {
            keep[p] = u32::from(graph.neighbors_slice(p as u32).iter().any(|&s| keep[s as usize] != 0));
        }
    }
    let culled = (0..keep.len()).filter(|&p| keep[p] == 0).collect();
    order.retain(|&p| keep[p] != 0);
    (order, culled)
}

/// Kahn's algorithm, ties broken by name. On a cycle, returns one cycle's passes.
/// `indegree` holds each pass's count of predecessors, and is left at zero on success.
fn topological_order(
    graph: &Dependencies,
    edges: &[(u32, u32)],
    indegree: &mut [u32],
    names: &NameOrder,
) -> Result<Vec<usize>, Vec<usize>> {
    let n = graph.node_count();
    let mut ready = ReadySet::new(n);
    for p in (0..n).filter(|&p| indegree[p] == 0) {
        ready.insert(names.rank(p));
    }
    let mut order = Vec::with_capacity(n);
    while let Some(r) = ready.take_min() {
        let p = names.pass(r);
        order.push(p);
        for &s in graph.neighbors_slice(p as u32) {
            let i = s as usize;
            indegree[i] -= 1;
            if indegree[i] == 0 {
                ready.insert(names.rank(i));
            }
        }
    }
    if order.len() == n {
        return Ok(order);
    }
    // Every pass left has a predecessor that is also left: walk back until one repeats.
    let preds = Lists::new(n, edges.iter().map(|&(a, b)| (b as usize, a)));
    let mut seen = vec![usize::MAX; n];
    let mut path = Vec::new();
    let mut p = (0..n).find(|&p| indegree[p] > 0).unwrap_or(0);
    while seen[p] == usize::MAX {
        seen[p] = path.len();
        path.push(p);
        p = preds.of(p).iter().map(|&q| q as usize).find(|&q| indegree[q] > 0).unwrap_or(p);
    }
    let mut cycle: Vec<usize> = path[seen[p]..].to_vec();
    cycle.reverse();
    // Start the cycle at its first pass by name, for stable messages.
    if let Some(min) = (0..cycle.len()).min_by_key(|&i| names.rank(cycle[i])) {
        cycle.rotate_left(min);
    }
    cycle.push(cycle[0]);
    Err(cycle)
}

/// Passes that load one part of a texture must be ordered by other edges: each load needs a
/// path from the nearest earlier load of an overlapping part.
fn ambiguous_loads(
    graph: &Dependencies,
    order: &[usize],
    writers: &Lists<Access>,
    textures: usize,
    errors: &mut Vec<PlanError>,
) {
    let mut position = vec![0; graph.node_count()];
    for (i, &p) in order.iter().enumerate() {
        position[p] = i;
    }
    let mut loads: Vec<Access> = Vec::new();
    for t in 0..textures {
        loads.clear();
        loads.extend(writers.of(t).iter().filter(|a| a.load));
        if loads.len() < 2 {
            continue;
        }
        loads.sort_by_key(|a| position[a.pass as usize]);
        for j in 1..loads.len() {
            let b = loads[j];
            let Some(a) = loads[..j].iter().rev().find(|a| a.sub.overlaps(&b.sub) && a.pass != b.pass) else {
                continue;
            };
            if !petgraph::algo::has_path_connecting(graph, a.pass, b.pass, None) {
                errors.push(PlanError::AmbiguousLoads { texture: t, passes: (a.pass as usize, b.pass as usize) });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Use;

    fn tex(names: &[&str]) -> Vec<TextureNode> {
        names.iter().map(|_| TextureNode { residency: Residency::Transient }).collect()
    }
    fn pass(name: &'static str, reads: &[usize], writes: &[(usize, WriteMode)]) -> (&'static str, PassNode) {
        let reads = reads.iter().map(|&t| Use::from(t)).collect();
        let writes = writes.iter().map(|&(t, m)| (Use::from(t), m)).collect();
        (name, PassNode { reads, writes, after: Default::default() })
    }
    fn schedule(t: &[TextureNode], passes: &[(&str, PassNode)], output: usize) -> Result<Plan, Vec<PlanError>> {
        let nodes: Vec<PassNode> = passes.iter().map(|p| p.1.clone()).collect();
        super::schedule(t, &nodes, output, &NameOrder::new(passes.iter().map(|p| p.0)))
    }
    use WriteMode::*;

    #[test]
    fn chain_is_ordered_and_independent_of_input_order() {
        let t = tex(&["a", "b", "out"]);
        let passes =
            vec![pass("z", &[1], &[(2, Clear)]), pass("y", &[0], &[(1, Clear)]), pass("x", &[], &[(0, Clear)])];
        let plan = schedule(&t, &passes, 2).unwrap();
        assert_eq!(plan.order, vec![2, 1, 0]);
        let mut rev = passes.clone();
        rev.reverse();
        let plan2 = schedule(&t, &rev, 2).unwrap();
        let names = |p: &Plan, ps: &[(&'static str, PassNode)]| p.order.iter().map(|&i| ps[i].0).collect::<Vec<_>>();
        assert_eq!(names(&plan, &passes), names(&plan2, &rev));
    }

    #[test]
    fn cycle_reports_its_path() {
        let t = tex(&["a", "b", "out"]);
        let passes = vec![
            pass("reflect", &[1], &[(0, Clear)]),
            pass("blur", &[0], &[(1, Clear)]),
            pass("final", &[0], &[(2, Clear)]),
        ];
        let err = schedule(&t, &passes, 2).unwrap_err();
        assert_eq!(err, vec![PlanError::Cycle(vec![1, 0, 1])]);
    }

    #[test]
    fn culls_passes_that_do_not_reach_the_output() {
        let t = tex(&["a", "unused", "out"]);
        let passes =
            vec![pass("a", &[], &[(0, Clear)]), pass("dead", &[], &[(1, Clear)]), pass("final", &[0], &[(2, Clear)])];
        let plan = schedule(&t, &passes, 2).unwrap();
        assert_eq!(plan.order, vec![0, 2]);
        assert_eq!(plan.culled, vec![1]);
        assert_eq!(plan.unread, vec![1]);
    }

    #[test]
    fn writers_of_what_outlives_the_frame_are_kept() {
        // Only a persistent texture is written (an accumulation a later frame reads): once
        // culled, as if it were transient.
        let mut t = tex(&["acc", "out"]);
        t[0].residency = Residency::Persistent;
        let passes = vec![pass("accumulate", &[], &[(0, Load)]), pass("final", &[], &[(1, Clear)])];
        let plan = schedule(&t, &passes, 1).unwrap();
        assert_eq!(plan.order, vec![0, 1], "the accumulation runs");
        assert!(plan.culled.is_empty());
        t[0].residency = Residency::Transient;
        let passes = vec![pass("dead", &[], &[(0, Clear)]), pass("final", &[], &[(1, Clear)])];
        assert_eq!(schedule(&t, &passes, 1).unwrap().culled, vec![0], "a transient's writer still goes");
    }

    #[test]
    fn partial_writes_follow_the_clear_need_none_and_are_ordered_among_themselves() {
        let t = tex(&["a", "out"]);
        // A partial write needs no clear before it (its texels left keep what was there).
        let passes = vec![pass("a_part", &[], &[(0, Partial)]), pass("b_final", &[0], &[(1, Clear)])];
        let plan = schedule(&t, &passes, 1).unwrap();
        assert_eq!(plan.order, vec![0, 1]);
        // After a clear, it follows it.
        let passes = vec![
            pass("a_part", &[], &[(0, Partial)]),
            pass("b_clear", &[], &[(0, Clear)]),
            pass("c_final", &[0], &[(1, Clear)]),
        ];
        assert_eq!(schedule(&t, &passes, 1).unwrap().order, vec![1, 0, 2]);
        // Two partial writes of one part, unordered, are ambiguous: which wins where they meet?
        let passes = vec![
            pass("a_part", &[], &[(0, Partial)]),
            pass("b_part", &[], &[(0, Partial)]),
            pass("c_final", &[0], &[(1, Clear)]),
        ];
        let err = schedule(&t, &passes, 1).unwrap_err();
        assert!(matches!(err[..], [PlanError::AmbiguousLoads { texture: 0, .. }]), "{err:?}");
    }

    #[test]
    fn loads_follow_the_clear_and_two_unordered_loads_are_ambiguous() {
        let t = tex(&["out"]);
        let passes = vec![pass("b_load", &[], &[(0, Load)]), pass("a_clear", &[], &[(0, Clear)])];
        assert_eq!(schedule(&t, &passes, 0).unwrap().order, vec![1, 0]);
        let mut three = passes.clone();
        three.push(pass("c_load", &[], &[(0, Load)]));
        let err = schedule(&t, &three, 0).unwrap_err();
        assert!(matches!(err[0], PlanError::AmbiguousLoads { texture: 0, .. }));
        three[2].1.after = [0][..].into();
        assert_eq!(schedule(&t, &three, 0).unwrap().order, vec![1, 0, 2]);
    }

    #[test]
    fn read_before_write_and_two_clears() {
        let t = tex(&["a", "out"]);
        let passes = vec![pass("r", &[0], &[(1, Clear)])];
        assert_eq!(schedule(&t, &passes, 1).unwrap_err(), vec![PlanError::ReadBeforeWrite { texture: 0, pass: 0 }]);
        let passes = vec![pass("x", &[], &[(1, Clear)]), pass("y", &[], &[(1, Clear)])];
        assert_eq!(schedule(&t, &passes, 1).unwrap_err(), vec![PlanError::TwoClears { texture: 1, passes: (0, 1) }]);
    }

    #[test]
    fn disjoint_mips_order_nothing_and_overlapping_ones_do() {
        let t = tex(&["pyramid", "out"]);
        let mip = |m: u16| Sub { mips: (m, 1), layers: (0, u16::MAX) };
        let node = |reads: &[(usize, Sub)], writes: &[(usize, Sub)]| PassNode {
            reads: reads.iter().map(|&(texture, sub)| Use { texture, sub }).collect(),
            writes: writes.iter().map(|&(texture, sub)| (Use { texture, sub }, Clear)).collect(),
            after: Default::default(),
        };
        // Named so that name order alone would run them backwards.
        let passes = vec![
            ("a_final", node(&[(0, mip(2))], &[(1, Sub::ALL)])),
            ("b_down2", node(&[(0, mip(1))], &[(0, mip(2))])),
            ("c_down1", node(&[(0, mip(0))], &[(0, mip(1))])),
            ("d_base", node(&[], &[(0, mip(0))])),
        ];
        let plan = schedule(&t, &passes, 1).unwrap();
        assert_eq!(plan.order, vec![3, 2, 1, 0]);
        // Reading and writing one mip in one pass is an error; the whole texture overlaps.
        let passes = vec![("d_base", node(&[], &[(0, mip(0))])), ("x", node(&[(0, Sub::ALL)], &[(0, mip(0))]))];
        let err = schedule(&t, &passes, 0).unwrap_err();
        assert!(err.contains(&PlanError::ReadsOwnWrite { texture: 0, pass: 1 }), "{err:?}");
        // Two clears of different mips are fine; of one mip, ambiguous.
        let passes = vec![
            ("m0", node(&[], &[(0, mip(0))])),
            ("m1", node(&[], &[(0, mip(1))])),
            ("f", node(&[(0, Sub::ALL)], &[(1, Sub::ALL)])),
        ];
        assert_eq!(schedule(&t, &passes, 1).unwrap().order, vec![0, 1, 2]);
        let passes = vec![
            ("m0", node(&[], &[(0, mip(0))])),
            ("again", node(&[], &[(0, mip(0))])),
            ("f", node(&[(0, Sub::ALL)], &[(1, Sub::ALL)])),
        ];
        assert!(matches!(schedule(&t, &passes, 1).unwrap_err()[0], PlanError::TwoClears { texture: 0, .. }));
        // A read of a mip nobody writes is a read before write, even if other mips are written.
        let passes = vec![("m0", node(&[], &[(0, mip(0))])), ("f", node(&[(0, mip(3))], &[(1, Sub::ALL)]))];
        assert_eq!(schedule(&t, &passes, 1).unwrap_err(), vec![PlanError::ReadBeforeWrite { texture: 0, pass: 1 }]);
    }
}
