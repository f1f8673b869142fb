//! Scene text through loading, checks and mesh generation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tidegraph::diag::Source;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenes/fuzzed.ron");
        let _ = tidegraph::scene_file::load_scene_source(Source::new(path, text.to_owned()));
    }
});
