//! Typed handles and the slots they name. A handle is a slot's index and the generation the
//! slot had when the item was added: removing the item bumps the generation, so a handle
//! kept past its item's removal is stale, and is refused rather than naming the slot's next
//! occupant.

use std::marker::PhantomData;

/// A typed handle: which slot, and which of its occupants.
pub struct Handle<T> {
    index: u32,
    generation: u32,
    kind: PhantomData<fn() -> T>,
}

impl<T> Handle<T> {
    pub(crate) fn new(index: u32, generation: u32) -> Handle<T> {
        Handle { index, generation, kind: PhantomData }
    }

    /// The slot's index: dense, reused after removal, what GPU buffers are indexed by.
    pub fn index(self) -> usize {
        self.index as usize
    }

    /// The slot's generation when this handle was made.
    pub fn generation(self) -> u32 {
        self.generation
    }
}

// Derives would ask `T` for the traits; a handle is a pair of numbers whatever it names.
impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Handle<T> {}
impl<T> PartialEq for Handle<T> {
    fn eq(&self, other: &Self) -> bool {
        (self.index, self.generation) == (other.index, other.generation)
    }
}
impl<T> Eq for Handle<T> {}
impl<T> std::hash::Hash for Handle<T> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        (self.index, self.generation).hash(state);
    }
}
impl<T> std::fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}#{}.{}", short_type::<T>(), self.index, self.generation)
    }
}

fn short_type<T>() -> &'static str {
    let full = std::any::type_name::<T>();
    full.rsplit("::").next().unwrap_or(full)
}

/// Which slots are taken, by whom, and which are free to reuse.
#[derive(Clone, Debug, Default)]
pub(crate) struct Slots {
    /// Per slot: its generation, and whether an item lives there.
    entries: Vec<(u32, bool)>,
    free: Vec<u32>,
}

impl Slots {
    /// Every slot as taken, as a scene's items are when a world is made from it.
    pub(crate) fn full(n: usize) -> Slots {
        Slots { entries: vec![(0, true); n], free: Vec::new() }
    }

    /// Takes a slot: a free one where there is one (the caller writes the item there), else
    /// a new one at the end (the caller pushes the item).
    pub(crate) fn take<T>(&mut self) -> (Handle<T>, bool) {
        if let Some(i) = self.free.pop() {
            let e = &mut self.entries[i as usize];
            e.1 = true;
            return (Handle::new(i, e.0), false);
        }
        self.entries.push((0, true));
        (Handle::new(self.entries.len() as u32 - 1, 0), true)
    }

    /// Whether the handle names a live item.
    pub(crate) fn live<T>(&self, h: Handle<T>) -> bool {
        self.entries.get(h.index as usize).is_some_and(|&(g, live)| live && g == h.generation)
    }

    /// Whether slot `i` holds an item.
    pub(crate) fn occupied(&self, i: usize) -> bool {
        self.entries.get(i).is_some_and(|e| e.1)
    }

    /// The handle of the item in slot `i`, if one lives there.
    pub(crate) fn handle<T>(&self, i: usize) -> Option<Handle<T>> {
        self.entries.get(i).filter(|e| e.1).map(|e| Handle::new(i as u32, e.0))
    }

    /// Frees the handle's slot; `false` if the handle was stale.
    pub(crate) fn release<T>(&mut self, h: Handle<T>) -> bool {
        if !self.live(h) {
            return false;
        }
        let e = &mut self.entries[h.index as usize];
        e.0 = e.0.wrapping_add(1);
        e.1 = false;
        self.free.push(h.index);
        true
    }

    /// How many slots there are, taken or not.
    pub(crate) fn len(&self) -> usize {
        self.entries.len()
    }

    /// How many items live.
    pub(crate) fn count(&self) -> usize {
        self.entries.len() - self.free.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Boat;

    #[test]
    fn a_removed_items_handle_is_stale_and_its_slot_reused_under_a_new_generation() {
        let mut s = Slots::default();
        let (a, new_a) = s.take::<Boat>();
        let (b, _) = s.take::<Boat>();
        assert!(new_a && s.live(a) && s.live(b));
        assert!(s.release(a));
        assert!(!s.live(a), "removed");
        assert!(!s.release(a), "a stale handle frees nothing");
        let (c, new_c) = s.take::<Boat>();
        assert!(!new_c, "the slot is reused");
        assert_eq!(c.index(), a.index());
        assert_ne!(c, a, "under another generation");
        assert!(s.live(c) && !s.live(a));
        assert_eq!((s.len(), s.count()), (2, 2));
        assert_eq!(format!("{c:?}"), "Boat#0.1");
    }
}
