//! Name to index for one of a graph's lists (textures, samplers, pipelines, passes), with no
//! allocation per name: the names sit in one buffer and a hash table holds their indices.

use std::fmt;
use std::hash::BuildHasher;

use hashbrown::hash_table::{Entry, HashTable};
use rustc_hash::FxBuildHasher;

/// The names of a list, by index, and the index of each distinct name.
#[derive(Clone, Default)]
pub struct Names {
    /// Every name, one after the other.
    text: String,
    /// Per list entry, where its name ends in `text`.
    ends: Vec<u32>,
    /// The first index of each distinct name.
    table: HashTable<usize>,
}

impl Names {
    /// An empty index with room for `n` names.
    pub fn with_capacity(n: usize) -> Names {
        Names { text: String::with_capacity(n * 8), ends: Vec::with_capacity(n), table: HashTable::with_capacity(n) }
    }

    /// Adds the name of the list's next entry. If an earlier entry has the same name, returns
    /// its index, and the name keeps resolving to it.
    pub fn push(&mut self, name: &str) -> Option<usize> {
        let i = self.ends.len();
        self.text.push_str(name);
        self.ends.push(self.text.len() as u32);
        let Names { text, ends, table } = self;
        let name_of = |j: usize| name_in(text, ends, j);
        match table.entry(
            FxBuildHasher.hash_one(name),
            |&j| name_of(j) == name,
            |&j| FxBuildHasher.hash_one(name_of(j)),
        ) {
            Entry::Occupied(first) => Some(*first.get()),
            Entry::Vacant(slot) => {
                slot.insert(i);
                None
            }
        }
    }

    /// The index of `name`.
    pub fn get(&self, name: &str) -> Option<&usize> {
        self.table.find(hash(name), |&j| same(self.name(j), name))
    }

    /// The name of entry `i`.
    pub fn name(&self, i: usize) -> &str {
        name_in(&self.text, &self.ends, i)
    }

    /// How many entries the list has.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Whether the list is empty.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// The names, in list order (a repeated name once per entry).
    pub fn keys(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        (0..self.len()).map(|i| self.name(i))
    }
}

#[inline]
fn name_in<'a>(text: &'a str, ends: &[u32], i: usize) -> &'a str {
    let start = if i == 0 { 0 } else { ends[i - 1] as usize };
    &text[start..ends[i] as usize]
}

#[inline]
fn hash(name: &str) -> u64 {
    FxBuildHasher.hash_one(name)
}

/// String equality without a call to `memcmp` for the short names graphs use.
#[inline]
fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    a.len() == b.len() && if a.len() <= 16 { a.iter().zip(b).all(|(x, y)| x == y) } else { a == b }
}

impl std::ops::Index<&str> for Names {
    type Output = usize;

    /// The index of a name known to be there (validation has checked every name).
    fn index(&self, name: &str) -> &usize {
        self.get(name).unwrap_or_else(|| panic!("no entry named `{name}`"))
    }
}

impl std::ops::Index<&String> for Names {
    type Output = usize;

    fn index(&self, name: &String) -> &usize {
        &self[name.as_str()]
    }
}

impl fmt::Debug for Names {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_map().entries(self.keys().enumerate().map(|(i, n)| (n, i))).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::Names;

    #[test]
    fn finds_every_name_and_keeps_the_first_of_a_repeat() {
        let mut names = Names::with_capacity(0);
        for i in 0..1000 {
            assert_eq!(names.push(&format!("t{i}")), None);
        }
        assert_eq!(names.push("t17"), Some(17));
        assert_eq!(names.push(""), None);
        assert_eq!(names.len(), 1002);
        for i in 0..1000 {
            assert_eq!(names.get(&format!("t{i}")), Some(&i));
        }
        assert_eq!(names[""], 1001);
        assert_eq!(names.name(1000), "t17");
        assert_eq!(names.get("t1000"), None);
    }
}
