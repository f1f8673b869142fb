//! Latency of `tidegraph lsp`: a keystroke in a 1,000-pass graph (the compile benchmark's
//! *chain* and *wide* graphs) until the server publishes that version's diagnostics, over
//! stdio as an editor sees it. Each keystroke is one incremental edit that alternately
//! breaks and mends a texture name, so that every answer is a full validation with
//! diagnostics that change. `cargo bench --bench lsp`.

use std::time::{Duration, Instant};

use serde_json::json;

#[path = "support/graphs.rs"]
mod graphs;

#[path = "../tests/lsp_support/client.rs"]
mod client;

const KEYSTROKES: usize = 40;

fn main() {
    // `cargo test --benches` runs this with `--bench` absent: a short run then.
    let quick = !std::env::args().any(|a| a == "--bench");
    for shape in ["chain", "wide"] {
        let (dir, path, text) = graphs::project(shape, 1_000);
        let mut c = client::Client::start(dir.path());
        let rel = path.file_name().unwrap().to_string_lossy().into_owned();
        let start = Instant::now();
        c.open(&rel, &text);
        c.diagnostics(&rel, |_| true);
        let first = start.elapsed();
        let (line, col) = client::pos(&text, "texture: \"t", 10);
        let mut times = Vec::new();
        let n = if quick { 4 } else { KEYSTROKES };
        for k in 0..n {
            let version = k as i32 + 2;
            // Odd keystrokes type an `x` into the name, even ones delete it.
            let (end, insert) = if k % 2 == 0 { (col, "x") } else { (col + 1, "") };
            let range = json!({"start": {"line": line, "character": col}, "end": {"line": line, "character": end}});
            let params = json!({"textDocument": {"uri": c.uri(&rel), "version": version}, "contentChanges": [{"range": range, "text": insert}]});
            let sent = Instant::now();
            c.notify("textDocument/didChange", params);
            let uri = c.uri(&rel);
            c.wait(
                |m| {
                    m["method"] == "textDocument/publishDiagnostics"
                        && m["params"]["uri"] == uri.as_str()
                        && m["params"]["version"] == version
                },
                client::PATIENCE,
            )
            .expect("diagnostics of the keystroke");
            times.push(sent.elapsed());
        }
        c.shutdown();
        report(shape, first, &mut times);
    }
}

fn report(shape: &str, first: Duration, times: &mut [Duration]) {
    times.sort();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let p = |q: f64| ms(times[((times.len() - 1) as f64 * q).round() as usize]);
    println!(
        "lsp {shape} 1000 passes: open {:.1} ms; keystroke to diagnostics over {} keystrokes: min {:.1} ms, median {:.1} ms, p90 {:.1} ms, max {:.1} ms",
        ms(first),
        times.len(),
        ms(times[0]),
        p(0.5),
        p(0.9),
        ms(times[times.len() - 1])
    );
}
