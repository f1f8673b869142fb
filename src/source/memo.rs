//! Results kept by what they were made from: loaders whose output depends only on bytes
//! (a shader's text, a glTF file and the files it names) make each result once per process,
//! however often validation, reload, the language server or a test asks again.

use std::collections::HashMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, Mutex};

/// A bounded map from a key's hash to a result. When full it starts again empty: the
/// entries are cheap to make again, and a working set is a few dozen.
pub struct Memo<T> {
    entries: Mutex<Option<HashMap<u64, Arc<T>>>>,
    capacity: usize,
}

impl<T> Memo<T> {
    /// An empty memo that keeps at most `capacity` results.
    pub const fn new(capacity: usize) -> Memo<T> {
        Memo { entries: Mutex::new(None), capacity }
    }

    /// The result kept for `key`, if any.
    pub fn get(&self, key: u64) -> Option<Arc<T>> {
        self.entries.lock().ok()?.as_ref()?.get(&key).cloned()
    }

    /// Keeps `value` for `key` and returns it.
    pub fn put(&self, key: u64, value: T) -> Arc<T> {
        let value = Arc::new(value);
        if let Ok(mut guard) = self.entries.lock() {
            let map = guard.get_or_insert_with(HashMap::new);
            if map.len() >= self.capacity {
                map.clear();
            }
            map.insert(key, value.clone());
        }
        value
    }
}

/// The hash of everything a result was made from.
pub fn key(parts: impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_by_key_and_starts_again_when_full() {
        let m = Memo::new(2);
        m.put(key("a"), 1);
        m.put(key("b"), 2);
        assert_eq!(m.get(key("a")).as_deref(), Some(&1));
        assert_eq!(m.get(key("c")), None);
        m.put(key("c"), 3);
        assert_eq!(m.get(key("a")), None, "a full memo starts again");
        assert_eq!(m.get(key("c")).as_deref(), Some(&3));
    }
}
