//! glTF bytes (JSON or .glb) through the loader: container, JSON, validation, buffers,
//! images, accessors, meshes, tangents and the node hierarchy. Must answer with diagnostics,
//! never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // External files resolve beside the test files, so relative URIs reach real ones too.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/gltf/fuzzed.gltf");
    let _ = tidegraph::gltf::load_model_bytes(std::path::Path::new(path), data);
});
