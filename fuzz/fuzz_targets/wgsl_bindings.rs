//! WGSL text in place of the showcase's composite shader: preprocessing, naga, reflection, and
//! the graph-against-shader binding checks.
#![no_main]

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use tidegraph::desc::GraphDesc;
use tidegraph::diag::Source;
use tidegraph::load::{read_source, resolve, Parsed};
use tidegraph::shader::ShaderInfo;

struct Fixture {
    graph: Parsed<GraphDesc>,
    scene: tidegraph::scene::Scene,
    lit: (PathBuf, ShaderInfo),
    target: PathBuf,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
        let path = root.join("graphs/water.ron");
        // The showcase composes (options, templates): its graph is what composition makes.
        let source = read_source(&path, "Graph").expect("the showcase reads");
        let graph = tidegraph::compose::compose(source, &tidegraph::Settings::none()).expect("the showcase composes").parsed;
        let scene = tidegraph::scene_file::load_scene(&root.join("assets/scenes/pool.ron")).expect("the scene loads");
        let lit_path = resolve(&path, "../shaders/lit.wgsl");
        let lit = ShaderInfo::load(&lit_path).expect("lit.wgsl loads");
        Fixture { graph, scene, lit: (lit_path, lit), target: resolve(&path, "../shaders/water.wgsl") }
    })
}

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let f = fixture();
        let fuzzed = ShaderInfo::from_source(Source::new(&f.target, text.to_owned()));
        let mut shaders = BTreeMap::new();
        shaders.insert(f.lit.0.clone(), Ok(f.lit.1.clone()));
        shaders.insert(f.target.clone(), fuzzed);
        let graph: Parsed<GraphDesc> = f.graph.clone();
        let paths = graph.value.pipelines.iter().map(|p| resolve(&graph.source.path, p.shader())).collect();
        let _ = tidegraph::validate::validate(graph, Some(&f.scene), paths, &shaders);
    }
});
