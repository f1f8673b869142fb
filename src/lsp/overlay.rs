//! What the server's compiles read: the editor's unsaved buffers where a file is open, the
//! file system elsewhere, every path asked for remembered. Those paths are what a graph
//! depends on, so an edit to any of them (an include, a shader, the scene) re-validates it,
//! whether or not the compile succeeded.
//!
//! Paths are kept relative to the workspace root where they lie under it, and resolved
//! against the root when read, so that messages name files as `tidegraph validate` run at
//! the root names them.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::source::FileSource;

/// The open documents' texts, by key (see [`Paths::key`]).
pub type Buffers = Arc<BTreeMap<PathBuf, Arc<str>>>;

/// Where the workspace is, and how its files are named.
#[derive(Clone, Debug)]
pub struct Paths {
    /// The workspace root (absolute).
    pub root: PathBuf,
}

impl Paths {
    /// The key of an absolute path: relative to the root when under it.
    pub fn key(&self, path: &Path) -> PathBuf {
        let path = crate::source::normalize(path);
        match path.strip_prefix(&self.root) {
            Ok(rel) if !rel.as_os_str().is_empty() => rel.to_path_buf(),
            _ => path,
        }
    }

    /// The absolute path of a key (or of a path a loader asked for, relative to the root).
    pub fn absolute(&self, key: &Path) -> PathBuf {
        crate::source::normalize(&self.root.join(key))
    }
}

/// The source a compile reads through.
pub struct Overlay {
    paths: Paths,
    buffers: Buffers,
    asked: RefCell<BTreeSet<PathBuf>>,
}

impl Overlay {
    /// Buffers over the files under `paths.root`.
    pub fn new(paths: Paths, buffers: Buffers) -> Overlay {
        Overlay { paths, buffers, asked: RefCell::default() }
    }

    /// Every file asked for, by key.
    pub fn asked(&self) -> BTreeSet<PathBuf> {
        self.asked.borrow().clone()
    }

    fn note(&self, path: &Path) -> PathBuf {
        let key = self.paths.key(&self.paths.absolute(path));
        self.asked.borrow_mut().insert(key.clone());
        key
    }
}

impl FileSource for Overlay {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        let key = self.note(path);
        match self.buffers.get(&key) {
            Some(text) => Ok(text.as_bytes().to_vec()),
            None => std::fs::read(self.paths.absolute(&key)),
        }
    }

    fn is_file(&self, path: &Path) -> bool {
        let key = self.note(path);
        self.buffers.contains_key(&key) || self.paths.absolute(&key).is_file()
    }

    fn is_dir(&self, path: &Path) -> bool {
        self.paths.absolute(path).is_dir()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buffers_answer_before_files_and_every_path_is_remembered() {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let paths = Paths { root: root.clone() };
        assert_eq!(paths.key(&root.join("graphs/../graphs/pbr.ron")), PathBuf::from("graphs/pbr.ron"));
        assert_eq!(paths.key(Path::new("/elsewhere/x.ron")), PathBuf::from("/elsewhere/x.ron"));
        let buffers: Buffers = Arc::new([(PathBuf::from("graphs/pbr.ron"), Arc::from("Graph()"))].into());
        let overlay = Overlay::new(paths, buffers);
        assert_eq!(overlay.read(Path::new("graphs/pbr.ron")).unwrap(), b"Graph()");
        let on_disk = std::fs::read(root.join("shaders/copy.wgsl")).unwrap();
        assert_eq!(overlay.read(Path::new("graphs/../shaders/copy.wgsl")).unwrap(), on_disk);
        assert!(!overlay.is_file(Path::new("graphs/none.ron")));
        assert!(overlay.is_dir(Path::new("graphs")));
        let asked: Vec<_> = overlay.asked().into_iter().collect();
        let expected: Vec<PathBuf> =
            ["graphs/none.ron", "graphs/pbr.ron", "shaders/copy.wgsl"].iter().map(PathBuf::from).collect();
        assert_eq!(asked, expected);
    }
}
