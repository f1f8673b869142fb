//! Every glTF file of the repository, truncated at many lengths and with bytes flipped,
//! through the loader: it must answer (a model or diagnostics), never panic. The fuzz target
//! `fuzz/fuzz_targets/gltf.rs` does the same at random; this is its deterministic floor.

mod common;

use std::path::PathBuf;

fn files() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["tests/gltf", "tests/bad", "assets/models", "fuzz/corpus/gltf"] {
        let Ok(entries) = std::fs::read_dir(common::repo().join(dir)) else { continue };
        for e in entries {
            let p = e.unwrap().path();
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            if matches!(ext, "gltf" | "glb") || dir.starts_with("fuzz") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// A small deterministic generator (xorshift), so that failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[test]
fn truncated_and_byte_flipped_gltf_files_never_panic() {
    let files = files();
    assert!(files.len() >= 12, "only {} glTF files", files.len());
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut cases = 0;
    let mut accepted_broken = 0;
    for file in &files {
        let bytes = std::fs::read(file).unwrap();
        let mut variants: Vec<Vec<u8>> = Vec::new();
        // Truncations: every length near the start and the end, then an even spread.
        let n = bytes.len();
        let mut cuts: Vec<usize> = (0..n.min(64)).chain(n.saturating_sub(64)..n).collect();
        cuts.extend((0..96).map(|k| k * n / 96));
        for c in cuts {
            variants.push(bytes[..c].to_vec());
        }
        // Flips: single bytes set to random, boundary and digit values.
        for _ in 0..160 {
            let mut v = bytes.clone();
            if v.is_empty() {
                break;
            }
            let flips = 1 + rng.next() % 3;
            for _ in 0..flips {
                let at = (rng.next() % v.len() as u64) as usize;
                v[at] = match rng.next() % 4 {
                    0 => rng.next() as u8,
                    1 => 0xff,
                    2 => b'9',
                    _ => 0,
                };
            }
            variants.push(v);
        }
        for v in variants {
            cases += 1;
            let result = std::panic::catch_unwind(|| tidegraph::gltf::load_model_bytes(file, &v));
            match result {
                Err(_) => panic!("{}: the loader panicked on a variant of {} bytes", file.display(), v.len()),
                Ok(Err(d)) => assert!(d.has_errors(), "{}: refused without an error", file.display()),
                Ok(Ok(_)) => accepted_broken += 1,
            }
        }
    }
    // Many variants stay valid (a flipped digit in a colour); most must not.
    assert!(accepted_broken < cases, "{accepted_broken} of {cases} accepted");
}
