//! A client of `tidegraph lsp` over stdio, speaking LSP's JSON-RPC: what the language
//! server tests and the latency benchmark drive the server with.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

/// How long any answer may take before a test fails (a debug build on a busy machine).
pub const PATIENCE: Duration = Duration::from_secs(60);

/// A running server and what it has said.
pub struct Client {
    child: Child,
    stdin: ChildStdin,
    incoming: Receiver<Value>,
    /// Notifications and server requests received while waiting for something else.
    pub notes: Vec<Value>,
    next_id: i64,
    /// The workspace root.
    pub root: PathBuf,
}

impl Client {
    /// Starts `tidegraph lsp` in `root` and runs the handshake.
    pub fn start(root: &Path) -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .arg("lsp")
            .current_dir(root)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("tidegraph lsp starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = child.stdout.take().unwrap();
        let (tx, incoming) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            while let Some(v) = read_frame(&mut r) {
                if tx.send(v).is_err() {
                    break;
                }
            }
        });
        let mut c = Client { child, stdin, incoming, notes: Vec::new(), next_id: 0, root: root.to_path_buf() };
        let init = json!({"processId": null, "rootUri": c.uri(""), "capabilities": {}});
        let answer = c.request("initialize", init);
        assert!(answer["result"]["capabilities"]["hoverProvider"].as_bool().unwrap_or(false), "{answer}");
        c.notify("initialized", json!({}));
        c
    }

    /// The URI of a file under the root.
    pub fn uri(&self, rel: &str) -> String {
        let path = std::fs::canonicalize(&self.root).unwrap().join(rel);
        format!("file://{}", path.display())
    }

    /// Sends raw bytes.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        self.stdin.write_all(bytes).unwrap();
        self.stdin.flush().unwrap();
    }

    /// Sends a message, framed.
    pub fn send(&mut self, message: &Value) {
        let body = message.to_string();
        self.send_raw(format!("Content-Length: {}\r\n\r\n{body}", body.len()).as_bytes());
    }

    /// Sends a notification.
    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request without waiting; its id.
    pub fn send_request(&mut self, method: &str, params: Value) -> i64 {
        self.next_id += 1;
        let id = self.next_id;
        self.send(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        id
    }

    /// Sends a request and waits for its response (the whole message).
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.send_request(method, params);
        self.response(&json!(id))
    }

    /// Waits for the response to `id`.
    pub fn response(&mut self, id: &Value) -> Value {
        self.wait(|m| m.get("id") == Some(id) && m.get("method").is_none(), PATIENCE)
            .unwrap_or_else(|| panic!("no answer to {id}"))
    }

    /// Waits for a message that `want` accepts; others are kept in `notes`.
    pub fn wait(&mut self, mut want: impl FnMut(&Value) -> bool, patience: Duration) -> Option<Value> {
        if let Some(i) = self.notes.iter().position(&mut want) {
            return Some(self.notes.remove(i));
        }
        let deadline = Instant::now() + patience;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.incoming.recv_timeout(left) {
                Ok(m) if want(&m) => return Some(m),
                Ok(m) => self.notes.push(m),
                Err(RecvTimeoutError::Timeout | RecvTimeoutError::Disconnected) => return None,
            }
        }
    }

    /// Waits for diagnostics of `rel` that `want` accepts (earlier ones are dropped).
    pub fn diagnostics(&mut self, rel: &str, mut want: impl FnMut(&[Value]) -> bool) -> Vec<Value> {
        let uri = self.uri(rel);
        let m = self.wait(
            |m| {
                m["method"] == "textDocument/publishDiagnostics"
                    && m["params"]["uri"] == uri.as_str()
                    && want(m["params"]["diagnostics"].as_array().map(Vec::as_slice).unwrap_or_default())
            },
            PATIENCE,
        );
        let m = m.unwrap_or_else(|| panic!("no such diagnostics for {rel}; got {:#?}", self.notes));
        m["params"]["diagnostics"].as_array().cloned().unwrap_or_default()
    }

    /// Opens a file under the root with `text`.
    pub fn open(&mut self, rel: &str, text: &str) {
        let uri = self.uri(rel);
        let id = if rel.ends_with(".wgsl") { "wgsl" } else { "ron" };
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": id, "version": 1, "text": text}}),
        );
    }

    /// Replaces a document's whole text.
    pub fn change(&mut self, rel: &str, version: i32, text: &str) {
        let uri = self.uri(rel);
        let params = json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]});
        self.notify("textDocument/didChange", params);
    }

    /// A position request (`hover`, `definition`...) at a 0-based line and UTF-16 column.
    pub fn at(&mut self, method: &str, rel: &str, line: u32, col: u32, extra: Value) -> Value {
        let mut params = json!({"textDocument": {"uri": self.uri(rel)}, "position": {"line": line, "character": col}});
        if let (Some(p), Some(e)) = (params.as_object_mut(), extra.as_object()) {
            p.extend(e.clone());
        }
        self.request(method, params)
    }

    /// Shuts the server down and waits for it to exit; its exit status.
    pub fn shutdown(mut self) -> std::process::ExitStatus {
        let answer = self.request("shutdown", Value::Null);
        assert!(answer.get("error").is_none(), "{answer}");
        self.notify("exit", Value::Null);
        let deadline = Instant::now() + PATIENCE;
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status;
            }
            assert!(Instant::now() < deadline, "the server did not exit");
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Whether the process still runs.
    pub fn alive(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One `Content-Length` framed message.
fn read_frame(r: &mut impl BufRead) -> Option<Value> {
    let mut len = None;
    loop {
        let mut line = String::new();
        if r.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length: ") {
            len = v.parse().ok();
        }
    }
    let mut body = vec![0; len?];
    r.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

/// The 0-based line and column (in UTF-16 units) of the first `needle` in `text`, plus
/// `skip` characters.
pub fn pos(text: &str, needle: &str, skip: usize) -> (u32, u32) {
    let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}` not in the text"));
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..at].matches('\n').count() as u32;
    let col: usize = text[line_start..at].chars().map(char::len_utf16).sum::<usize>() + skip;
    (line, col as u32)
}
