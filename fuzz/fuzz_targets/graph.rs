//! Graph text through loading, validation against the shipped shaders and scene, and planning.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tidegraph::diag::Source;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        // Placed beside the shipped graphs, so that the paths it names can resolve.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../graphs/fuzzed.ron");
        let _ = tidegraph::compile_source(Source::new(path, text.to_owned()), None);
    }
});
