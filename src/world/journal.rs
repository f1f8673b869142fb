//! What changed in a world, in order, so that each renderer drawing it uploads only that. A
//! renderer remembers how far it has read; the journal forgets its oldest entries once it
//! is long against the world, and a renderer that had not read that far starts again from
//! the whole world (a full sync), which is always correct, only slower.

/// The kind of item a change is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    /// A mesh.
    Mesh,
    /// A material.
    Material,
    /// An object (or one instance of a group).
    Object,
    /// A light.
    Light,
    /// A camera.
    Camera,
    /// A plane.
    Plane,
}

/// What happened to the item.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum What {
    /// It was added.
    Added,
    /// Its transform changed, nothing else.
    Moved,
    /// Something else changed (mesh, material, tags, visibility, factors, a light's colour).
    Changed,
    /// It was removed.
    Removed,
}

/// One change: an item's kind, its slot, and what happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Change {
    /// The kind of item.
    pub kind: ItemKind,
    /// Its slot index.
    pub index: u32,
    /// What happened.
    pub what: What,
}

/// The changes since some point, numbered: entry `i` of `entries` is change `start + i`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Journal {
    start: u64,
    entries: Vec<Change>,
}

/// The journal keeps at least this many entries before it forgets old ones.
const MIN_KEPT: usize = 4096;

impl Journal {
    pub(crate) fn push(&mut self, kind: ItemKind, index: usize, what: What) {
        self.entries.push(Change { kind, index: index as u32, what });
    }

    /// The number the next change will have: what a reader has read up to.
    pub(crate) fn end(&self) -> u64 {
        self.start + self.entries.len() as u64
    }

    /// The changes from number `from` on, or `None` where some of them are forgotten.
    pub(crate) fn since(&self, from: u64) -> Option<&[Change]> {
        let skip = from.checked_sub(self.start)?;
        self.entries.get(skip as usize..)
    }

    /// Forgets the older half once the journal is longer than `items` (and a minimum), so
    /// that a world moved every frame does not grow without end.
    pub(crate) fn trim(&mut self, items: usize) {
        let limit = MIN_KEPT.max(items.saturating_mul(4));
        if self.entries.len() > limit {
            let drop = self.entries.len() / 2;
            self.entries.drain(..drop);
            self.start += drop as u64;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readers_get_what_they_have_not_read_or_nothing_once_it_is_forgotten() {
        let mut j = Journal::default();
        let at = j.end();
        j.push(ItemKind::Object, 3, What::Moved);
        assert_eq!(j.since(at).unwrap().len(), 1);
        assert_eq!(j.since(j.end()).unwrap().len(), 0);
        for i in 0..10_000 {
            j.push(ItemKind::Object, i, What::Moved);
        }
        j.trim(10);
        assert!(j.since(at).is_none(), "forgotten: a full sync");
        assert!(j.since(j.end() - 5).unwrap().len() == 5);
    }
}
