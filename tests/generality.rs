//! The framework knows generic concepts only: nothing under `src/` names the showcase's water
//! or refraction (they are data in `graphs/` and WGSL in `shaders/`).

mod common;

fn sources(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else {
            out.push(p);
        }
    }
}

#[test]
fn src_never_mentions_water_or_refraction() {
    let mut files = Vec::new();
    sources(&common::repo().join("src"), &mut files);
    assert!(files.len() > 20);
    let mut hits = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_default().to_lowercase();
        for (n, line) in text.lines().enumerate() {
            if line.contains("water") || line.contains("refract") {
                hits.push(format!("{}:{}: {line}", f.display(), n + 1));
            }
        }
    }
    assert!(hits.is_empty(), "the framework must not know the showcase:\n{}", hits.join("\n"));
}
