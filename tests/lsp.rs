//! `tidegraph lsp` driven over stdio by a client speaking LSP JSON-RPC, against the shipped
//! graphs: diagnostics from unsaved buffers (the edited graph's, and those of graphs that
//! include the edited file), cleared when fixed; hover, definition, references, completion,
//! rename and code actions, every answer checked; shutdown.

#[path = "lsp_support/client.rs"]
mod client;

use client::{pos, Client};
use serde_json::{json, Value};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn shipped(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap()
}

/// The 0-based line and column (ASCII text) of a byte offset.
fn line_col(text: &str, at: usize) -> (u32, u32) {
    let line = text[..at].matches('\n').count();
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (line as u32, (at - start) as u32)
}

#[test]
fn a_typo_is_reported_where_validate_puts_it_fixed_by_its_code_action_and_cleared() {
    let mut c = Client::start(&root());
    let text = shipped("graphs/ponds.ron");
    c.open("graphs/ponds.ron", &text);
    assert_eq!(c.diagnostics("graphs/ponds.ron", |_| true), Vec::<Value>::new(), "the shipped graph is clean");
    let typo = text.replacen("output: \"frame\"", "output: \"frme\"", 1);
    c.change("graphs/ponds.ron", 2, &typo);
    let diags = c.diagnostics("graphs/ponds.ron", |d| !d.is_empty());
    // `tidegraph validate` puts it on the name's string, quotes included.
    let (line, col) = pos(&typo, "\"frme\"", 0);
    let d = &diags[0];
    assert_eq!(
        (d["range"]["start"]["line"].as_u64(), d["range"]["start"]["character"].as_u64()),
        (Some(line.into()), Some(col.into())),
        "{d}"
    );
    assert_eq!(d["range"]["end"]["character"].as_u64(), Some(u64::from(col) + 6), "{d}");
    assert!(d["code"].as_str().unwrap().starts_with('E'), "{d}");
    assert!(d["message"].as_str().unwrap().contains("frme"), "{d}");
    assert_eq!(d["severity"], 1);
    let uri = c.uri("graphs/ponds.ron");
    let actions = c.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": d["range"], "context": {"diagnostics": [d]}}),
    );
    let action = &actions["result"][0];
    assert_eq!(action["title"], "Change to `frame`", "{actions}");
    let edit = &action["edit"]["changes"][uri.as_str()][0];
    assert_eq!((&edit["range"], edit["newText"].as_str()), (&d["range"], Some("\"frame\"")), "{actions}");
    c.change("graphs/ponds.ron", 3, &text);
    assert_eq!(c.diagnostics("graphs/ponds.ron", |d| d.is_empty()), Vec::<Value>::new());
    assert!(c.shutdown().success());
}

#[test]
fn an_edit_to_an_included_file_reports_in_the_graphs_that_include_it() {
    let mut c = Client::start(&root());
    let water = shipped("graphs/water.ron");
    c.open("graphs/water.ron", &water);
    c.diagnostics("graphs/water.ron", |_| true);
    // ponds.ron is not open: it instantiates `planar_water`, which the edit renames away.
    let renamed = water.replacen("name: \"planar_water\"", "name: \"planar_wader\"", 1);
    c.change("graphs/water.ron", 2, &renamed);
    let ponds = c.diagnostics("graphs/ponds.ron", |d| !d.is_empty());
    let ponds_text = shipped("graphs/ponds.ron");
    let (line, _) = pos(&ponds_text, "template: \"planar_water\"", 0);
    assert!(ponds.iter().any(|d| d["range"]["start"]["line"] == line), "{ponds:#?}");
    assert!(ponds.iter().any(|d| d["message"].as_str().unwrap().contains("planar_water")), "{ponds:#?}");
    c.change("graphs/water.ron", 3, &water);
    c.diagnostics("graphs/ponds.ron", |d| d.is_empty());
    // Superseded edits: many at once, and what is published last is of the last text.
    for v in 4..24 {
        let t = if v % 2 == 0 { &renamed } else { &water };
        c.change("graphs/water.ron", v, t);
    }
    c.change("graphs/water.ron", 24, &renamed);
    c.diagnostics("graphs/ponds.ron", |d| !d.is_empty());
    assert!(c.shutdown().success());
}

#[test]
fn hover_describes_textures_passes_bindings_and_options() {
    let mut c = Client::start(&root());
    let water = shipped("graphs/water.ron");
    c.open("graphs/water.ron", &water);
    c.diagnostics("graphs/water.ron", |_| true);
    let hover = |c: &mut Client, needle: &str, skip: usize| {
        // `anchor|needle`: the needle's first place after the anchor.
        let (anchor, needle) = needle.split_once('|').unwrap_or(("", needle));
        let from = water.find(anchor).unwrap();
        let at = from + water[from..].find(needle).unwrap();
        let (l, col) = line_col(&water, at + skip);
        let answer = c.at("textDocument/hover", "graphs/water.ron", l, col, json!({}));
        answer["result"]["contents"]["value"].as_str().unwrap_or_else(|| panic!("{answer}")).to_owned()
    };
    let shadow = hover(&mut c, "(name: \"sun_shadow\"", 8);
    for part in [
        "**texture** `sun_shadow`",
        "512x512",
        "Depth32Float",
        "written by: `sun_shadow`",
        "read by:",
        "`main`",
        "memory slot",
    ] {
        assert!(shadow.contains(part), "{part} in {shadow}");
    }
    let main = hover(&mut c, "name: \"main\"", 7);
    assert!(main.contains("**pass** `main`") && main.contains("runs ") && main.contains("writes: `frame`"), "{main}");
    let binding = hover(&mut c, "name: \"main\"|binding: 10", 9);
    assert!(binding.contains("@group(0) @binding(10) var shadow_map: texture_depth_2d_array;"), "{binding}");
    assert!(binding.contains("shaders/lit.wgsl:16"), "{binding}");
    let option = hover(&mut c, "(name: \"fresnel\"", 8);
    assert!(option.contains("**option** `fresnel`") && option.contains("Schlick Fresnel"), "{option}");
    let nothing = c.at("textDocument/hover", "graphs/water.ron", 0, 0, json!({}));
    assert_eq!(nothing["result"], Value::Null);
    assert!(c.shutdown().success());
}

#[test]
fn definition_and_references_find_every_name() {
    let mut c = Client::start(&root());
    let water = shipped("graphs/water.ron");
    c.open("graphs/water.ron", &water);
    let uri = c.uri("graphs/water.ron");
    let (l, col) = pos(&water, "pipeline: \"lit\"", 11);
    let def = c.at("textDocument/definition", "graphs/water.ron", l, col, json!({}));
    let (decl_line, decl_col) = pos(&water, "name: \"lit\"", 6);
    assert_eq!(def["result"][0]["uri"], uri.as_str(), "{def}");
    assert_eq!(def["result"][0]["range"]["start"], json!({"line": decl_line, "character": decl_col}), "{def}");
    let (l, col) = pos(&water, "shader: \"../shaders/lit.wgsl\"", 12);
    let def = c.at("textDocument/definition", "graphs/water.ron", l, col, json!({}));
    assert!(def["result"][0]["uri"].as_str().unwrap().ends_with("/shaders/lit.wgsl"), "{def}");
    // A template used in another file: ponds.ron's instance goes to water.ron.
    let ponds = shipped("graphs/ponds.ron");
    c.open("graphs/ponds.ron", &ponds);
    let (l, col) = pos(&ponds, "template: \"planar_water\"", 12);
    let def = c.at("textDocument/definition", "graphs/ponds.ron", l, col, json!({}));
    let (tl, _) = pos(&water, "name: \"planar_water\"", 0);
    assert_eq!(
        (def["result"][0]["uri"].as_str(), &def["result"][0]["range"]["start"]["line"]),
        (Some(uri.as_str()), &json!(tl)),
        "{def}"
    );
    // The texture `sun_shadow`, not the pass of that name.
    let (l, col) = pos(&water, "texture: \"sun_shadow\"", 11);
    let refs =
        c.at("textDocument/references", "graphs/water.ron", l, col, json!({"context": {"includeDeclaration": true}}));
    let found = refs["result"].as_array().unwrap_or_else(|| panic!("{refs}"));
    let (pass_line, _) = pos(&water, "name: \"sun_shadow\",\n", 0);
    let expected = water.matches("texture: \"sun_shadow\"").count() + 1;
    assert_eq!(found.len(), expected, "{refs}");
    assert!(found.iter().all(|r| r["range"]["start"]["line"] != pass_line), "{refs}");
    for r in found {
        let line = water.lines().nth(r["range"]["start"]["line"].as_u64().unwrap() as usize).unwrap();
        let (a, b) = (
            r["range"]["start"]["character"].as_u64().unwrap() as usize,
            r["range"]["end"]["character"].as_u64().unwrap() as usize,
        );
        assert_eq!(&line[a..b], "\"sun_shadow\"");
    }
    // planar_water: its declaration, water.ron's instance and ponds.ron's.
    let refs =
        c.at("textDocument/references", "graphs/ponds.ron", 9, 20, json!({"context": {"includeDeclaration": true}}));
    let files: Vec<&str> = refs["result"].as_array().unwrap().iter().map(|r| r["uri"].as_str().unwrap()).collect();
    assert_eq!(files.len(), 3, "{refs}");
    assert!(files.iter().any(|f| f.ends_with("ponds.ron")) && files.iter().any(|f| f.ends_with("water.ron")), "{refs}");
    assert!(c.shutdown().success());
}

#[test]
fn completion_offers_names_fields_and_values_with_their_documentation() {
    let mut c = Client::start(&root());
    let labels = |answer: &Value| -> Vec<String> {
        answer["result"]
            .as_array()
            .unwrap_or_else(|| panic!("{answer}"))
            .iter()
            .map(|i| i["label"].as_str().unwrap().to_owned())
            .collect()
    };
    let text = "Graph(\n    textures: [(name: \"frame\", format: Rgba16";
    c.open("graphs/untitled.ron", text);
    let answer = c.at("textDocument/completion", "graphs/untitled.ron", 1, 51, json!({}));
    assert_eq!(labels(&answer), ["Rgba16Float", "Rgba16Uint"], "{answer}");
    assert!(answer["result"][0]["documentation"]["value"].as_str().unwrap().contains("R8Unorm"), "{answer}");
    let text = "Graph(\n    textures: [(name: \"frame\", format: Rgba8Unorm), (name: \"depth\", format: Depth32Float)],\n    output: \"";
    c.change("graphs/untitled.ron", 2, text);
    let answer = c.at("textDocument/completion", "graphs/untitled.ron", 2, 13, json!({}));
    assert_eq!(labels(&answer), ["frame", "depth"], "{answer}");
    let text = "Graph(\n    textures: [(name: \"frame\", fo";
    c.change("graphs/untitled.ron", 3, text);
    let answer = c.at("textDocument/completion", "graphs/untitled.ron", 1, 36, json!({}));
    assert_eq!(labels(&answer), ["format"], "{answer}");
    let doc = answer["result"][0]["documentation"]["value"].as_str().unwrap();
    assert!(doc.contains("Rgba8UnormSrgb") && doc.contains("default: required"), "{doc}");
    let text = "Graph(\n    pipelines: [Render(name: \"p\", shader: \"a.wgsl\", cull: ";
    c.change("graphs/untitled.ron", 4, text);
    let answer = c.at("textDocument/completion", "graphs/untitled.ron", 1, 66, json!({}));
    assert_eq!(labels(&answer), ["None", "Front", "Back"], "{answer}");
    assert!(c.shutdown().success());
}

#[test]
fn rename_edits_every_file_that_uses_the_name() {
    let mut c = Client::start(&root());
    let water = shipped("graphs/water.ron");
    c.open("graphs/water.ron", &water);
    let (l, col) = pos(&water, "name: \"planar_water\"", 8);
    let prepare = c.at("textDocument/prepareRename", "graphs/water.ron", l, col, json!({}));
    assert_eq!(prepare["result"]["start"], json!({"line": l, "character": col - 1}), "{prepare}");
    let answer = c.at("textDocument/rename", "graphs/water.ron", l, col, json!({"newName": "planar_pond"}));
    let changes = answer["result"]["changes"].as_object().unwrap_or_else(|| panic!("{answer}"));
    let ponds = &changes[&c.uri("graphs/ponds.ron")];
    let here = &changes[&c.uri("graphs/water.ron")];
    assert_eq!(
        (ponds.as_array().unwrap().len(), here.as_array().unwrap().len()),
        (1, water.matches("\"planar_water\"").count())
    );
    assert!(here.as_array().unwrap().iter().all(|e| e["newText"] == "planar_pond"));
    let bad = c.at("textDocument/rename", "graphs/water.ron", l, col, json!({"newName": "a\"b"}));
    assert!(bad["error"]["code"].as_i64().is_some(), "{bad}");
    assert!(c.shutdown().success());
}

#[path = "lsp_support/robust.rs"]
mod robust;

#[path = "lsp_support/neovim.rs"]
mod neovim;
