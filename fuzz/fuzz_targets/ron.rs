//! RON text through the reader and its Deserializer alone: read as a graph, as a scene and
//! as the options of a graph, and composed (where `$` references are read too). Nothing may
//! panic, whatever the bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tidegraph::diag::Source;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let source = || Source::new("fuzzed.ron", text.to_owned());
        let _ = tidegraph::load::parse_str::<tidegraph::desc::GraphDesc>(source(), "Graph");
        let _ = tidegraph::load::parse_str::<tidegraph::desc::SceneDesc>(source(), "Scene");
        let _ = tidegraph::load::parse_str::<Vec<tidegraph::compose::OptionDecl>>(source(), "list of options");
        let _ = tidegraph::compose::compose(source(), &tidegraph::Settings::none());
    }
});
