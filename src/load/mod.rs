//! Files to descriptions: reading, RON parsing with located errors, and the value spans that
//! later checks point at.

mod origin;
mod ron_file;
mod spans;

pub use origin::{ItemOrigin, MadeBy, NamedAt, Origins, Unit};
pub use ron_file::{parse_file, parse_str, read_source, Parsed};
pub use spans::SpanMap;

use std::path::{Path, PathBuf};

/// Resolves a path written in a file relative to that file's folder.
pub fn resolve(base_file: &Path, written: &str) -> PathBuf {
    let written = Path::new(written);
    if written.is_absolute() {
        return written.to_path_buf();
    }
    let joined = base_file.parent().unwrap_or(Path::new("")).join(written);
    normalize(&joined)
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
