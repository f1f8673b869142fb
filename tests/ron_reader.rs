//! The reader and its Deserializer against ron itself: every shipped RON file, and
//! truncations and byte flips of them, are accepted by both or refused by both, and where
//! both accept, the descriptions are the same. No GPU.

mod common;

use std::fmt::Debug;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use tidegraph::desc::{GraphDesc, SceneDesc};
use tidegraph::diag::Source;

/// The project file, as the CLI reads it.
#[allow(dead_code)]
#[derive(Debug, serde::Deserialize)]
#[serde(rename = "Project", deny_unknown_fields)]
struct Project {
    default_graph: String,
    #[serde(default)]
    options: std::collections::BTreeMap<String, tidegraph::compose::Value>,
}

fn ron_reads<T: DeserializeOwned>(text: &str) -> Result<T, String> {
    use ron::extensions::Extensions;
    ron::Options::default()
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES | Extensions::IMPLICIT_SOME)
        .with_recursion_limit(64)
        .from_str::<T>(text)
        .map_err(|e| e.to_string())
}

fn we_read<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, String> {
    tidegraph::load::parse_str::<T>(Source::new(path, text.to_owned()), "value")
        .map(|p| p.value)
        .map_err(|e| e.to_string())
}

/// Where the two disagree on `text`, in words.
fn disagreement<T: DeserializeOwned + Debug>(path: &Path, text: &str) -> Option<String> {
    match (ron_reads::<T>(text), we_read::<T>(path, text)) {
        (Ok(a), Ok(b)) => {
            let (a, b) = (format!("{a:?}"), format!("{b:?}"));
            (a != b).then(|| format!("values differ:\n ron: {a}\n ours: {b}"))
        }
        (Err(_), Err(_)) => None,
        (Ok(_), Err(e)) => Some(format!("ron accepts, we refuse: {e}")),
        (Err(e), Ok(_)) => Some(format!("we accept, ron refuses: {e}")),
    }
}

/// What a file holds, by its top-level name; `None` for graph files that compose (ron
/// would read their `$` references and sections as errors, which is not what they are).
fn check(path: &Path, text: &str) -> Option<String> {
    let top = text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with("//") && !l.starts_with("#"));
    match top.unwrap_or("") {
        t if t.starts_with("Scene") => disagreement::<SceneDesc>(path, text),
        t if t.starts_with("Project") => disagreement::<Project>(path, text),
        _ if text.contains('$')
            || ["options:", "includes:", "templates:", "instances:"].iter().any(|s| text.contains(s)) =>
        {
            None
        }
        _ => disagreement::<GraphDesc>(path, text),
    }
}

fn ron_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            ron_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "ron") {
            out.push(p);
        }
    }
}

fn shipped() -> Vec<PathBuf> {
    let root = common::repo();
    let mut files = vec![root.join("tidegraph.ron")];
    for dir in ["graphs", "assets/scenes", "tests/graphs", "tests/bad"] {
        ron_files(&root.join(dir), &mut files);
    }
    files.sort();
    files
}

#[test]
fn every_shipped_file_reads_as_ron_reads_it() {
    let mut failures = Vec::new();
    for path in shipped() {
        let Ok(text) = std::fs::read_to_string(&path) else { continue };
        if let Some(d) = check(&path, &text) {
            failures.push(format!("{}: {d}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every eleventh character, cut there and replaced by one of a few characters; with
/// `TIDEGRAPH_RON_EXHAUSTIVE=1`, every character replaced by each of them (minutes).
#[test]
fn truncations_and_byte_flips_read_as_ron_reads_them() {
    let replacements = ['x', '"', '(', ')', '[', ']', ',', ':', '0', ' ', '{', '}', '/', '#', '_', '.'];
    let exhaustive = std::env::var("TIDEGRAPH_RON_EXHAUSTIVE").as_deref() == Ok("1");
    let (step, tries) = if exhaustive { (1, replacements.len()) } else { (11, 1) };
    let mut failures = Vec::new();
    let root = common::repo();
    let mut files = Vec::new();
    ron_files(&root.join("graphs"), &mut files);
    ron_files(&root.join("assets/scenes"), &mut files);
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let chars: Vec<char> = text.chars().collect();
        for i in (0..chars.len()).step_by(step) {
            let cut: String = chars[..i].iter().collect();
            if let Some(d) = check(&path, &cut) {
                failures.push(format!("{} cut at char {i}: {d}", path.display()));
            }
            for t in 0..tries {
                let r = replacements[(i + t) % replacements.len()];
                let mut flipped = chars.clone();
                flipped[i] = r;
                let flipped: String = flipped.into_iter().collect();
                if let Some(d) = check(&path, &flipped) {
                    failures.push(format!("{} char {i} -> {r:?}: {d}", path.display()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} disagreement(s):\n{}", failures.len(), failures.join("\n"));
}
