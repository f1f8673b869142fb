//! A scene that places a glTF model: the input is cut at a line `====` into the scene's text
//! and the model's bytes (`.glb` or `.gltf`, by its first bytes), which the scene names as
//! `model.glb` or `model.gltf`; through scene loading and checks, the glTF loader, and a
//! graph's validation of the scene (the PBR graph's, which draws any glTF).
#![no_main]

use std::path::{Path, PathBuf};
use std::rc::Rc;

use libfuzzer_sys::fuzz_target;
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
    let cut = data.windows(6).position(|w| w == b"\n====\n");
    let (scene, model) = match cut {
        Some(i) => (&data[..i], &data[i + 6..]),
        None => (data, &[][..]),
    };
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let scenes = root.join("assets/scenes");
    let name = if model.starts_with(b"glTF") { "model.glb" } else { "model.gltf" };
    let scene_path = tidegraph::source::normalize(&scenes.join("fuzzed.ron"));
    let files = vec![(scene_path.clone(), scene.to_vec()), (tidegraph::source::normalize(&scenes.join(name)), model.to_vec())];
    with_source(Rc::new(Overlay(files)), || {
        let graph = tidegraph::source::normalize(&root.join("graphs/pbr.ron"));
        let _ = tidegraph::compile(&graph, Some(&scene_path));
    });
});
