//! The scheduler's ready set: passes whose predecessors have all run, taken smallest rank
//! first.
//!
//! A hierarchy of bit sets (one bit per rank, then one bit per non-empty word, up to one word):
//! insert and take cost a few word operations at any size. A binary heap costs log n per
//! operation, which dominated graphs where thousands of passes are ready at once.

use smallvec::SmallVec;

/// A set of ranks below a bound, with insert and take-smallest.
pub(super) struct ReadySet {
    /// The smallest rank, kept out of the bits: where one pass at a time is ready (a chain),
    /// the bits are never touched.
    front: Option<u32>,
    /// Every level's words, the finest first: level 0 has a bit per rank, level k + 1 a bit
    /// per non-empty word of level k, and the last level is one word.
    bits: Vec<u64>,
    /// Where each level starts in `bits`.
    starts: SmallVec<[usize; 4]>,
}

impl ReadySet {
    /// An empty set for ranks `0..n`.
    pub(super) fn new(n: usize) -> ReadySet {
        let mut starts = SmallVec::new();
        let mut words = n.div_ceil(64).max(1);
        let mut total = 0;
        loop {
            starts.push(total);
            total += words;
            if words == 1 {
                return ReadySet { front: None, bits: vec![0; total], starts };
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
        for &start in &self.starts {
            self.bits[start + i / 64] |= 1 << (i % 64);
            i /= 64;
        }
    }

    fn is_empty_below(&self) -> bool {
        self.bits[self.bits.len() - 1] == 0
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
        for &start in self.starts.iter().rev() {
            i = i * 64 + self.bits[start + i].trailing_zeros() as usize;
        }
        let rank = i as u32;
        for &start in &self.starts {
            let word = &mut self.bits[start + i / 64];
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
