//! Where the bytes of the files a graph names come from: the file system natively, or bytes
//! fetched ahead of time (the browser, where nothing can be read synchronously).
//!
//! Every loader reads through [`read`], [`is_file`] and [`is_dir`]. They consult the source
//! installed on this thread by [`with_source`], else the file system. A scoped source, rather
//! than a parameter, keeps every loader's signature as it is: `compile`, the scene and glTF
//! loaders and the renderer's image uploads all read the same way on both platforms.

mod memo;
mod memory;

pub use memo::{key as memo_key, Memo};
pub use memory::MemorySource;

use std::cell::RefCell;
use std::io;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// A place files are read from, by the paths the graph's files resolve to.
pub trait FileSource {
    /// The file's bytes.
    fn read(&self, path: &Path) -> io::Result<Vec<u8>>;
    /// Whether `path` is a file that [`FileSource::read`] can read.
    fn is_file(&self, path: &Path) -> bool;
    /// Whether `path` is a folder (messages say "is a directory" instead of "does not exist").
    fn is_dir(&self, path: &Path) -> bool;
}

/// The file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct FileSystem;

impl FileSource for FileSystem {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }
    fn is_file(&self, path: &Path) -> bool {
        path.is_file()
    }
    fn is_dir(&self, path: &Path) -> bool {
        path.is_dir()
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Rc<dyn FileSource>>> = const { RefCell::new(None) };
}

/// Runs `f` with `source` answering every read on this thread, then restores the previous
/// source (also when `f` panics).
pub fn with_source<R>(source: Rc<dyn FileSource>, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Rc<dyn FileSource>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            CURRENT.with(|c| *c.borrow_mut() = previous);
        }
    }
    let _restore = Restore(CURRENT.with(|c| c.borrow_mut().replace(source)));
    f()
}

fn current() -> Option<Rc<dyn FileSource>> {
    CURRENT.with(|c| c.borrow().clone())
}

/// Reads a file from the current source.
pub fn read(path: &Path) -> io::Result<Vec<u8>> {
    match current() {
        Some(s) => s.read(path),
        None => FileSystem.read(path),
    }
}

/// Whether the current source has a file at `path`.
pub fn is_file(path: &Path) -> bool {
    match current() {
        Some(s) => s.is_file(path),
        None => path.is_file(),
    }
}

/// Whether the current source has a folder at `path`.
pub fn is_dir(path: &Path) -> bool {
    match current() {
        Some(s) => s.is_dir(path),
        None => path.is_dir(),
    }
}

/// Decodes an image file from the current source, its format judged from its bytes (then its
/// extension).
pub fn read_image(path: &Path) -> Result<image::DynamicImage, String> {
    let bytes = read(path).map_err(|e| e.to_string())?;
    image_reader(path, &bytes)?.decode().map_err(|e| e.to_string())
}

/// An image file's width and height, from its header.
pub fn image_dimensions(path: &Path) -> Result<(u32, u32), String> {
    let bytes = read(path).map_err(|e| e.to_string())?;
    image_reader(path, &bytes)?.into_dimensions().map_err(|e| e.to_string())
}

fn image_reader<'a>(path: &Path, bytes: &'a [u8]) -> Result<image::ImageReader<io::Cursor<&'a [u8]>>, String> {
    let mut reader =
        image::ImageReader::new(io::Cursor::new(bytes)).with_guessed_format().map_err(|e| e.to_string())?;
    if reader.format().is_none() {
        reader.set_format(image::ImageFormat::from_path(path).map_err(|e| e.to_string())?);
    }
    Ok(reader)
}

/// Removes `.` and `name/..` pairs without touching the file system, so that the same file
/// always has the same name in messages and in the reload watcher.
pub fn normalize(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) => {}
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    let p: PathBuf = out.iter().collect();
    if p.as_os_str().is_empty() {
        PathBuf::from(".")
    } else {
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scoped_source_answers_reads_and_is_restored_after() {
        let memory = MemorySource::default();
        memory.insert("graphs/a.ron", b"Graph()".to_vec());
        let memory = Rc::new(memory);
        let inside =
            with_source(memory.clone(), || (read(Path::new("graphs/a.ron")).ok(), is_file(Path::new("graphs/b.ron"))));
        assert_eq!(inside, (Some(b"Graph()".to_vec()), false));
        assert_eq!(memory.misses(), vec![std::path::PathBuf::from("graphs/b.ron")]);
        // Outside the scope, the file system answers again.
        assert!(read(Path::new("graphs/a.ron")).is_err());
        assert!(is_file(Path::new("Cargo.toml")));
    }
}
