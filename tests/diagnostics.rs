//! One test per diagnostic code: a small graph with one mistake, and the code, line and
//! column the diagnostic must point at. No GPU needed.

use std::path::Path;

use tidegraph::{Code, Diagnostic};

mod common;

const FS: &str = r#"
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(1.0, 0.5, 0.2, 1.0); }
"#;

const COPY: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var lin: sampler;
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main(v: VsOut) -> @location(0) vec4f { return textureSample(src, lin, v.p.xy / 64.0); }
"#;

const BASE: &str = r#"// a two-pass graph
Graph(
    output: "out",
    textures: [
        (name: "out", format: Rgba8UnormSrgb),
        (name: "tmp", format: Rgba8UnormSrgb),
    ],
    samplers: [(name: "lin")],
    pipelines: [
        Render(name: "fs", shader: "fs.wgsl", vertex_layout: None, targets: [(format: Rgba8UnormSrgb)]),
        Render(name: "copy", shader: "copy.wgsl", vertex_layout: None, targets: [(format: Rgba8UnormSrgb)]),
    ],
    passes: [
        Render(name: "first", pipeline: "fs", color: [(texture: "tmp")]),
        Render(name: "second", pipeline: "copy", color: [(texture: "out")], inputs: [Texture(binding: 0, texture: "tmp"), Sampler(binding: 1, sampler: "lin")]),
    ],
)
"#;

/// Compiles the base graph after `edits`, with the two shaders (also editable).
fn diagnose(edits: &[(&str, &str)], fs: &str, copy: &str) -> (String, Vec<Diagnostic>) {
    let mut graph = BASE.to_string();
    for (from, to) in edits {
        assert!(graph.contains(from), "`{from}` not in the base graph");
        graph = graph.replacen(from, to, 1);
    }
    let t = common::temp_files(&[("graph.ron", &graph), ("fs.wgsl", fs), ("copy.wgsl", copy)]);
    let diags = match tidegraph::compile(&t.path, None) {
        Ok(c) => c.warnings.0,
        Err(e) => e.0,
    };
    (graph, diags)
}

/// Line and column (1-based) of the first occurrence of `needle` in `text`, plus `skip` chars.
fn pos(text: &str, needle: &str, skip: usize) -> (usize, usize) {
    let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}` not found")) + skip;
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

fn expect(diags: &[Diagnostic], code: Code, file: &str, at: (usize, usize)) -> Diagnostic {
    let found = diags
        .iter()
        .find(|d| d.code == code)
        .unwrap_or_else(|| panic!("no {code} among:\n{}", diags.iter().map(|d| d.to_string()).collect::<String>()));
    assert_eq!(found.file.file_name().unwrap(), Path::new(file).as_os_str(), "{found}");
    assert_eq!((found.location.line, found.location.col), at, "{found}");
    // The rendered form starts with path:line:col: and shows the source line.
    let text = found.to_string();
    assert!(text.contains(&format!(":{}:{}: ", at.0, at.1)), "{text}");
    found.clone()
}

fn graph_case(edits: &[(&str, &str)], code: Code, needle: &str, skip: usize) -> Diagnostic {
    let (graph, diags) = diagnose(edits, FS, COPY);
    expect(&diags, code, "graph.ron", pos(&graph, needle, skip))
}

#[test]
fn base_graph_is_valid() {
    let (_, diags) = diagnose(&[], FS, COPY);
    assert!(diags.is_empty(), "{diags:?}");
}

#[test]
fn e0100_syntax() {
    graph_case(&[("(name: \"lin\")]", "(name: \"lin\"]]")], Code::Syntax, "]]", 0);
}

#[test]
fn e0101_unknown_field_suggests() {
    let d = graph_case(
        &[("(name: \"tmp\", format", "(name: \"tmp\", formt: Rgba8UnormSrgb, format")],
        Code::UnknownField,
        "formt",
        0,
    );
    assert!(d.help.unwrap().contains("`format`"));
}

#[test]
fn e0102_missing_field() {
    let (graph, diags) = diagnose(&[("(name: \"out\", format: Rgba8UnormSrgb)", "(name: \"out\")")], FS, COPY);
    let d = diags.iter().find(|d| d.code == Code::MissingField).expect("E0102");
    assert!(d.message.contains("`format`"), "{d}");
    assert_eq!(d.location.line, pos(&graph, "(name: \"out\")", 0).0);
}

#[test]
fn e0103_unknown_variant_suggests() {
    let d = graph_case(
        &[("format: Rgba8UnormSrgb),\n        (name: \"tmp\"", "format: Rgba8UnormSrbg),\n        (name: \"tmp\"")],
        Code::UnknownVariant,
        "Rgba8UnormSrbg",
        0,
    );
    assert!(d.help.unwrap().contains("Rgba8UnormSrgb"));
}

#[test]
fn e0104_duplicate_field() {
    graph_case(&[("(name: \"lin\")", "(name: \"lin\", name: \"x\")")], Code::DuplicateField, "name: \"x\"", 0);
}

#[test]
fn e0105_wrong_type() {
    graph_case(
        &[("(name: \"tmp\", format: Rgba8UnormSrgb)", "(name: \"tmp\", format: Rgba8UnormSrgb, samples: \"four\")")],
        Code::WrongType,
        "\"four\"",
        0,
    );
}

#[test]
fn e0106_too_deep() {
    let deep = format!("pipeline: \"fs\", params: {{\"x\": {}{}}}, color", "[".repeat(200), "]".repeat(200));
    let (graph, diags) = diagnose(&[("pipeline: \"fs\", color", &deep)], FS, COPY);
    let d = diags.iter().find(|d| d.code == Code::TooDeep).unwrap_or_else(|| panic!("{diags:?}"));
    assert_eq!(d.location.line, pos(&graph, "params", 0).0);
}

#[test]
fn e0107_empty_and_non_utf8_files() {
    let t = common::temp_files(&[("empty.ron", "  \n")]);
    let e = tidegraph::compile(&t.path, None).unwrap_err();
    assert_eq!(e.0[0].code, Code::BadFile);
    assert_eq!((e.0[0].location.line, e.0[0].location.col), (1, 1));
    let bad = t.dir.path().join("bad.ron");
    std::fs::write(&bad, b"Graph(\n  output: \"\xff\xfe\",\n)").unwrap();
    let e = tidegraph::compile(&bad, None).unwrap_err();
    assert_eq!(e.0[0].code, Code::BadFile);
    assert_eq!((e.0[0].location.line, e.0[0].location.col), (2, 12));
}

#[test]
fn e0200_unknown_texture_suggests() {
    let d = graph_case(&[("texture: \"tmp\")]", "texture: \"tpm\")]")], Code::UnknownName, "\"tpm\"", 0);
    assert_eq!(d.help.as_deref(), Some("did you mean `tmp`?"));
}

#[test]
fn e0200_unknown_pipeline_sampler_and_pass() {
    graph_case(&[("pipeline: \"copy\"", "pipeline: \"cpy\"")], Code::UnknownName, "\"cpy\"", 0);
    graph_case(&[("sampler: \"lin\"", "sampler: \"linear\"")], Code::UnknownName, "\"linear\"", 0);
    graph_case(
        &[("pipeline: \"fs\", color", "pipeline: \"fs\", after: [\"nobody\"], color")],
        Code::UnknownName,
        "\"nobody\"",
        0,
    );
}

#[test]
fn e0200_unknown_plane_and_camera() {
    // Without a scene the graph has the empty scene: no planes, one default camera.
    graph_case(
        &[("pipeline: \"fs\", color", "pipeline: \"fs\", clip: (plane: \"watr\", keep: Below), color")],
        Code::UnknownName,
        "\"watr\"",
        0,
    );
    graph_case(
        &[("pipeline: \"fs\", color", "pipeline: \"fs\", camera: \"side\", color")],
        Code::UnknownName,
        "\"side\"",
        0,
    );
}

#[test]
fn e0201_duplicate_name() {
    let d = graph_case(
        &[("(name: \"tmp\", format", "(name: \"out\", format")],
        Code::DuplicateName,
        "\"out\", format: Rgba8UnormSrgb),\n    ]",
        0,
    );
    assert!(d.message.contains("`out`"));
}

#[test]
fn e0202_bad_value() {
    graph_case(
        &[("(name: \"tmp\", format: Rgba8UnormSrgb)", "(name: \"tmp\", format: Rgba8UnormSrgb, size: Fixed(0, 16))")],
        Code::BadValue,
        "Fixed",
        0,
    );
    graph_case(
        &[("(name: \"tmp\", format: Rgba8UnormSrgb)", "(name: \"tmp\", format: Rgba8UnormSrgb, samples: 3)")],
        Code::BadValue,
        "3)",
        0,
    );
}

#[test]
fn e0300_cycle_names_its_path() {
    let (graph, diags) = diagnose(
        &[
            ("(name: \"tmp\", format: Rgba8UnormSrgb),", "(name: \"tmp\", format: Rgba8UnormSrgb),\n        (name: \"back\", format: Rgba8UnormSrgb),"),
            ("Render(name: \"first\", pipeline: \"fs\", color: [(texture: \"tmp\")]),",
             "Render(name: \"first\", pipeline: \"copy\", color: [(texture: \"tmp\")], inputs: [Texture(binding: 0, texture: \"back\"), Sampler(binding: 1, sampler: \"lin\")]),\n        Render(name: \"blur\", pipeline: \"copy\", color: [(texture: \"back\")], inputs: [Texture(binding: 0, texture: \"tmp\"), Sampler(binding: 1, sampler: \"lin\")]),"),
        ],
        FS,
        COPY,
    );
    let d = expect(&diags, Code::Cycle, "graph.ron", pos(&graph, "\"blur\"", 0));
    assert!(d.message.contains("blur -> first -> blur"), "{d}");
}

#[test]
fn e0301_read_before_write() {
    graph_case(
        &[
            (
                "(name: \"tmp\", format: Rgba8UnormSrgb),",
                "(name: \"tmp\", format: Rgba8UnormSrgb),\n        (name: \"never\", format: Rgba8UnormSrgb),",
            ),
            ("Texture(binding: 0, texture: \"tmp\")", "Texture(binding: 0, texture: \"never\")"),
        ],
        Code::ReadBeforeWrite,
        "\"never\")",
        0,
    );
}

#[test]
fn e0302_ambiguous_write_order() {
    let d = graph_case(
        &[("color: [(texture: \"tmp\")]),", "color: [(texture: \"tmp\")]),\n        Render(name: \"third\", pipeline: \"fs\", color: [(texture: \"out\", load: Load)]),\n        Render(name: \"fourth\", pipeline: \"fs\", color: [(texture: \"out\", load: Load)]),")],
        Code::AmbiguousWriteOrder,
        "\"out\", load: Load)]),\n        Render(name: \"fourth\"",
        0,
    );
    assert!(d.help.unwrap().contains("after"));
}

#[test]
fn e0303_output_not_written() {
    let (graph, diags) = diagnose(
        &[
            ("output: \"out\"", "output: \"tmp2\""),
            (
                "(name: \"tmp\", format: Rgba8UnormSrgb),",
                "(name: \"tmp\", format: Rgba8UnormSrgb),\n        (name: \"tmp2\", format: Rgba8UnormSrgb),",
            ),
        ],
        FS,
        COPY,
    );
    expect(&diags, Code::OutputNotWritten, "graph.ron", pos(&graph, "\"tmp2\"", 0));
}

#[test]
fn e0304_wrong_use() {
    graph_case(
        &[(
            "Render(name: \"first\", pipeline: \"fs\", color: [(texture: \"tmp\")])",
            "Render(name: \"first\", pipeline: \"fs\", color: [(texture: \"tmp\")], draw: Objects())",
        )],
        Code::WrongUse,
        "Objects",
        0,
    );
}

#[test]
fn e0400_format_mismatch() {
    graph_case(
        &[("(name: \"tmp\", format: Rgba8UnormSrgb)", "(name: \"tmp\", format: Rgba16Float)")],
        Code::FormatMismatch,
        "\"tmp\")]",
        0,
    );
}

#[test]
fn e0401_sample_count_mismatch() {
    graph_case(
        &[("(name: \"tmp\", format: Rgba8UnormSrgb)", "(name: \"tmp\", format: Rgba8UnormSrgb, samples: 4)")],
        Code::SampleCountMismatch,
        "\"tmp\")]",
        0,
    );
}

#[test]
fn e0402_depth_mismatch() {
    graph_case(
        &[(
            "Render(name: \"fs\", shader: \"fs.wgsl\", vertex_layout: None,",
            "Render(name: \"fs\", shader: \"fs.wgsl\", vertex_layout: None, depth: (format: Depth32Float),",
        )],
        Code::DepthMismatch,
        "Render(name: \"first\"",
        0,
    );
}

#[test]
fn e0500_missing_shader() {
    graph_case(&[("shader: \"fs.wgsl\"", "shader: \"nope.wgsl\"")], Code::MissingFile, "\"nope.wgsl\"", 0);
}

#[test]
fn e0501_wgsl_parse_error_in_the_shader_file() {
    let broken = FS.replace("return vec4f(1.0, 0.5, 0.2, 1.0);", "return vec4f(1.0, 0.5, 0.2, 1.0)");
    let (_, diags) = diagnose(&[], &broken, COPY);
    let (line, _) = pos(&broken, "return vec4f(1.0, 0.5", 0);
    let d = diags.iter().find(|d| d.code == Code::WgslParse).expect("E0501");
    assert_eq!(d.file.file_name().unwrap(), "fs.wgsl");
    assert_eq!(d.location.line, line, "{d}");
}

#[test]
fn e0502_wgsl_validation_error() {
    let broken = FS.replace("return vec4f(1.0, 0.5, 0.2, 1.0);", "let x: f32 = 1u; return vec4f(x);");
    let (_, diags) = diagnose(&[], &broken, COPY);
    let d = diags.iter().find(|d| matches!(d.code, Code::WgslValidation | Code::WgslParse)).expect("E0501/E0502");
    assert_eq!(d.file.file_name().unwrap(), "fs.wgsl");
    assert_eq!(d.location.line, pos(&broken, "let x", 0).0, "{d}");
    // Two outputs at one location: naga's validator, not its parser, refuses this.
    let invalid = FS.replace(
        "@fragment fn fs_main() -> @location(0) vec4f { return vec4f(1.0, 0.5, 0.2, 1.0); }",
        "struct Two { @location(0) a: vec4f, @location(0) b: vec4f }\n@fragment fn fs_main() -> Two { return Two(vec4f(1.0), vec4f(0.0)); }",
    );
    let (_, diags) = diagnose(&[], &invalid, COPY);
    let d = diags.iter().find(|d| d.code == Code::WgslValidation).unwrap_or_else(|| panic!("{diags:?}"));
    assert_eq!(d.file.file_name().unwrap(), "fs.wgsl");
    let line = d.location.line;
    assert!(line == pos(&invalid, "struct Two", 0).0 || line == pos(&invalid, "@fragment", 0).0, "{d}");
}

#[test]
fn e0503_missing_entry_point() {
    let d = graph_case(
        &[(
            "Render(name: \"fs\", shader: \"fs.wgsl\",",
            "Render(name: \"fs\", shader: \"fs.wgsl\", fragment: \"fs_mian\",",
        )],
        Code::MissingEntryPoint,
        "\"fs_mian\"",
        0,
    );
    assert_eq!(d.help.as_deref(), Some("did you mean `fs_main`?"));
}

#[test]
fn e0504_binding_not_in_shader() {
    graph_case(
        &[(
            "Sampler(binding: 1, sampler: \"lin\")",
            "Sampler(binding: 1, sampler: \"lin\"), Texture(binding: 5, texture: \"tmp\")",
        )],
        Code::BindingNotInShader,
        "Texture(binding: 5",
        0,
    );
}

#[test]
fn e0505_binding_kind_mismatch() {
    graph_case(
        &[(
            "Texture(binding: 0, texture: \"tmp\"), Sampler(binding: 1, sampler: \"lin\")",
            "Sampler(binding: 0, sampler: \"lin\"), Texture(binding: 1, texture: \"tmp\")",
        )],
        Code::BindingKindMismatch,
        "Sampler(binding: 0",
        0,
    );
}

#[test]
fn e0506_binding_not_provided_points_into_the_shader() {
    let (_, diags) = diagnose(&[(", Sampler(binding: 1, sampler: \"lin\")", "")], FS, COPY);
    expect(&diags, Code::BindingNotProvided, "copy.wgsl", pos(COPY, "var lin", 0));
}

#[test]
fn e0507_param_mismatch() {
    let shader = format!("{COPY}\n@group(0) @binding(2) var<uniform> params: P;\nstruct P {{ gain: f32 }}\n");
    let (graph, diags) = {
        let mut g = BASE.replace(
            "Sampler(binding: 1, sampler: \"lin\")]",
            "Sampler(binding: 1, sampler: \"lin\"), Params(binding: 2)], params: {\"gian\": 2.0}",
        );
        g = g.replace("{repo}", "");
        let t = common::temp_files(&[("graph.ron", &g), ("fs.wgsl", FS), ("copy.wgsl", &shader)]);
        (g, tidegraph::compile(&t.path, None).unwrap_err().0)
    };
    let d = diags.iter().find(|d| d.code == Code::ParamMismatch && d.message.contains("`gian`")).expect("E0507");
    assert_eq!((d.location.line, d.location.col), pos(&graph, "\"gian\"", 0), "{d}");
    assert_eq!(d.help.as_deref(), Some("did you mean `gain`?"));
}

#[test]
fn e0600_texture_over_limit() {
    let d = graph_case(
        &[(
            "(name: \"tmp\", format: Rgba8UnormSrgb)",
            "(name: \"tmp\", format: Rgba8UnormSrgb, size: Fixed(100000, 100000))",
        )],
        Code::OverLimit,
        "Fixed",
        0,
    );
    assert!(d.message.contains("32768"), "{d}");
}

#[test]
fn w0001_unread_texture_is_a_warning() {
    let (graph, diags) = diagnose(
        &[("(name: \"tmp\", format: Rgba8UnormSrgb),", "(name: \"tmp\", format: Rgba8UnormSrgb),\n        (name: \"spare\", format: Rgba8UnormSrgb),"), ("color: [(texture: \"tmp\")]),", "color: [(texture: \"tmp\")]),\n        Render(name: \"idle\", pipeline: \"fs\", color: [(texture: \"spare\")]),")],
        FS,
        COPY,
    );
    let d = expect(&diags, Code::UnreadTexture, "graph.ron", pos(&graph, "\"spare\"", 0));
    assert!(d.is_warning());
}

#[test]
fn all_errors_of_a_file_are_collected() {
    let (_, diags) = diagnose(
        &[("texture: \"tmp\")]", "texture: \"tpm\")]"), ("pipeline: \"copy\"", "pipeline: \"cpy\"")],
        FS,
        COPY,
    );
    assert!(diags.iter().filter(|d| d.code == Code::UnknownName).count() >= 2, "{diags:?}");
}

#[test]
fn check_is_the_one_call_for_user_tests() {
    for g in ["water.ron", "postprocess.ron", "mirror_floor.ron"] {
        let warnings = tidegraph::check(common::repo().join("graphs").join(g)).unwrap_or_else(|e| panic!("{e}"));
        assert!(warnings.is_empty(), "{warnings}");
    }
}
