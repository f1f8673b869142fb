//! The examples of `docs/graph-format.md`, read as the parser reads them, so that the docs
//! cannot drift from the file format: every `ron` block is cut into its top-level items, and
//! each item must parse as one of the descriptions (a texture, a pass, a field of a graph, of
//! a pass, of a pipeline or of a scene...). A block marked `ron graph` is a whole graph, as if
//! it stood in `graphs/`, and must validate; a `Scene(..)` block, as if in `assets/scenes/`,
//! must load. Sketches, which leave parts out with `...`, are skipped.

use std::path::Path;

use serde::de::DeserializeOwned;

use super::*;
use crate::diag::{Code, Diagnostics, Source};

const DOC: &str = include_str!("../../docs/graph-format.md");

/// Each `ron` block: its info string, its first line's number in the file, and its text.
fn blocks(doc: &str) -> Vec<(&str, usize, String)> {
    let mut out = Vec::new();
    let mut open: Option<(&str, usize, String)> = None;
    for (i, line) in doc.lines().enumerate() {
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) if info.starts_with("ron") => open = Some((info, i + 2, String::new())),
            (Some(_), Some(_)) => out.extend(open.take()),
            (Some((_, _, text)), None) => {
                text.push_str(line);
                text.push('\n');
            }
            _ => {}
        }
    }
    out
}

/// The text with string literals and comments blanked (byte for byte, so offsets stay), for
/// looking at its structure.
fn code_only(text: &str) -> String {
    let (mut out, mut in_str, mut comment, mut prev) = (String::new(), false, false, ' ');
    for c in text.chars() {
        match (in_str, comment, c) {
            (false, false, '"') => in_str = true,
            (true, _, '"') if prev != '\\' => in_str = false,
            (false, false, '/') if prev == '/' => {
                comment = true;
                out.pop();
                out.push(' ');
            }
            (_, true, '\n') => comment = false,
            _ => {}
        }
        if (in_str && c != '"') || (comment && c != '\n') {
            out.extend(std::iter::repeat_n(' ', c.len_utf8()));
        } else {
            out.push(c);
        }
        prev = c;
    }
    out
}

/// Top-level items: split where a comma or a line ends outside brackets.
fn items(text: &str) -> Vec<String> {
    let code = code_only(text);
    let (mut out, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (i, c) in code.char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' | '\n' if depth == 0 => {
                out.push(text[start..i].to_string());
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(text[start..].to_string());
    out.into_iter().filter(|s| !code_only(s).trim().is_empty()).collect()
}

fn parses<T: DeserializeOwned>(text: &str) -> Result<(), String> {
    crate::load::parse_str::<T>(Source::new("docs/graph-format.md", text.to_owned()), "example")
        .map(|_| ())
        .map_err(|d| d.to_string())
}

/// A graph field (or a composition section) within a minimal graph, composed: errors of
/// files it names that are not there are not the example's.
fn graph_field(item: &str) -> Result<(), String> {
    let text = format!("Graph(output: \"frame\", {}{item})", empty_but(item, &["passes", "textures", "pipelines"]));
    match crate::compose::compose(Source::new("graphs/docs.ron", text), &crate::compose::Settings::none()) {
        Ok(_) => Ok(()),
        Err(d) if d.errors().all(|e| e.code == Code::MissingFile) => Ok(()),
        Err(d) => Err(d.to_string()),
    }
}

/// `field: [], ` for each required list field but the one `item` gives.
fn empty_but(item: &str, required: &[&str]) -> String {
    let given = item.trim().split(':').next().unwrap_or_default();
    required.iter().filter(|f| **f != given).map(|f| format!("{f}: [], ")).collect()
}

/// Whether an item parses as any description it could be.
fn check_item(item: &str) -> Result<(), Vec<String>> {
    let t = item.trim();
    let tries: Vec<Result<(), String>> = if t.starts_with('(') {
        vec![
            parses::<TextureDesc>(t),
            parses::<SamplerDesc>(t),
            parses::<BufferDesc>(t),
            parses::<MaterialDesc>(t),
            parses::<ObjectDesc>(t),
            parses::<CameraDesc>(t),
            parses::<ModelDesc>(t),
        ]
    } else if code_only(t).split('(').next().is_some_and(|head| head.contains(':')) {
        vec![
            graph_field(t),
            parses::<PassDesc>(&format!("Render(name: \"p\", pipeline: \"p\", {t})")),
            parses::<PassDesc>(&format!("Compute(name: \"p\", pipeline: \"p\", {t})")),
            parses::<PipelineDesc>(&format!("Render(name: \"p\", shader: \"s.wgsl\", {t})")),
            parses::<SceneDesc>(&format!("Scene({}{t})", empty_but(t, &["cameras"]))),
        ]
    } else {
        vec![parses::<PassDesc>(t), parses::<PipelineDesc>(t), parses::<Input>(t), parses::<LightDesc>(t)]
    };
    if tries.iter().any(Result::is_ok) {
        Ok(())
    } else {
        Err(tries.into_iter().filter_map(Result::err).collect())
    }
}

fn whole(info: &str, text: &str) -> Result<(), Diagnostics> {
    if info.split_whitespace().any(|w| w == "graph") {
        let source = Source::new(crate::source::normalize(&repo().join("graphs/docs_example.ron")), text.to_owned());
        return crate::compile::compile_source(source, None).map(|_| ());
    }
    let source = Source::new(crate::source::normalize(&repo().join("assets/scenes/docs_example.ron")), text.to_owned());
    crate::scene_file::load_scene_source(source).map(|_| ())
}

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_example_of_the_graph_format_parses() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for (info, line, text) in blocks(DOC) {
        if code_only(&text).contains("...") {
            continue;
        }
        let head = text.trim_start();
        if info != "ron" || head.starts_with("Scene(") {
            if let Err(d) = whole(info, &text) {
                failures.push(format!("graph-format.md:{line}: the example does not validate:\n{d}"));
            }
            checked += 1;
            continue;
        }
        // The project file is the command line's, not the library's.
        if head.starts_with("Project(") {
            continue;
        }
        for item in items(&text) {
            checked += 1;
            if let Err(why) = check_item(&item) {
                failures.push(format!(
                    "graph-format.md:{line}: `{}` parses as nothing:\n{}",
                    item.trim(),
                    why.join("\n")
                ));
            }
        }
    }
    assert!(checked >= 40, "only {checked} examples found");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_wrong_example_is_caught() {
    // Positional `When`, as the docs once wrote it, is not what the parser takes.
    assert!(check_item("inputs: [When(\"shadows\", Texture(binding: 10, texture: \"sun_shadow\"))]").is_err());
    assert!(check_item("inputs: [When(enabled: \"shadows\", input: Texture(binding: 10, texture: \"sun_shadow\"))]")
        .is_ok());
    assert!(check_item("(name: \"t\", format: Rgba8Unorm, sise: Output)").is_err());
    assert_eq!(items("a: 1, b: (2,\n 3)\n// c\nd: [4]").len(), 3);
}
