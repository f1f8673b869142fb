//! Transient texture reuse: textures with compatible descriptions and disjoint lifetimes share
//! one physical texture.
//!
//! wgpu has no aliased memory, so the unit of reuse is a whole texture. Within each group of
//! compatible textures, the fewest physical textures possible is the largest number of the
//! group's textures alive at one pass. One sweep over the schedule's positions reaches it
//! (interval-graph colouring): at each position, textures first used there take a free slot
//! of their group, then textures last used there give theirs back. No sorting: the cost
//! grows linearly with textures and passes.

use rustc_hash::FxHashMap;

use super::lists::Lists;
use super::Lifetime;
use crate::desc::{Format, TextureShape};

/// What makes two textures interchangeable: size, shape (dimension, layers, mips), sample
/// count, and format up to sRGB-ness (such formats are view-compatible, so one texture
/// serves both).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CompatKey {
    /// Width and height in texels.
    pub size: (u32, u32),
    /// Sample count.
    pub samples: u32,
    /// The format with sRGB-ness removed.
    pub format: FormatClass,
    /// Dimension, layers and mip levels.
    pub shape: TextureShape,
}

/// A format up to sRGB-ness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FormatClass(u8);

impl FormatClass {
    /// The class of a format.
    pub fn of(f: Format) -> FormatClass {
        let linear = match f {
            Format::Rgba8UnormSrgb => Format::Rgba8Unorm,
            Format::Bgra8UnormSrgb => Format::Bgra8Unorm,
            other => other,
        };
        FormatClass(linear as u8)
    }

    /// The class of exactly one format, for devices without view formats.
    pub fn exact(f: Format) -> FormatClass {
        FormatClass(f as u8)
    }
}

/// A texture as the memory planner sees it.
#[derive(Clone, Debug)]
pub struct MemoryNode {
    /// `None` for textures never shared (persistent, imported, the output).
    pub key: Option<CompatKey>,
    /// Its size in bytes.
    pub bytes: u64,
    /// When it is used; `None` if it is not allocated at all.
    pub lifetime: Option<Lifetime>,
    /// Allocated even though no scheduled pass uses it (the output, images).
    pub always: bool,
}

/// Which physical texture each logical texture uses, and what that costs.
#[derive(Clone, Debug, PartialEq)]
pub struct MemoryPlan {
    /// Per logical texture: its physical slot, if allocated.
    pub slot_of: Vec<Option<usize>>,
    /// Per slot: its size in bytes.
    pub slot_bytes: Vec<u64>,
    /// Per slot: the logical textures that share it, in order of use.
    members: Lists<usize>,
    /// Bytes if every allocated texture had its own memory.
    pub naive_bytes: u64,
    /// Bytes of the slots.
    pub planned_bytes: u64,
    /// The optimum for whole-texture reuse: per group, peak textures alive at once times
    /// their size, plus every unshared texture.
    pub optimal_bytes: u64,
}

impl MemoryPlan {
    /// How many physical textures there are.
    pub fn slot_count(&self) -> usize {
        self.members.keys()
    }

    /// The logical textures that share slot `s`, in order of use.
    pub fn slot(&self, s: usize) -> &[usize] {
        self.members.of(s)
    }

    /// Every slot's logical textures, by slot.
    pub fn slots(&self) -> impl ExactSizeIterator<Item = &[usize]> + '_ {
        (0..self.slot_count()).map(|s| self.slot(s))
    }
}

const NONE: u32 = u32::MAX;

/// Textures bucketed by the position of their first use (`FIRST`) and of their last
/// (`LAST`), as linked lists through two arrays: built in the walk that finds the groups,
/// with no counting pass.
struct Buckets {
    head: Vec<[u32; 2]>,
    next: Vec<[u32; 2]>,
}

const FIRST: usize = 0;
const LAST: usize = 1;

impl Buckets {
    fn new(items: usize) -> Buckets {
        Buckets { head: Vec::new(), next: vec![[NONE; 2]; items] }
    }

    fn add(&mut self, which: usize, pos: usize, t: usize) {
        if self.head.len() <= pos {
            self.head.resize((pos + 1).max(self.head.len() * 2), [NONE; 2]);
        }
        self.next[t][which] = self.head[pos][which];
        self.head[pos][which] = t as u32;
    }

    fn of(&self, which: usize, pos: usize) -> impl Iterator<Item = usize> + '_ {
        let first = self.head.get(pos).map_or(NONE, |h| h[which]);
        std::iter::successors((first != NONE).then_some(first), move |&t| {
            let n = self.next[t as usize][which];
            (n != NONE).then_some(n)
        })
        .map(|t| t as usize)
    }
}

/// A group of compatible textures during the sweep.
#[derive(Clone, Copy)]
struct Group {
    alive: u32,
    peak: u32,
    bytes: u64,
    /// The first of the group's free slots, linked through `next_free`.
    free: u32,
}

/// Plans the textures' memory. With `reuse` off, every texture gets its own slot.
pub fn plan_memory(nodes: &[MemoryNode], reuse: bool) -> MemoryPlan {
    let mut slot_of = vec![None; nodes.len()];
    let mut slot_bytes: Vec<u64> = Vec::new();
    // (slot, texture) in the order slots are taken: each slot's textures in order of use.
    let mut taken: Vec<(usize, usize)> = Vec::with_capacity(nodes.len());
    let mut group_of = vec![NONE; nodes.len()];
    let mut keys: FxHashMap<CompatKey, u32> = FxHashMap::default();
    let mut groups: Vec<Group> = Vec::new();
    let mut last_key: Option<(CompatKey, u32)> = None;
    let mut uses = Buckets::new(nodes.len());
    let (mut naive, mut optimal, mut positions) = (0, 0, 0);
    for (t, n) in nodes.iter().enumerate() {
        if n.lifetime.is_none() && !n.always {
            continue;
        }
        naive += n.bytes;
        match (n.key, n.lifetime, reuse) {
            (Some(key), Some(life), true) => {
                // Neighbours mostly share a key: look the group up only when it changes.
                let g = match last_key {
                    Some((k, g)) if k == key => g,
                    _ => {
                        let g = *keys.entry(key).or_insert_with(|| {
                            groups.push(Group { alive: 0, peak: 0, bytes: n.bytes, free: NONE });
                            groups.len() as u32 - 1
                        });
                        last_key = Some((key, g));
                        g
                    }
                };
                group_of[t] = g;
                uses.add(FIRST, life.first, t);
                uses.add(LAST, life.last, t);
                positions = positions.max(life.last + 1);
            }
            _ => {
                optimal += n.bytes;
                slot_of[t] = Some(slot_bytes.len());
                taken.push((slot_bytes.len(), t));
                slot_bytes.push(n.bytes);
            }
        }
    }
    let mut next_free: Vec<u32> = vec![NONE; slot_bytes.len()];
    for pos in 0..positions {
        for t in uses.of(FIRST, pos) {
            let g = &mut groups[group_of[t] as usize];
            let slot = if g.free != NONE {
                let s = g.free as usize;
                g.free = next_free[s];
                s
            } else {
                slot_bytes.push(nodes[t].bytes);
                next_free.push(NONE);
                slot_bytes.len() - 1
            };
            slot_of[t] = Some(slot);
            taken.push((slot, t));
            g.alive += 1;
            g.peak = g.peak.max(g.alive);
        }
        for t in uses.of(LAST, pos) {
            let g = &mut groups[group_of[t] as usize];
            if let Some(s) = slot_of[t] {
                next_free[s] = g.free;
                g.free = s as u32;
            }
            g.alive -= 1;
        }
    }
    optimal += groups.iter().map(|g| u64::from(g.peak) * g.bytes).sum::<u64>();
    MemoryPlan {
        slot_of,
        members: Lists::new(slot_bytes.len(), taken.iter().copied()),
        planned_bytes: slot_bytes.iter().sum(),
        slot_bytes,
        naive_bytes: naive,
        optimal_bytes: optimal,
    }
}

/// The largest number of lifetimes that share one position: a sweep over a difference array
/// of positions (they are pass positions, so bounded by the pass count), no sorting.
pub fn peak(lifetimes: impl Iterator<Item = Lifetime>) -> usize {
    let mut delta: Vec<i32> = Vec::new();
    for l in lifetimes {
        if delta.len() < l.last + 2 {
            delta.resize(l.last + 2, 0);
        }
        delta[l.first] += 1;
        delta[l.last + 1] -= 1;
    }
    let (mut now, mut most) = (0i32, 0i32);
    for d in delta {
        now += d;
        most = most.max(now);
    }
    most as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(key: u32, first: usize, last: usize) -> MemoryNode {
        MemoryNode {
            key: Some(CompatKey {
                size: (key, key),
                samples: 1,
                format: FormatClass::of(Format::Rgba8Unorm),
                shape: TextureShape::default(),
            }),
            bytes: u64::from(key) * u64::from(key) * 4,
            lifetime: Some(Lifetime { first, last }),
            always: false,
        }
    }

    #[test]
    fn a_chain_needs_two_slots() {
        let nodes: Vec<_> = (0..6).map(|i| node(8, i, i + 1)).collect();
        let plan = plan_memory(&nodes, true);
        assert_eq!(plan.slot_count(), 2);
        assert_eq!(plan.planned_bytes, plan.optimal_bytes);
        assert_eq!(plan.naive_bytes, 6 * 256);
    }

    #[test]
    fn without_reuse_every_texture_has_its_own_slot() {
        let nodes: Vec<_> = (0..6).map(|i| node(8, i, i + 1)).collect();
        let plan = plan_memory(&nodes, false);
        assert_eq!(plan.slot_count(), 6);
        assert_eq!(plan.planned_bytes, plan.naive_bytes);
    }
}
