//! WGSL modules (`#import`): a user graph whose shader imports its own modules validates in
//! every configuration (a define tested only in a module included) and renders; an error in a
//! module is reported at the module's own line and column; a cycle and a missing module are
//! located at the `#import` that makes them.

mod common;

use std::path::{Path, PathBuf};

use tidegraph::gpu::RenderOptions;
use tidegraph::shader::ShaderInfo;
use tidegraph::Settings;

fn bands() -> PathBuf {
    common::repo().join("tests/graphs/modules/bands.ron")
}

/// Files written under a temporary folder, by relative path (folders made as needed).
fn tree(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

fn refused(shader: &Path) -> String {
    ShaderInfo::load(shader).expect_err("the shader is refused").to_string()
}

#[test]
fn a_user_graph_importing_its_own_modules_validates_in_every_configuration() {
    let warnings = tidegraph::check(bands()).unwrap_or_else(|e| panic!("{e}"));
    assert!(warnings.is_empty(), "{warnings}");
    let report = tidegraph::check_all_configurations(bands()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.checked, 2, "warm=false and warm=true");
    // The modules are among the graph's files (what reloads watch), each once.
    let files = common::compile(&bands(), None).files();
    for m in ["tests/shaders/modules/lib/band.wgsl", "tests/shaders/modules/lib/palette.wgsl"] {
        assert_eq!(files.iter().filter(|f| **f == common::repo().join(m)).count(), 1, "{m} in {files:?}");
    }
}

#[test]
fn an_error_under_a_define_only_a_module_tests_is_found_by_every_configuration() {
    let repo = common::repo();
    let read = |p: &str| std::fs::read_to_string(repo.join(p)).unwrap();
    let palette = read("tests/shaders/modules/lib/palette.wgsl");
    let broken = palette.replacen("const RIGHT = vec4f(1.0, 0.0, 0.0, 1.0);", "const RIGHT = vec3f(1.0, 0.0, 0.0);", 1);
    assert_ne!(palette, broken);
    let dir = tree(&[
        ("graphs/modules/bands.ron", &read("tests/graphs/modules/bands.ron")),
        ("shaders/modules/bands.wgsl", &read("tests/shaders/modules/bands.wgsl")),
        ("shaders/modules/lib/band.wgsl", &read("tests/shaders/modules/lib/band.wgsl")),
        ("shaders/modules/lib/palette.wgsl", &broken),
    ]);
    let graph = dir.path().join("graphs/modules/bands.ron");
    assert!(tidegraph::check(&graph).is_ok(), "the default configuration does not define WARM");
    let e = tidegraph::check_all_configurations(&graph).unwrap_err().to_string();
    // The select of the two colours, in the module that makes it.
    assert!(e.contains("shaders/modules/lib/band.wgsl:4:1: error[E0502]"), "{e}");
    assert!(e.contains("WARM defined") && e.contains("warm=true"), "{e}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_user_graph_importing_its_own_modules_renders() {
    let ctx = gpu_or_skip!();
    let colours = |settings: &Settings| {
        let c = tidegraph::compile_with(&bands(), None, settings).unwrap_or_else(|e| panic!("{e}"));
        let img = common::render_with(ctx, c, (64, 32), 0.0, RenderOptions { reuse: false, ..Default::default() }).1;
        let at = |x| {
            let p = img.get_pixel(x, 16);
            [p[0], p[1], p[2]]
        };
        (at(8), at(56))
    };
    assert_eq!(colours(&Settings::none()), ([0, 0, 255], [0, 255, 0]));
    assert_eq!(colours(&Settings::none().set("warm", true)), ([255, 128, 0], [255, 0, 0]));
}

#[test]
fn an_error_in_a_module_is_reported_at_the_modules_own_line_and_column() {
    let repo = common::repo();
    let module = repo.join("tests/bad/shaders/modules/misspelt.wgsl");
    let text = std::fs::read_to_string(&module).unwrap();
    let col = text.lines().nth(2).unwrap().find("scale").unwrap() + 1;
    let e = refused(&repo.join("tests/bad/shaders/module_error.wgsl"));
    let at = format!("{}:3:{col}: error[E0501]", module.display());
    assert!(e.starts_with(&at), "not at {at}: {e}");
    assert!(e.contains("in a module imported by") && e.contains("module_error.wgsl"), "{e}");

    // A validation error, and a binding the graph does not provide, in a module: each at the
    // module's line.
    let dir = tree(&[
        ("main.wgsl", "#import \"lib/m.wgsl\"\n@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }\n@fragment fn fs_main() -> @location(0) vec4f { return f(); }\n"),
        ("lib/m.wgsl", "// m\n\nfn f() -> vec4f { let x: u32 = 1.0; return vec4f(0.0); }\n"),
    ]);
    let e = refused(&dir.path().join("main.wgsl"));
    let at = format!("{}:3:", dir.path().join("lib/m.wgsl").display());
    assert!(e.starts_with(&at), "not at {at}: {e}");

    let graph = r#"Graph(
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(8, 8))],
    pipelines: [Render(name: "p", shader: "main.wgsl", vertex_layout: None, cull: None, targets: [(format: Rgba8Unorm)])],
    passes: [Render(name: "p", pipeline: "p", color: [(texture: "frame")])],
)"#;
    let dir = tree(&[
        ("graph.ron", graph),
        ("main.wgsl", "#import \"lib/t.wgsl\"\n@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }\n@fragment fn fs_main() -> @location(0) vec4f { return textureLoad(t, vec2i(0), 0); }\n"),
        ("lib/t.wgsl", "// The texture.\n@group(0) @binding(3) var t: texture_2d<f32>;\n"),
    ]);
    let e = tidegraph::check(dir.path().join("graph.ron")).unwrap_err().to_string();
    let at = format!("{}:2:23: error[E0506]", dir.path().join("lib/t.wgsl").display());
    assert!(e.contains(&at), "not at {at}: {e}");
}

#[test]
fn an_import_cycle_and_a_missing_module_are_located_at_their_import() {
    let repo = common::repo();
    let e = refused(&repo.join("tests/bad/shaders/import_cycle.wgsl"));
    let at = format!("{}:2:9: error[E0800]", repo.join("tests/bad/shaders/modules/cycle.wgsl").display());
    assert!(e.starts_with(&at), "not at {at}: {e}");
    assert!(e.contains("the import chain:") && e.contains("import_cycle.wgsl -> "), "{e}");

    let e = refused(&repo.join("tests/bad/shaders/import_missing.wgsl"));
    let at = format!("{}:2:9: error[E0500]", repo.join("tests/bad/shaders/import_missing.wgsl").display());
    assert!(e.starts_with(&at), "not at {at}: {e}");
    assert!(e.contains("nowhere.wgsl"), "{e}");

    // Malformed, unknown built-in, inside `#ifdef`: each at its line.
    for (text, at) in [
        ("#import shadow.wgsl\n", "1:9: error[E0501]"),
        ("// x\n#import tidegraph::shadows\n", "2:9: error[E0500]"),
        ("#ifdef X\n#import \"a.wgsl\"\n#endif\n", "2:9: error[E0501]"),
    ] {
        let dir = tree(&[("main.wgsl", text)]);
        let e = refused(&dir.path().join("main.wgsl"));
        assert!(e.contains(&format!("main.wgsl:{at}")), "{text:?}: {e}");
    }
}

#[test]
fn a_module_imported_twice_is_joined_once_and_its_edit_is_seen() {
    // Two modules import a third: it is read once. An edit to it is a new shader (the
    // compiled-shader memo keys on every module's text).
    let dir = tree(&[
        ("main.wgsl", "#import \"a.wgsl\"\n#import \"b.wgsl\"\n@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }\n@fragment fn fs_main() -> @location(0) vec4f { return vec4f(a() + b()); }\n"),
        ("a.wgsl", "#import \"c.wgsl\"\nfn a() -> f32 { return c(); }\n"),
        ("b.wgsl", "#import \"c.wgsl\"\nfn b() -> f32 { return c(); }\n"),
        ("c.wgsl", "fn c() -> f32 { return 0.25; }\n"),
    ]);
    let main = dir.path().join("main.wgsl");
    let s = ShaderInfo::load(&main).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<_> = s.modules.iter().map(|m| m.path.file_name().unwrap().to_str().unwrap()).collect();
    assert_eq!(names, ["a.wgsl", "c.wgsl", "b.wgsl"]);
    std::fs::write(dir.path().join("c.wgsl"), "fn c() -> f32 { return 0.5 }\n").unwrap();
    let e = refused(&main);
    assert!(e.starts_with(&format!("{}:1:", dir.path().join("c.wgsl").display())), "{e}");
}

#[test]
fn a_capability_tested_only_in_a_module_is_compiled_both_ways() {
    // The shader never names DEPTH_LOAD; its module does, with an error only where it is
    // defined: loading compiles that variant too, and the graph's configurations count it.
    let dir = tree(&[
        ("main.wgsl", "#import \"depth.wgsl\"\n@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f { return tg_fullscreen(i); }\n@fragment fn fs_main() -> @location(0) vec4f { return vec4f(depth()); }\n"),
        ("depth.wgsl", "#ifdef DEPTH_LOAD\nfn depth() -> f32 { return 1u; }\n#else\nfn depth() -> f32 { return 1.0; }\n#endif\n"),
    ]);
    let e = refused(&dir.path().join("main.wgsl"));
    assert!(e.starts_with(&format!("{}:2:", dir.path().join("depth.wgsl").display())), "{e}");
    assert!(e.contains("in the variant with DEPTH_LOAD defined"), "{e}");
}
