//! Files to descriptions. Each RON file is read once into a tree that keeps where every
//! value was written ([`tree`], read by [`reader`]); descriptions are deserialized from the
//! tree by serde ([`de`]); and every message, from reading to the last check, takes its
//! place from the tree ([`lookup`]).

mod cursor;
mod de;
mod de_access;
mod de_any;
mod de_error;
pub(crate) mod lookup;
mod number;
mod origin;
pub(crate) mod print;
pub(crate) mod reader;
mod ron_file;
mod strings;
pub(crate) mod tree;

pub(crate) use origin::{ItemOrigin, MadeBy, NamedAt, Unit};
pub use ron_file::{parse_file, parse_str, read_source, Parsed};
pub(crate) use ron_file::{parse_node, parse_skipping, parse_value, read_diagnostic};

use std::path::{Path, PathBuf};

use crate::source::normalize;

/// Resolves a path written in a file relative to that file's folder.
pub fn resolve(base_file: &Path, written: &str) -> PathBuf {
    let written = Path::new(written);
    if written.is_absolute() {
        return written.to_path_buf();
    }
    let joined = base_file.parent().unwrap_or(Path::new("")).join(written);
    normalize(&joined)
}
