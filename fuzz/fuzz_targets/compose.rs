//! Composition: a root graph and two files it may include (cut from the input at lines
//! `====`), through includes, templates, options and `$` references, then validation and
//! planning against the shipped shaders and scenes (the files stand beside `graphs/`).
#![no_main]

use std::path::{Path, PathBuf};
use std::rc::Rc;

use libfuzzer_sys::fuzz_target;
use tidegraph::diag::Source;
use tidegraph::source::{with_source, FileSource, FileSystem};

/// The fuzzed files over the file system.
struct Overlay(Vec<(PathBuf, Vec<u8>)>);

impl FileSource for Overlay {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        match self.0.iter().find(|(p, _)| p == path) {
            Some((_, bytes)) => Ok(bytes.clone()),
            None => FileSystem.read(path),
        }
    }
    fn is_file(&self, path: &Path) -> bool {
        self.0.iter().any(|(p, _)| p == path) || FileSystem.is_file(path)
    }
    fn is_dir(&self, path: &Path) -> bool {
        FileSystem.is_dir(path)
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let graphs = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../graphs"));
    let mut parts = text.split("\n====\n");
    let root = parts.next().unwrap_or_default().to_owned();
    // The root includes them as `part.ron` and `lib.ron`.
    let files = ["part.ron", "lib.ron"]
        .iter()
        .zip(parts)
        .map(|(name, t)| (tidegraph::source::normalize(&graphs.join(name)), t.as_bytes().to_vec()))
        .collect();
    let path = tidegraph::source::normalize(&graphs.join("fuzzed.ron"));
    with_source(Rc::new(Overlay(files)), || {
        let _ = tidegraph::compile_source(Source::new(path, root), None);
    });
});
