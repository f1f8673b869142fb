//! Mutations of the shipped files (truncation at every byte, byte flips, deleted and
//! duplicated lines) never panic, and every refusal is a located error. Deterministic, no GPU.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use tidegraph::diag::Source;

fn shipped() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["graphs", "assets/scenes"] {
        for e in std::fs::read_dir(common::repo().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "ron") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// One in this many mutations of the harbour's files is checked: they are a third of the
/// shipped bytes, and each valid mutant loads glTF models and compiles PBR shaders. The
/// buoy's scene is the pool's kinds of value again, with a model: sampled as well.
fn step(path: &Path) -> usize {
    if path.file_name().is_some_and(|n| ["harbour", "buoy"].iter().any(|s| n.to_string_lossy().contains(s))) {
        4
    } else {
        1
    }
}

/// Checks `text` as if it were the file at `path`: no panic; valid, or refused with errors
/// that name a file and a line.
fn assert_located(path: &Path, text: String, what: &str) {
    let result = catch_unwind(AssertUnwindSafe(|| tidegraph::check_source(Source::new(path, text.clone()))));
    match result {
        Err(_) => panic!("{} {what}: panicked on\n{text}", path.display()),
        Ok(Ok(_)) => {}
        Ok(Err(d)) => {
            assert!(d.has_errors(), "{} {what}: refused with warnings only", path.display());
            for e in d.errors() {
                assert!(e.location.line >= 1 && e.location.col >= 1, "{} {what}: unlocated {e}", path.display());
                assert!(!e.file.as_os_str().is_empty(), "{} {what}: no file in {e}", path.display());
                assert!(e.to_string().contains(&format!(":{}:{}: error[E", e.location.line, e.location.col)));
            }
        }
    }
}

#[test]
fn every_truncation_of_every_shipped_file() {
    for path in shipped() {
        let text = std::fs::read_to_string(&path).unwrap();
        for cut in (0..text.len()).filter(|&i| text.is_char_boundary(i)).step_by(step(&path)) {
            assert_located(&path, text[..cut].to_string(), &format!("cut at byte {cut}"));
        }
    }
}

#[test]
fn byte_flips_of_every_shipped_file() {
    let replacements = ['x', '"', '(', ')', '[', ']', ',', ':', '0', ' ', '\n', '{', '}', '/', '#', 'é'];
    for path in shipped() {
        let text = std::fs::read_to_string(&path).unwrap();
        let chars: Vec<char> = text.chars().collect();
        // Every seventh character, each replaced by a few of the characters above.
        for (i, _) in chars.iter().enumerate().filter(|(i, _)| i % (7 * step(&path)) == 0) {
            for r in replacements.iter().skip(i % 4).step_by(4) {
                let mut mutated = chars.clone();
                mutated[i] = *r;
                assert_located(&path, mutated.into_iter().collect(), &format!("char {i} -> {r:?}"));
            }
        }
    }
}

#[test]
fn deleted_and_duplicated_lines_of_every_shipped_file() {
    for path in shipped() {
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for i in (0..lines.len()).step_by(step(&path)) {
            let mut deleted = lines.clone();
            deleted.remove(i);
            assert_located(&path, deleted.join("\n"), &format!("line {} deleted", i + 1));
            let mut doubled = lines.clone();
            doubled.insert(i, lines[i]);
            assert_located(&path, doubled.join("\n"), &format!("line {} doubled", i + 1));
        }
    }
}

#[test]
fn deleted_lines_of_every_shipped_shader() {
    // Copies of the shipped tree, so that the graph finds the mutated shader by its path.
    let dir = common::project_copy();
    for (graph, shader) in
        [("water.ron", "water.wgsl"), ("water.ron", "lit.wgsl"), ("postprocess.ron", "upsample.wgsl")]
    {
        let shader_path = dir.path().join("shaders").join(shader);
        let original = std::fs::read_to_string(common::repo().join("shaders").join(shader)).unwrap();
        let lines: Vec<&str> = original.lines().collect();
        for i in 0..lines.len() {
            let mut deleted = lines.clone();
            deleted.remove(i);
            std::fs::write(&shader_path, deleted.join("\n")).unwrap();
            let graph_path = dir.path().join("graphs").join(graph);
            let text = std::fs::read_to_string(&graph_path).unwrap();
            assert_located(&graph_path, text, &format!("{shader} line {} deleted", i + 1));
        }
        std::fs::write(&shader_path, original).unwrap();
    }
}
