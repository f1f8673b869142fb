//! Ordering passes from their resource use, with petgraph.
//!
//! Edges, per texture: its clearing pass before each pass that loads it; every writer before
//! every reader; and each pass after those it names in `after`. Several passes that load one
//! texture must be ordered by other edges, or the order is ambiguous and an error. The order is
//! a topological sort whose ties go to the pass whose name sorts first, so it never depends on
//! where a pass stands in the file.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::EdgeRef;
use petgraph::Direction;

use super::lifetimes::lifetimes;
use super::{Culled, PassNode, Plan, PlanError, Residency, TextureNode, WriteMode};

/// Orders, culls and measures lifetimes. All errors are collected.
pub fn schedule(textures: &[TextureNode], passes: &[PassNode], output: usize) -> Result<Plan, Vec<PlanError>> {
    schedule_by(textures, passes, output, &NameOrder::new(passes))
}

/// [`schedule`] with the passes' name order computed beforehand (it depends on the names
/// only, so a graph computes it once when it is built).
pub fn schedule_by(
    textures: &[TextureNode],
    passes: &[PassNode],
    output: usize,
    names: &NameOrder,
) -> Result<Plan, Vec<PlanError>> {
    let mut errors = Vec::new();
    let n = passes.len();
    let mut clearer: Vec<Option<usize>> = vec![None; textures.len()];
    // Loads are rare: a list per texture. Reads are not: one flat array, indexed per texture.
    let mut loaders: Vec<Vec<usize>> = vec![Vec::new(); textures.len()];
    let readers = Readers::new(textures.len(), passes);
    for (p, pass) in passes.iter().enumerate() {
        for &(t, mode) in &pass.writes {
            if textures[t].residency == Residency::Image {
                errors.push(PlanError::WritesImage { texture: t, pass: p });
            }
            if pass.reads.contains(&t) {
                errors.push(PlanError::ReadsOwnWrite { texture: t, pass: p });
            }
            match mode {
                WriteMode::Clear => match clearer[t] {
                    Some(first) if first != p => errors.push(PlanError::TwoClears { texture: t, passes: (first, p) }),
                    _ => clearer[t] = Some(p),
                },
                WriteMode::Load => loaders[t].push(p),
            }
        }
    }

    let mut graph: DiGraph<(), (), u32> = DiGraph::with_capacity(n, n * 2);
    for _ in 0..n {
        graph.add_node(());
    }
    let node = |i: usize| NodeIndex::new(i);
    for t in 0..textures.len() {
        if let Some(c) = clearer[t] {
            for &l in &loaders[t] {
                graph.add_edge(node(c), node(l), ());
            }
        } else if textures[t].residency == Residency::Transient {
            for &l in &loaders[t] {
                errors.push(PlanError::LoadWithoutClear { texture: t, pass: l });
            }
        }
        let has_writer = clearer[t].is_some() || !loaders[t].is_empty();
        for &r in readers.of(t) {
            let r = r as usize;
            if !has_writer && textures[t].residency != Residency::Image {
                errors.push(PlanError::ReadBeforeWrite { texture: t, pass: r });
            }
            for w in clearer[t].iter().chain(&loaders[t]) {
                graph.add_edge(node(*w), node(r), ());
            }
        }
    }
    for (p, pass) in passes.iter().enumerate() {
        for &a in &pass.after {
            graph.add_edge(node(a), node(p), ());
        }
    }

    let order = match topological_order(&graph, passes, names) {
        Ok(order) => order,
        Err(cycle) => {
            errors.push(PlanError::Cycle(cycle));
            return Err(errors);
        }
    };
    let mut position = vec![0; n];
    for (i, &p) in order.iter().enumerate() {
        position[p] = i;
    }
    for (t, list) in loaders.iter().enumerate() {
        let mut sorted = list.clone();
        sorted.sort_by_key(|&p| position[p]);
        for pair in sorted.windows(2) {
            if !petgraph::algo::has_path_connecting(&graph, node(pair[0]), node(pair[1]), None) {
                errors.push(PlanError::AmbiguousLoads { texture: t, passes: (pair[0], pair[1]) });
            }
        }
    }

    // Culling: keep the passes the output's writers depend on.
    let mut keep = vec![false; n];
    let mut stack: Vec<usize> = clearer[output].iter().chain(&loaders[output]).copied().collect();
    if stack.is_empty() {
        errors.push(PlanError::OutputNotWritten);
    }
    while let Some(p) = stack.pop() {
        if std::mem::replace(&mut keep[p], true) {
            continue;
        }
        stack.extend(graph.edges_directed(node(p), Direction::Incoming).map(|e| e.source().index()));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let culled = (0..n)
        .filter(|&p| !keep[p])
        .map(|p| Culled { pass: p, reason: cull_reason(&passes[p], textures, &textures[output].name) })
        .collect();
    let order: Vec<usize> = order.into_iter().filter(|&p| keep[p]).collect();
    let unread = (0..textures.len())
        .filter(|&t| t != output && readers.of(t).is_empty() && loaders[t].is_empty() && clearer[t].is_some())
        .collect();
    Ok(Plan { lifetimes: lifetimes(passes, &order, textures.len()), order, culled, unread })
}

/// Kahn's algorithm, ties broken by name. On a cycle, returns one cycle's passes.
fn topological_order(
    graph: &DiGraph<(), (), u32>,
    passes: &[PassNode],
    names: &NameOrder,
) -> Result<Vec<usize>, Vec<usize>> {
    let n = passes.len();
    let (by_name, rank) = (&names.by_name, &names.rank);
    let mut indegree: Vec<u32> = vec![0; n];
    for e in graph.raw_edges() {
        indegree[e.target().index()] += 1;
    }
    let mut ready: BinaryHeap<Reverse<u32>> = (0..n).filter(|&p| indegree[p] == 0).map(|p| Reverse(rank[p])).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(Reverse(r)) = ready.pop() {
        let p = by_name[r as usize];
        order.push(p);
        for next in graph.neighbors_directed(NodeIndex::new(p), Direction::Outgoing) {
            let i = next.index();
            indegree[i] -= 1;
            if indegree[i] == 0 {
                ready.push(Reverse(rank[i]));
            }
        }
    }
    if order.len() == n {
        return Ok(order);
    }
    // Every pass left has a predecessor that is also left: walk back until one repeats.
    let mut seen = vec![usize::MAX; n];
    let mut path = Vec::new();
    let mut p = (0..n).find(|&p| indegree[p] > 0).unwrap_or(0);
    while seen[p] == usize::MAX {
        seen[p] = path.len();
        path.push(p);
        p = graph
            .neighbors_directed(NodeIndex::new(p), Direction::Incoming)
            .map(|q| q.index())
            .find(|&q| indegree[q] > 0)
            .unwrap_or(p);
    }
    let mut cycle: Vec<usize> = path[seen[p]..].to_vec();
    cycle.reverse();
    // Start the cycle at its first pass by name, for stable messages.
    if let Some(min) = (0..cycle.len()).min_by_key(|&i| &passes[cycle[i]].name) {
        cycle.rotate_left(min);
    }
    cycle.push(cycle[0]);
    Err(cycle)
}

/// The passes in the order of their names: the scheduler's tie-break.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NameOrder {
    /// Pass indices, by name.
    by_name: Vec<usize>,
    /// Each pass's position in `by_name`.
    rank: Vec<u32>,
}

impl NameOrder {
    /// The order of `passes` by name.
    pub fn new(passes: &[PassNode]) -> NameOrder {
        let by_name = by_name(passes);
        let mut rank = vec![0u32; passes.len()];
        for (r, &p) in by_name.iter().enumerate() {
            rank[p] = r as u32;
        }
        NameOrder { by_name, rank }
    }
}

/// Pass indices in the order of their names (bytewise, as `str` orders them). Names are
/// compared by their first eight bytes as one integer, and in full only where those tie.
fn by_name(passes: &[PassNode]) -> Vec<usize> {
    let prefix = |s: &str| {
        let mut k = [0u8; 8];
        let b = s.as_bytes();
        k[..b.len().min(8)].copy_from_slice(&b[..b.len().min(8)]);
        u64::from_be_bytes(k)
    };
    let mut keyed: Vec<(u64, u32)> = passes.iter().enumerate().map(|(i, p)| (prefix(&p.name), i as u32)).collect();
    keyed.sort_unstable_by(|a, b| {
        a.0.cmp(&b.0).then_with(|| passes[a.1 as usize].name.cmp(&passes[b.1 as usize].name)).then(a.1.cmp(&b.1))
    });
    keyed.into_iter().map(|(_, i)| i as usize).collect()
}

/// Which passes read each texture, in one flat array.
struct Readers {
    start: Vec<u32>,
    passes: Vec<u32>,
}

impl Readers {
    fn new(textures: usize, passes: &[PassNode]) -> Readers {
        let mut start = vec![0u32; textures + 1];
        for p in passes {
            for &t in &p.reads {
                start[t + 1] += 1;
            }
        }
        for i in 0..textures {
            start[i + 1] += start[i];
        }
        let mut next = start.clone();
        let mut list = vec![0u32; start[textures] as usize];
        for (i, p) in passes.iter().enumerate() {
            for &t in &p.reads {
                list[next[t] as usize] = i as u32;
                next[t] += 1;
            }
        }
        Readers { start, passes: list }
    }

    fn of(&self, t: usize) -> &[u32] {
        &self.passes[self.start[t] as usize..self.start[t + 1] as usize]
    }
}

fn cull_reason(pass: &PassNode, textures: &[TextureNode], output: &str) -> String {
    let written: Vec<String> = pass.writes.iter().map(|&(t, _)| format!("`{}`", textures[t].name)).collect();
    if written.is_empty() {
        format!("it writes nothing, so nothing it does reaches the output `{output}`")
    } else {
        format!("nothing that reaches the output `{output}` reads what it writes ({})", written.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(names: &[&str]) -> Vec<TextureNode> {
        names.iter().map(|n| TextureNode { name: n.to_string(), residency: Residency::Transient }).collect()
    }
    fn pass(name: &str, reads: &[usize], writes: &[(usize, WriteMode)]) -> PassNode {
        PassNode { name: name.into(), reads: reads.to_vec(), writes: writes.to_vec(), after: vec![] }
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
        let names = |p: &Plan, ps: &[PassNode]| p.order.iter().map(|&i| ps[i].name.clone()).collect::<Vec<_>>();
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
        assert_eq!(plan.culled.len(), 1);
        assert_eq!(plan.culled[0].pass, 1);
        assert!(plan.culled[0].reason.contains("`unused`"));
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
        three[2].after = vec![0];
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
