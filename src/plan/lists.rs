//! Lists per key in one flat array (compressed rows): which passes read each texture, load
//! it, follow each pass. Two walks over the pairs and two allocations, none per key.

/// For each key `0..keys`, the values paired with it, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Lists<V = u32> {
    start: Vec<u32>,
    values: Vec<V>,
}

impl<V: Copy + Default> Lists<V> {
    /// Groups `(key, value)` pairs by key; `pairs` is walked twice.
    pub(super) fn new<I: Iterator<Item = (usize, V)> + Clone>(keys: usize, pairs: I) -> Lists<V> {
        let mut counts = vec![0u32; keys + 2];
        for (k, _) in pairs.clone() {
            counts[k + 2] += 1;
        }
        Lists::from_counts(counts, pairs)
    }

    /// [`Lists::new`] where the caller has counted: `counts[k + 2]` is how many values key
    /// k has (`counts` has two more entries than there are keys), and `pairs` is walked once.
    pub(super) fn from_counts<I: Iterator<Item = (usize, V)>>(counts: Vec<u32>, pairs: I) -> Lists<V> {
        // After the prefix sum `start[k + 1]` is where key k's values begin, and filling
        // advances it to where they end, which is `start[k + 1]` of the finished rows: one
        // array serves as both cursor and result.
        let mut start = counts;
        let keys = start.len() - 2;
        for i in 2..keys + 2 {
            start[i] += start[i - 1];
        }
        let mut values = vec![V::default(); start[keys + 1] as usize];
        for (k, v) in pairs {
            values[start[k + 1] as usize] = v;
            start[k + 1] += 1;
        }
        start.pop();
        Lists { start, values }
    }

    /// No values for any key, without walking or allocating anything.
    pub(super) fn empty() -> Lists<V> {
        Lists { start: Vec::new(), values: Vec::new() }
    }

    /// How many values there are in all.
    pub(super) fn len(&self) -> usize {
        self.values.len()
    }

    /// How many keys there are.
    pub(super) fn keys(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// The values of key `k`.
    pub(super) fn of(&self, k: usize) -> &[V] {
        if self.values.is_empty() {
            return &[];
        }
        &self.values[self.start[k] as usize..self.start[k + 1] as usize]
    }
}
