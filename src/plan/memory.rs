//! Transient texture reuse: textures with compatible descriptions and disjoint lifetimes share
//! one physical texture.
//!
//! wgpu has no aliased memory, so the unit of reuse is a whole texture. Within each group of
//! compatible textures, the fewest physical textures possible is the largest number of the
//! group's textures alive at one pass; assigning slots in order of first use, each to a slot
//! freed the earliest, reaches it (interval-graph colouring).

use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};

use super::Lifetime;
use crate::desc::Format;

/// What makes two textures interchangeable: size, sample count, and format up to sRGB-ness
/// (such formats are view-compatible, so one texture serves both).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CompatKey {
    /// Width and height in texels.
    pub size: (u32, u32),
    /// Sample count.
    pub samples: u32,
    /// The format with sRGB-ness removed.
    pub format: FormatClass,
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
    /// Per slot: the logical textures that share it, in order of use.
    pub slots: Vec<Vec<usize>>,
    /// Bytes if every allocated texture had its own memory.
    pub naive_bytes: u64,
    /// Bytes of the slots.
    pub planned_bytes: u64,
    /// The optimum for whole-texture reuse: per group, peak textures alive at once times
    /// their size, plus every unshared texture.
    pub optimal_bytes: u64,
}

/// Plans the textures' memory. With `reuse` off, every texture gets its own slot.
pub fn plan_memory(nodes: &[MemoryNode], reuse: bool) -> MemoryPlan {
    let mut slot_of = vec![None; nodes.len()];
    let mut slots: Vec<Vec<usize>> = Vec::new();
    let mut slot_bytes: Vec<u64> = Vec::new();
    let mut groups: BTreeMap<CompatKey, Vec<usize>> = BTreeMap::new();
    let mut naive = 0;
    let mut optimal = 0;
    for (t, n) in nodes.iter().enumerate() {
        if n.lifetime.is_none() && !n.always {
            continue;
        }
        naive += n.bytes;
        match (n.key, n.lifetime, reuse) {
            (Some(key), Some(_), true) => groups.entry(key).or_default().push(t),
            _ => {
                optimal += n.bytes;
                slot_of[t] = Some(slots.len());
                slots.push(vec![t]);
                slot_bytes.push(n.bytes);
            }
        }
    }
    for members in groups.values_mut() {
        let life = |t: usize| nodes[t].lifetime.unwrap_or(Lifetime { first: 0, last: 0 });
        members.sort_unstable_by_key(|&t| (life(t).first, t));
        optimal += peak(members.iter().map(|&t| life(t))) as u64 * nodes[members[0]].bytes;
        // Slots of this group by the last position they are busy, earliest first.
        let mut busy: BinaryHeap<Reverse<(usize, usize)>> = BinaryHeap::new();
        for &t in members.iter() {
            let l = life(t);
            let slot = match busy.peek() {
                Some(&Reverse((end, slot))) if end < l.first => {
                    busy.pop();
                    slot
                }
                _ => {
                    slots.push(Vec::new());
                    slot_bytes.push(nodes[t].bytes);
                    slots.len() - 1
                }
            };
            slots[slot].push(t);
            slot_of[t] = Some(slot);
            busy.push(Reverse((l.last, slot)));
        }
    }
    MemoryPlan { slot_of, slots, naive_bytes: naive, planned_bytes: slot_bytes.iter().sum(), optimal_bytes: optimal }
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
            key: Some(CompatKey { size: (key, key), samples: 1, format: FormatClass::of(Format::Rgba8Unorm) }),
            bytes: u64::from(key) * u64::from(key) * 4,
            lifetime: Some(Lifetime { first, last }),
            always: false,
        }
    }

    #[test]
    fn a_chain_needs_two_slots() {
        let nodes: Vec<_> = (0..6).map(|i| node(8, i, i + 1)).collect();
        let plan = plan_memory(&nodes, true);
        assert_eq!(plan.slots.len(), 2);
        assert_eq!(plan.planned_bytes, plan.optimal_bytes);
        assert_eq!(plan.naive_bytes, 6 * 256);
    }

    #[test]
    fn without_reuse_every_texture_has_its_own_slot() {
        let nodes: Vec<_> = (0..6).map(|i| node(8, i, i + 1)).collect();
        let plan = plan_memory(&nodes, false);
        assert_eq!(plan.slots.len(), 6);
        assert_eq!(plan.planned_bytes, plan.naive_bytes);
    }
}
