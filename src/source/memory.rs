//! Files held in memory, and the paths asked for that it does not hold yet.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::io;
use std::path::{Path, PathBuf};

use super::FileSource;

/// Files by path, each its bytes or why it could not be had (a fetch's HTTP status and URL).
///
/// A loader that asks for a path it does not hold gets "not found", and the path is kept in
/// [`MemorySource::misses`]: the web viewer compiles, fetches what was missed, and compiles
/// again until nothing new is asked for, so it fetches exactly what the graph names (its
/// includes, scene, shaders and the modules they import, images, glTF files and their
/// buffers) without a second list.
#[derive(Debug, Default)]
pub struct MemorySource {
    files: RefCell<BTreeMap<PathBuf, Result<Vec<u8>, String>>>,
    misses: RefCell<BTreeSet<PathBuf>>,
}

impl MemorySource {
    /// Holds `bytes` as the file at `path`.
    pub fn insert(&self, path: impl AsRef<Path>, bytes: Vec<u8>) {
        self.files.borrow_mut().insert(key(path.as_ref()), Ok(bytes));
    }

    /// Records that the file at `path` cannot be had, and why (the message names its URL).
    pub fn insert_missing(&self, path: impl AsRef<Path>, why: String) {
        self.files.borrow_mut().insert(key(path.as_ref()), Err(why));
    }

    /// The held file's bytes, or why it could not be had; `None` if it was never asked for.
    pub fn get(&self, path: &Path) -> Option<Result<Vec<u8>, String>> {
        self.files.borrow().get(&key(path)).cloned()
    }

    /// Every path held, had or not.
    pub fn paths(&self) -> Vec<PathBuf> {
        self.files.borrow().keys().cloned().collect()
    }

    /// The paths asked for and not held, in order, since the last [`MemorySource::take_misses`].
    pub fn misses(&self) -> Vec<PathBuf> {
        self.misses.borrow().iter().cloned().collect()
    }

    /// [`MemorySource::misses`], forgetting them.
    pub fn take_misses(&self) -> Vec<PathBuf> {
        std::mem::take(&mut *self.misses.borrow_mut()).into_iter().collect()
    }

    fn look(&self, path: &Path) -> Option<Result<Vec<u8>, String>> {
        let k = key(path);
        let found = self.files.borrow().get(&k).cloned();
        if found.is_none() {
            self.misses.borrow_mut().insert(k);
        }
        found
    }
}

impl FileSource for MemorySource {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        match self.look(path) {
            Some(Ok(b)) => Ok(b),
            Some(Err(why)) => Err(io::Error::new(io::ErrorKind::NotFound, why)),
            None => Err(io::Error::new(io::ErrorKind::NotFound, "not fetched yet")),
        }
    }

    fn is_file(&self, path: &Path) -> bool {
        matches!(self.look(path), Some(Ok(_)))
    }

    fn is_dir(&self, _: &Path) -> bool {
        false
    }
}

/// Paths compare after `.` and `a/..` are removed, as the loaders write them.
fn key(path: &Path) -> PathBuf {
    super::normalize(path)
}
