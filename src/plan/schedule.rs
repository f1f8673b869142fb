//! Ordering passes from their resource use, with petgraph.
//!
//! Edges, per texture: its clearing pass before each pass that loads it; every writer before
//! every reader; and each pass after those it names in `after`. Several passes that load one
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
use super::{NameOrder, PassNode, Plan, PlanError, Residency, TextureNode, WriteMode};

/// The passes' dependencies: an edge runs from a pass to each pass that must follow it.
pub type Dependencies = Csr<(), (), petgraph::Directed, u32>;

const NONE: u32 = u32::MAX;

/// Orders, culls and measures lifetimes. `names` is the passes' order by name, the
/// tie-break (a graph computes it once, when it is built). All errors are collected.
pub fn schedule(
    textures: &[TextureNode],
    passes: &[PassNode],
    output: usize,
    names: &NameOrder,
) -> Result<Plan, Vec<PlanError>> {
    let mut errors = Vec::new();
    let n = passes.len();
    let mut clearer = vec![NONE; textures.len()];
    let mut loads: Vec<(usize, usize)> = Vec::new();
    let mut read_counts = vec![0u32; textures.len() + 2];
    let mut any_after = false;
    for (p, pass) in passes.iter().enumerate() {
        for &t in &pass.reads {
            read_counts[t + 2] += 1;
        }
        any_after |= !pass.after.is_empty();
        for &(t, mode) in &pass.writes {
            if textures[t].residency == Residency::Image {
                errors.push(PlanError::WritesImage { texture: t, pass: p });
            }
            if pass.reads.contains(&t) {
                errors.push(PlanError::ReadsOwnWrite { texture: t, pass: p });
            }
            match mode {
                WriteMode::Clear if clearer[t] == NONE => clearer[t] = p as u32,
                WriteMode::Clear if clearer[t] as usize != p => {
                    errors.push(PlanError::TwoClears { texture: t, passes: (clearer[t] as usize, p) })
                }
                WriteMode::Clear => {}
                WriteMode::Load => loads.push((t, p)),
            }
        }
    }
    let readers = Lists::from_counts(
        read_counts,
        passes.iter().enumerate().flat_map(|(p, pass)| pass.reads.iter().map(move |&t| (t, p as u32))),
    );
    // Loads and `after` are rare: no walk at all where there are none.
    let loaders = if loads.is_empty() {
        Lists::empty()
    } else {
        Lists::new(textures.len(), loads.iter().map(|&(t, p)| (t, p as u32)))
    };
    let followers = if any_after {
        Lists::new(n, passes.iter().enumerate().flat_map(|(p, pass)| pass.after.iter().map(move |&a| (a, p as u32))))
    } else {
        Lists::empty()
    };
    let mut unread = Vec::new();
    for t in 0..textures.len() {
        if clearer[t] == NONE {
            if textures[t].residency == Residency::Transient {
                errors.extend(
                    loaders.of(t).iter().map(|&l| PlanError::LoadWithoutClear { texture: t, pass: l as usize }),
                );
            }
            if loaders.of(t).is_empty() && textures[t].residency != Residency::Image {
                errors
                    .extend(readers.of(t).iter().map(|&r| PlanError::ReadBeforeWrite { texture: t, pass: r as usize }));
            }
        } else if t != output && readers.of(t).is_empty() && loaders.of(t).is_empty() {
            unread.push(t);
        }
    }

    // Each pass's successors, sorted and without repeats, as petgraph's CSR wants them.
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(n + readers.len());
    let mut indegree = vec![0u32; n];
    let mut next: Vec<u32> = Vec::new();
    for (p, pass) in passes.iter().enumerate() {
        next.clear();
        for &(t, _) in &pass.writes {
            next.extend_from_slice(readers.of(t));
            if clearer[t] as usize == p {
                next.extend_from_slice(loaders.of(t));
            }
        }
        next.extend_from_slice(followers.of(p));
        if next.len() > 1 {
            next.sort_unstable();
            next.dedup();
        }
        for &s in &next {
            indegree[s as usize] += 1;
            edges.push((p as u32, s));
        }
    }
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
    ambiguous_loads(&graph, &order, &loaders, textures.len(), &mut errors);

    // Culling, in reverse order: a pass is kept if it writes the output or precedes a kept
    // pass. Kahn's order left every indegree at zero: the array serves as the flags.
    let keep = &mut indegree;
    let output_writers =
        (clearer[output] != NONE).then_some(clearer[output]).into_iter().chain(loaders.of(output).iter().copied());
    let mut any = false;
    for w in output_writers {
        keep[w as usize] = 1;
        any = true;
    }
    if !any {
        errors.push(PlanError::OutputNotWritten);
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    for &p in order.iter().rev() {
        if keep[p] == 0 {
            keep[p] = u32::from(graph.neighbors_slice(p as u32).iter().any(|&s| keep[s as usize] != 0));
        }
    }
    let culled = (0..n).filter(|&p| keep[p] == 0).collect();
    let mut order = order;
    order.retain(|&p| keep[p] != 0);
    Ok(Plan { lifetimes: lifetimes(passes, &order, textures.len()), order, culled, unread })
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

/// Passes that load one texture must be ordered by other edges: consecutive loaders in the
/// order need a path between them.
fn ambiguous_loads(
    graph: &Dependencies,
    order: &[usize],
    loaders: &Lists,
    textures: usize,
    errors: &mut Vec<PlanError>,
) {
    // Most graphs load nothing: then there is no texture to look at.
    if loaders.len() < 2 {
        return;
    }
    let shared: Vec<usize> = (0..textures).filter(|&t| loaders.of(t).len() > 1).collect();
    if shared.is_empty() {
        return;
    }
    let mut position = vec![0; graph.node_count()];
    for (i, &p) in order.iter().enumerate() {
        position[p] = i;
    }
    for t in shared {
        let mut sorted: Vec<usize> = loaders.of(t).iter().map(|&p| p as usize).collect();
        sorted.sort_by_key(|&p| position[p]);
        for pair in sorted.windows(2) {
            if !petgraph::algo::has_path_connecting(graph, pair[0] as u32, pair[1] as u32, None) {
                errors.push(PlanError::AmbiguousLoads { texture: t, passes: (pair[0], pair[1]) });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(names: &[&str]) -> Vec<TextureNode> {
        names.iter().map(|_| TextureNode { residency: Residency::Transient }).collect()
    }
    fn pass(name: &'static str, reads: &[usize], writes: &[(usize, WriteMode)]) -> (&'static str, PassNode) {
        (name, PassNode { reads: reads.into(), writes: writes.into(), after: Default::default() })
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
}
