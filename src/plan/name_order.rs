//! The passes in the order of their names: the scheduler's tie-break, which makes the order
//! independent of where passes stand in the file.
//!
//! Names are ordered bytewise, as `str` orders them. Each is keyed by its first eight bytes
//! as one big-endian integer and the keys are radix sorted, a pass per byte that differs
//! between names (so "p0" to "p9999" take four); names whose keys tie are then compared in
//! full. Linear in the passes, where a comparison sort took most of a graph's build time.

/// Pass indices by name, and each pass's rank in that order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NameOrder {
    /// Pass indices, by name.
    by_name: Vec<usize>,
    /// Each pass's position in `by_name`.
    rank: Vec<u32>,
}

impl NameOrder {
    /// The order of the passes named `names` (in pass order).
    pub fn new<'a>(names: impl ExactSizeIterator<Item = &'a str>) -> NameOrder {
        let names: Vec<&str> = names.collect();
        let by_name = by_name(&names);
        let mut rank = vec![0u32; names.len()];
        for (r, &p) in by_name.iter().enumerate() {
            rank[p] = r as u32;
        }
        NameOrder { by_name, rank }
    }

    /// The pass at rank `r`.
    pub fn pass(&self, r: u32) -> usize {
        self.by_name[r as usize]
    }

    /// The rank of pass `p`.
    pub fn rank(&self, p: usize) -> u32 {
        self.rank[p]
    }
}

/// Below this many names a comparison sort is quicker than radix passes.
const RADIX_FROM: usize = 64;

fn by_name(names: &[&str]) -> Vec<usize> {
    let prefix = |s: &str| {
        let mut k = [0u8; 8];
        let b = s.as_bytes();
        k[..b.len().min(8)].copy_from_slice(&b[..b.len().min(8)]);
        u64::from_be_bytes(k)
    };
    let mut keyed: Vec<(u64, u32)> = names.iter().enumerate().map(|(i, s)| (prefix(s), i as u32)).collect();
    if keyed.len() < RADIX_FROM {
        keyed.sort_unstable();
    } else {
        radix_sort(&mut keyed);
    }
    // Equal keys: the names agree on eight bytes (or are short and equal); compare in full.
    let mut i = 0;
    while i < keyed.len() {
        let j = i + keyed[i..].iter().take_while(|k| k.0 == keyed[i].0).count();
        if j - i > 1 {
            keyed[i..j].sort_unstable_by(|a, b| names[a.1 as usize].cmp(names[b.1 as usize]).then(a.1.cmp(&b.1)));
        }
        i = j;
    }
    keyed.into_iter().map(|(_, i)| i as usize).collect()
}

/// Stable LSD radix sort on the key, a byte per pass, skipping bytes all keys share.
fn radix_sort(keys: &mut Vec<(u64, u32)>) {
    let (all, any) = keys.iter().fold((u64::MAX, 0u64), |(a, o), k| (a & k.0, o | k.0));
    let differing = all ^ any;
    let bytes: Vec<u32> = (0..8).filter(|b| (differing >> (8 * b)) & 0xff != 0).collect();
    // Every byte's histogram in one walk.
    let mut counts = vec![[0u32; 256]; bytes.len()];
    for k in keys.iter() {
        for (c, &b) in counts.iter_mut().zip(&bytes) {
            c[((k.0 >> (8 * b)) & 0xff) as usize] += 1;
        }
    }
    let mut other = vec![(0u64, 0u32); keys.len()];
    for (c, &b) in counts.iter_mut().zip(&bytes) {
        let mut sum = 0;
        for slot in c.iter_mut() {
            let n = *slot;
            *slot = sum;
            sum += n;
        }
        for k in keys.iter() {
            let d = ((k.0 >> (8 * b)) & 0xff) as usize;
            other[c[d] as usize] = *k;
            c[d] += 1;
        }
        std::mem::swap(keys, &mut other);
    }
}

#[cfg(test)]
mod tests {
    use super::NameOrder;

    /// The order must be exactly `str`'s, ties to the earlier pass, at every size.
    #[test]
    fn orders_as_str_does() {
        let mut seed = 7u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for n in [0, 1, 5, 63, 64, 65, 1000, 5000] {
            let names: Vec<String> = (0..n)
                .map(|i| match next() % 4 {
                    0 => format!("p{i}"),
                    1 => format!("shared_prefix_{}", next() % 50),
                    2 => ["a", "a\0", "", "é", "Z"][(next() % 5) as usize].to_string(),
                    _ => format!("{:x}", next()),
                })
                .collect();
            let order = NameOrder::new(names.iter().map(String::as_str));
            let mut expected: Vec<usize> = (0..n).collect();
            expected.sort_by(|&a, &b| names[a].cmp(&names[b]).then(a.cmp(&b)));
            let got: Vec<usize> = (0..n as u32).map(|r| order.pass(r)).collect();
            assert_eq!(got, expected, "n = {n}");
            assert!((0..n).all(|p| order.pass(order.rank(p)) == p));
        }
    }
}
