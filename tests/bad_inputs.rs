//! The corpus of bad inputs under `tests/bad/`: every file is refused with a located error of
//! its expected code, the full text of the diagnostics is snapshot-tested against
//! `<file>.expected` (rewritten only with `TIDEGRAPH_BLESS_DIAGNOSTICS=1`; the
//! goldens' `TIDEGRAPH_BLESS` leaves them alone), and nothing panics.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Set to 1 to write the snapshots from this run.
const BLESS_ENV: &str = "TIDEGRAPH_BLESS_DIAGNOSTICS";

fn corpus() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(common::repo().join("tests/bad"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron" || e == "gltf" || e == "glb"))
        .map(|p| p.strip_prefix(common::repo()).unwrap().to_path_buf())
        .collect();
    files.sort();
    files
}

/// The diagnostics for a corpus file, as `validate` prints them, with paths relative to the
/// repository (the test runs in its root).
fn diagnose(file: &Path) -> String {
    let result = std::panic::catch_unwind(|| tidegraph::check_file(file));
    match result {
        Ok(Err(errors)) => {
            assert!(errors.has_errors(), "{}: only warnings", file.display());
            errors.to_string()
        }
        Ok(Ok(_)) => panic!("{} was accepted", file.display()),
        Err(_) => panic!("{} made tidegraph panic", file.display()),
    }
}

#[test]
fn the_corpus_is_large_enough() {
    assert!(corpus().len() >= 40, "only {} bad inputs", corpus().len());
}

#[test]
fn every_bad_input_has_a_located_error_matching_its_snapshot() {
    assert_eq!(std::env::current_dir().unwrap(), common::repo(), "tests run in the repository root");
    let bless = std::env::var(BLESS_ENV).as_deref() == Ok("1");
    let mut failures = Vec::new();
    for file in corpus() {
        let text = diagnose(&file);
        let first = text.lines().next().unwrap_or("");
        let located = first.split(": error[").next().is_some_and(|place| {
            let mut parts = place.rsplitn(3, ':');
            let col = parts.next().and_then(|c| c.parse::<usize>().ok());
            let line = parts.next().and_then(|l| l.parse::<usize>().ok());
            col.is_some_and(|c| c >= 1) && line.is_some_and(|l| l >= 1) && first.contains(": error[E")
        });
        assert!(located, "{}: first line is not `path:line:col: error[CODE]`: {first}", file.display());
        let snapshot = PathBuf::from(format!("{}.expected", file.display()));
        if bless {
            std::fs::write(&snapshot, &text).unwrap();
            continue;
        }
        match std::fs::read_to_string(&snapshot) {
            Ok(expected) if expected == text => {}
            Ok(expected) => failures.push(format!("{}:\n--- expected\n{expected}--- actual\n{text}", file.display())),
            Err(_) => failures.push(format!(
                "{}: no snapshot {} ({BLESS_ENV}=1 writes it)",
                file.display(),
                snapshot.display()
            )),
        }
    }
    assert!(failures.is_empty(), "{} snapshot(s) differ:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn validate_exits_1_on_every_bad_input_and_never_panics() {
    for file in corpus() {
        let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .arg("validate")
            .arg(&file)
            .current_dir(common::repo())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{}: {stderr}", file.display());
        assert!(stderr.contains(": error[E"), "{}: {stderr}", file.display());
    }
}
