//! When each texture is first and last used in the schedule.

use super::PassNode;

/// Positions in the schedule (not pass ids) of a texture's first and last use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lifetime {
    /// First position that touches it.
    pub first: usize,
    /// Last position that touches it.
    pub last: usize,
}

impl Lifetime {
    /// Whether two lifetimes share a position.
    pub fn overlaps(&self, other: &Lifetime) -> bool {
        self.first <= other.last && other.first <= self.last
    }
}

/// Lifetimes of `texture_count` textures over the passes of `order`.
pub fn lifetimes(passes: &[PassNode], order: &[usize], texture_count: usize) -> Vec<Option<Lifetime>> {
    let mut out: Vec<Option<Lifetime>> = vec![None; texture_count];
    for (pos, &p) in order.iter().enumerate() {
        let pass = &passes[p];
        for t in pass.reads.iter().map(|r| r.texture).chain(pass.writes.iter().map(|w| w.0.texture)) {
            let l = out[t].get_or_insert(Lifetime { first: pos, last: pos });
            l.last = pos;
        }
    }
    out
}
