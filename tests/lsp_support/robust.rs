//! Bad input never ends the server: every file of `tests/bad/` (with `validate`'s codes and
//! positions), truncations and byte flips of the shipped graphs sent as edits, frames that
//! are not JSON-RPC, requests for files that are not open or do not exist. After each, the
//! server still answers.

use super::client::Client;
use super::root;
use serde_json::{json, Value};

/// `path:line:col: error[E0302]: ...` headers of a `.expected` file, for `path`.
fn expected(text: &str, path: &str) -> Vec<(String, u64, u64)> {
    text.lines()
        .filter_map(|l| {
            let rest = l.strip_prefix(path)?.strip_prefix(':')?;
            let mut parts = rest.splitn(3, ':');
            let line: u64 = parts.next()?.parse().ok()?;
            let col: u64 = parts.next()?.parse().ok()?;
            let code = parts.next()?.split('[').nth(1)?.split(']').next()?.to_owned();
            Some((code, line, col))
        })
        .collect()
}

fn still_serving(c: &mut Client) {
    let answer = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": c.uri("graphs/water.ron")}, "position": {"line": 0, "character": 0}}),
    );
    assert!(answer.get("result").is_some(), "{answer}");
    assert!(c.alive());
}

#[test]
fn every_bad_file_gets_validates_diagnostics() {
    let mut c = Client::start(&root());
    let mut dir: Vec<_> = std::fs::read_dir(root().join("tests/bad")).unwrap().flatten().map(|e| e.path()).collect();
    dir.sort();
    let mut compared = 0;
    for path in dir.iter().filter(|p| p.extension().is_some_and(|e| e == "ron" || e == "wgsl")) {
        let rel = format!("tests/bad/{}", path.file_name().unwrap().to_string_lossy());
        let Ok(text) = std::fs::read_to_string(path) else { continue };
        c.open(&rel, &text);
        let Ok(want) = std::fs::read_to_string(
            path.with_extension(format!("{}.expected", path.extension().unwrap().to_string_lossy())),
        ) else {
            continue;
        };
        let want = expected(&want, &rel);
        if want.is_empty() {
            continue;
        }
        let diags = c.diagnostics(&rel, |d| !d.is_empty());
        let got: Vec<(String, u64, u64)> = diags
            .iter()
            .map(|d| {
                (
                    d["code"].as_str().unwrap().to_owned(),
                    d["range"]["start"]["line"].as_u64().unwrap() + 1,
                    d["range"]["start"]["character"].as_u64().unwrap() + 1,
                )
            })
            .collect();
        for w in &want {
            // validate's line 0 is the whole file: the server shows it at the start.
            let w = if w.1 == 0 { (w.0.clone(), 1, 1) } else { w.clone() };
            assert!(got.contains(&w), "{rel}: validate says {w:?}; the server {got:?}");
        }
        compared += 1;
        c.notify("textDocument/didClose", json!({"textDocument": {"uri": c.uri(&rel)}}));
    }
    assert!(compared > 100, "only {compared} bad files compared");
    still_serving(&mut c);
    assert!(c.shutdown().success());
}

#[test]
fn truncations_and_byte_flips_of_the_shipped_graphs_are_served_through() {
    let mut c = Client::start(&root());
    let mut graphs: Vec<_> = std::fs::read_dir(root().join("graphs")).unwrap().flatten().map(|e| e.path()).collect();
    graphs.sort();
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for path in &graphs {
        let rel = format!("graphs/{}", path.file_name().unwrap().to_string_lossy());
        let text = std::fs::read_to_string(path).unwrap();
        c.open(&rel, &text);
        let mut version = 1;
        for k in 1..8 {
            version += 1;
            let mut cut = text.len() * k / 8;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            c.change(&rel, version, &text[..cut]);
        }
        for _ in 0..12 {
            version += 1;
            let mut bytes = text.clone().into_bytes();
            let at = (next() as usize) % bytes.len();
            if bytes[at].is_ascii() {
                bytes[at] = b"\"()[]{}:,$ax0\\\n"[(next() % 15) as usize];
            }
            c.change(&rel, version, &String::from_utf8_lossy(&bytes));
        }
        // Back to the file: its diagnostics are the file's own again.
        c.change(&rel, version + 1, &text);
        c.diagnostics(&rel, |d| d.iter().all(|d| d["severity"] != 1));
        let hover = c.at("textDocument/hover", &rel, 20, 12, json!({}));
        assert!(hover.get("result").is_some(), "{hover}");
    }
    still_serving(&mut c);
    assert!(c.shutdown().success());
}

#[test]
fn frames_that_are_not_json_rpc_and_unknown_files_are_answered_with_errors() {
    let mut c = Client::start(&root());
    c.send_raw(b"Content-Length: 9\r\n\r\n{not json");
    let e = c.wait(|m| m["error"]["code"] == -32700, super::client::PATIENCE).expect("a parse error");
    assert_eq!(e["id"], Value::Null);
    c.send(&json!({"jsonrpc": "2.0", "id": 77, "params": {}}));
    c.wait(|m| m["error"]["code"] == -32600, super::client::PATIENCE).expect("an invalid request");
    let unknown = c.request("tidegraph/nothing", json!({}));
    assert_eq!(unknown["error"]["code"], -32601, "{unknown}");
    let bad_params = c.request("textDocument/hover", json!({"textDocument": 3}));
    assert_eq!(bad_params["error"]["code"], -32602, "{bad_params}");
    // A file that does not exist and is not open: an error; one on disk, not open: read.
    let missing = c.at("textDocument/hover", "graphs/none.ron", 0, 0, json!({}));
    assert!(missing["error"]["message"].as_str().unwrap().contains("none.ron"), "{missing}");
    let not_open = c.at("textDocument/definition", "graphs/ponds.ron", 9, 20, json!({}));
    assert!(not_open["result"][0]["uri"].as_str().unwrap().ends_with("graphs/water.ron"), "{not_open}");
    let elsewhere = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": "untitled:1"}, "position": {"line": 0, "character": 0}}),
    );
    assert!(elsewhere.get("error").is_some(), "{elsewhere}");
    // A change and a close of a document never opened are ignored.
    c.change("graphs/never.ron", 2, "Graph(");
    c.notify("textDocument/didClose", json!({"textDocument": {"uri": c.uri("graphs/never.ron")}}));
    // A request cancelled in the same write is answered with the cancellation (or, if it
    // was read alone, answered).
    let id = 1_000;
    let hover = json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/hover", "params": {"textDocument": {"uri": c.uri("graphs/water.ron")}, "position": {"line": 0, "character": 0}}});
    let cancel = json!({"jsonrpc": "2.0", "method": "$/cancelRequest", "params": {"id": id}});
    let (a, b) = (hover.to_string(), cancel.to_string());
    c.send_raw(format!("Content-Length: {}\r\n\r\n{a}Content-Length: {}\r\n\r\n{b}", a.len(), b.len()).as_bytes());
    let answer = c.response(&json!(id));
    assert!(answer["error"]["code"] == -32800 || answer.get("result").is_some(), "{answer}");
    still_serving(&mut c);
    assert!(c.shutdown().success());
}
