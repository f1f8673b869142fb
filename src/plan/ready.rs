//! The scheduler's ready set: passes whose predecessors have all run, taken smallest rank
//! first.
//!
//! A hierarchy of bit sets (one bit per rank, then one bit per non-empty word, up to one word):
//! insert and take cost a few word operations at any size. A binary heap costs log n per
//! operation, which dominated graphs where thousands of passes are ready at once.

/// A set of ranks below a bound, with insert and take-smallest.
pub(super) struct ReadySet {
    /// The smallest rank, kept out of the bits: where one pass at a time is ready (a chain),
    /// the bits are never touched.
    front: Option<u32>,
    /// `levels[0]` has a bit per rank; `levels[k + 1]` a bit per non-empty word of `levels[k]`.
    levels: Vec<Vec<u64>>,
}

impl ReadySet {
    /// An empty set for ranks `0..n`.
    pub(super) fn new(n: usize) -> ReadySet {
        let mut levels = Vec::new();
        let mut words = n.div_ceil(64).max(1);
        loop {
            levels.push(vec![0u64; words]);
            if words == 1 {
                return ReadySet { front: None, levels };
            }
            words = words.div_ceil(64);
        }
    }

    pub(super) fn insert(&mut self, rank: u32) {
        let rank = match self.front {
            None if self.is_empty_below() => {
                self.front = Some(rank);
                return;
            }
            Some(f) if rank < f => {
                self.front = Some(rank);
                f
            }
            _ => rank,
        };
        let mut i = rank as usize;
        for level in &mut self.levels {
            level[i / 64] |= 1 << (i % 64);
            i /= 64;
        }
    }

    fn is_empty_below(&self) -> bool {
        self.levels[self.levels.len() - 1][0] == 0
    }

    /// Removes and returns the smallest rank.
    pub(super) fn take_min(&mut self) -> Option<u32> {
        if let Some(f) = self.front.take() {
            return Some(f);
        }
        if self.is_empty_below() {
            return None;
        }
        let mut i = 0usize;
        for level in self.levels.iter().rev() {
            i = i * 64 + level[i].trailing_zeros() as usize;
        }
        let rank = i as u32;
        for level in &mut self.levels {
            let word = &mut level[i / 64];
            *word &= !(1 << (i % 64));
            if *word != 0 {
                break;
            }
            i /= 64;
        }
        Some(rank)
    }
}

#[cfg(test)]
mod tests {
    use super::ReadySet;

    #[test]
    fn takes_in_rank_order_across_levels() {
        for n in [2, 63, 64, 65, 4096, 4097, 300_000] {
            let mut s = ReadySet::new(n);
            let ranks: Vec<u32> = (0..n as u32).rev().step_by(97).collect();
            for &r in &ranks {
                s.insert(r);
            }
            let mut sorted = ranks.clone();
            sorted.sort_unstable();
            let taken: Vec<u32> = std::iter::from_fn(|| s.take_min()).collect();
            assert_eq!(taken, sorted, "n = {n}");
            // Interleaved: a smaller rank inserted after larger ones are taken comes out next.
            s.insert(n as u32 - 1);
            s.insert(0);
            assert_eq!(s.take_min(), Some(0));
            assert_eq!(s.take_min(), Some(n as u32 - 1));
            assert_eq!(s.take_min(), None);
        }
    }
}
