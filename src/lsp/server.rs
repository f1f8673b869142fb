//! The server's loop: the handshake, then every message in turn. Messages that have arrived
//! together are looked at together, so that a request cancelled, or about a document that a
//! later change edits, is answered at once with the error that says so instead of with a
//! stale answer. A handler that fails answers with an error and the loop goes on.

use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::notification::{self as note, Notification as _};
use lsp_types::{request as req, request::Request as _};
use lsp_types::{InitializeParams, Url};
use serde_json::Value;

use super::analysis::{kind_of, RootKind};
use super::documents::Documents;
use super::encoding::Encoding;
use super::overlay::Paths;
use super::store::Store;
use super::worker::{Job, Shared, Worker};
use super::workspace::Workspace;

/// The output size hover resolves texture sizes at, unless the client's settings say.
pub const DEFAULT_SIZE: (u32, u32) = (1280, 720);

/// The server's state on the main thread.
pub struct Server {
    /// What the worker shares.
    pub shared: Arc<Shared>,
    /// The open documents.
    pub docs: Documents,
    /// The workspace's files.
    pub workspace: Workspace,
    /// The output size for hover.
    pub size: (u32, u32),
    worker: Worker,
    shutdown: bool,
}

/// Runs the handshake and the loop on a connection.
pub fn serve(connection: Connection) -> std::io::Result<()> {
    let (id, params) = match connection.initialize_start() {
        Ok(p) => p,
        Err(e) => return Err(std::io::Error::other(e.to_string())),
    };
    let init: InitializeParams = serde_json::from_value(params).unwrap_or_default();
    let offered = init.capabilities.general.as_ref().and_then(|g| g.position_encodings.as_deref());
    let encoding = Encoding::negotiate(offered);
    let root = root_of(&init);
    let result = serde_json::json!({
        "capabilities": super::capabilities::capabilities(encoding),
        "serverInfo": {"name": "tidegraph", "version": env!("CARGO_PKG_VERSION")},
    });
    if let Err(e) = connection.initialize_finish(id, result) {
        return Err(std::io::Error::other(e.to_string()));
    }
    let paths = Paths { root: root.clone() };
    let shared = Arc::new(Shared {
        paths: paths.clone(),
        encoding,
        store: Mutex::new(Store::default()),
        sender: connection.sender.clone(),
    });
    let mut server = Server {
        worker: Worker::spawn(shared.clone()),
        shared,
        docs: Documents::default(),
        workspace: Workspace::scan(&paths),
        size: settings_size(init.initialization_options.as_ref()).unwrap_or(DEFAULT_SIZE),
        shutdown: false,
    };
    server.run(&connection);
    Ok(())
}

/// The workspace root: the client's first folder, else its root URI, else the current
/// directory.
fn root_of(init: &InitializeParams) -> PathBuf {
    #[allow(deprecated)]
    let uri = init.workspace_folders.as_ref().and_then(|f| f.first()).map(|f| f.uri.clone()).or(init.root_uri.clone());
    let dir = uri.and_then(|u| u.to_file_path().ok()).or_else(|| std::env::current_dir().ok()).unwrap_or_default();
    crate::source::normalize(&dir)
}

/// The output size from the client's settings: `{"size": [w, h]}` or `{"size": "WxH"}`,
/// under `tidegraph` or not.
pub fn settings_size(settings: Option<&Value>) -> Option<(u32, u32)> {
    let s = settings?;
    let size = s.get("tidegraph").and_then(|t| t.get("size")).or(s.get("size"))?;
    let (w, h) = match size {
        Value::Array(a) if a.len() == 2 => (a[0].as_u64()?, a[1].as_u64()?),
        Value::String(t) => {
            let (w, h) = t.split_once(['x', 'X'])?;
            (w.trim().parse().ok()?, h.trim().parse().ok()?)
        }
        _ => return None,
    };
    let fits = |v: u64| (1..=65_536).contains(&v);
    (fits(w) && fits(h)).then_some((w as u32, h as u32))
}

impl Server {
    fn run(&mut self, connection: &Connection) {
        while let Ok(first) = connection.receiver.recv() {
            let mut batch = vec![first];
            batch.extend(connection.receiver.try_iter());
            let stale = super::supersede::stale(&batch, &self.shared.paths);
            for (i, message) in batch.into_iter().enumerate() {
                let go_on = match message {
                    Message::Request(r) => {
                        match stale.get(&i) {
                            Some(code) => self.reply_error(r.id, *code as i32, "superseded by a later message"),
                            None => self.request(r),
                        }
                        true
                    }
                    Message::Notification(n) => self.notification(n),
                    Message::Response(_) => true,
                };
                if !go_on {
                    return;
                }
            }
        }
    }

    /// Answers one request; a handler's panic becomes an internal error.
    fn request(&mut self, r: Request) {
        if self.shutdown && r.method != req::Shutdown::METHOD {
            return self.reply_error(r.id, ErrorCode::InvalidRequest as i32, "the server is shutting down");
        }
        let id = r.id.clone();
        let answer = std::panic::catch_unwind(AssertUnwindSafe(|| self.dispatch(r)));
        match answer {
            Ok(Ok(value)) => self.send(Message::Response(Response::new_ok(id, value))),
            Ok(Err((code, why))) => self.reply_error(id, code, &why),
            Err(_) => self.reply_error(id, ErrorCode::InternalError as i32, "the request failed inside the server"),
        }
    }

    fn dispatch(&mut self, r: Request) -> Result<Value, (i32, String)> {
        let params = r.params;
        let bad = |e: serde_json::Error| (ErrorCode::InvalidParams as i32, e.to_string());
        macro_rules! handle {
            ($req:ty, $f:path) => {{
                let p: <$req as lsp_types::request::Request>::Params = serde_json::from_value(params).map_err(bad)?;
                let out: <$req as lsp_types::request::Request>::Result = $f(self, p)?;
                Ok(serde_json::to_value(out).unwrap_or(Value::Null))
            }};
        }
        match r.method.as_str() {
            req::Shutdown::METHOD => {
                self.shutdown = true;
                Ok(Value::Null)
            }
            req::HoverRequest::METHOD => handle!(req::HoverRequest, super::hover::hover),
            req::GotoDefinition::METHOD => handle!(req::GotoDefinition, super::navigate::definition),
            req::References::METHOD => handle!(req::References, super::navigate::references),
            req::PrepareRenameRequest::METHOD => handle!(req::PrepareRenameRequest, super::rename::prepare),
            req::Rename::METHOD => handle!(req::Rename, super::rename::rename),
            req::Completion::METHOD => handle!(req::Completion, super::complete::completion),
            req::CodeActionRequest::METHOD => handle!(req::CodeActionRequest, super::actions::code_actions),
            m => Err((ErrorCode::MethodNotFound as i32, format!("`{m}` is not served"))),
        }
    }

    /// Handles a notification; `false` ends the loop (`exit`).
    fn notification(&mut self, n: Notification) -> bool {
        let result = std::panic::catch_unwind(AssertUnwindSafe(|| self.notify(n)));
        result.unwrap_or(true)
    }

    fn notify(&mut self, n: Notification) -> bool {
        match n.method.as_str() {
            note::Exit::METHOD => return false,
            note::DidOpenTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params) {
                    if let Some(key) = self.key_of(&p.text_document.uri) {
                        self.docs.open(key.clone(), p.text_document.text, p.text_document.version);
                        self.edited(&key);
                    }
                }
            }
            note::DidChangeTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params) {
                    let Some(key) = self.key_of(&p.text_document.uri) else { return true };
                    let e = self.shared.encoding;
                    if self.docs.change(&key, p.text_document.version, p.content_changes, e) {
                        self.edited(&key);
                    }
                }
            }
            note::DidCloseTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params) {
                    if let Some(key) = self.key_of(&p.text_document.uri) {
                        self.docs.close(&key);
                        self.closed(&key);
                    }
                }
            }
            note::DidChangeConfiguration::METHOD => {
                if let Ok(p) = serde_json::from_value::<lsp_types::DidChangeConfigurationParams>(n.params) {
                    self.size = settings_size(Some(&p.settings)).unwrap_or(self.size);
                }
            }
            _ => {}
        }
        true
    }

    /// A document's key, for a `file:` URI.
    pub fn key_of(&self, uri: &Url) -> Option<PathBuf> {
        uri.to_file_path().ok().map(|p| self.shared.paths.key(&p))
    }

    /// The text of a file: its buffer, else the disk's.
    pub fn text(&self, key: &std::path::Path) -> Option<Arc<str>> {
        self.docs.text(key).or_else(|| std::fs::read_to_string(self.shared.paths.absolute(key)).ok().map(Arc::from))
    }

    /// A document changed (or opened): it and every root that reads it are validated.
    fn edited(&mut self, key: &std::path::Path) {
        if let Some(text) = self.docs.text(key) {
            self.workspace.update(&self.shared.paths, key, &text);
        }
        let roots = self.affected(key);
        self.submit(roots, Default::default());
    }

    /// A document closed: what reads it is validated against the disk, and roots that
    /// nothing open reads any more are forgotten.
    fn closed(&mut self, key: &std::path::Path) {
        if let Some(text) = self.text(key) {
            self.workspace.update(&self.shared.paths, key, &text);
        }
        let active = |this: &Server, root: &std::path::Path, deps: &std::collections::BTreeSet<PathBuf>| {
            this.docs.is_open(root) || deps.iter().any(|d| this.docs.is_open(d))
        };
        let (forget, keep): (Vec<_>, Vec<_>) = {
            let store = self.shared.store.lock().unwrap_or_else(|e| e.into_inner());
            store.roots.iter().map(|(k, r)| (k.clone(), active(self, k, &r.deps))).partition(|(_, a)| !a)
        };
        let keep: std::collections::BTreeSet<PathBuf> = keep.into_iter().map(|(k, _)| k).collect();
        let roots = self.affected(key).into_iter().filter(|(k, _)| keep.contains(k)).collect();
        self.submit(roots, forget.into_iter().map(|(k, _)| k).collect());
    }

    /// The roots an edit to `key` concerns: the file itself where it is a root, every root
    /// that read it when last validated, and every graph that names it; a WGSL file no graph
    /// uses is its own root.
    fn affected(&self, key: &std::path::Path) -> std::collections::BTreeMap<PathBuf, RootKind> {
        let mut roots = std::collections::BTreeMap::new();
        let text = self.text(key).unwrap_or_else(|| Arc::from(""));
        match kind_of(key, &text) {
            Some(RootKind::Graph) if !self.workspace.is_part(key) => {
                roots.insert(key.to_path_buf(), RootKind::Graph);
            }
            Some(RootKind::Scene) => {
                roots.insert(key.to_path_buf(), RootKind::Scene);
            }
            _ => {}
        }
        {
            let store = self.shared.store.lock().unwrap_or_else(|e| e.into_inner());
            for k in store.dependents(key) {
                let kind = store.roots[&k].kind;
                if kind != RootKind::Shader || k == key {
                    roots.insert(k, kind);
                }
            }
        }
        for k in self.workspace.users(key) {
            roots.entry(k).or_insert(RootKind::Graph);
        }
        if roots.is_empty() && kind_of(key, &text) == Some(RootKind::Shader) {
            roots.insert(key.to_path_buf(), RootKind::Shader);
        }
        roots
    }

    fn submit(
        &self,
        roots: std::collections::BTreeMap<PathBuf, RootKind>,
        forget: std::collections::BTreeSet<PathBuf>,
    ) {
        self.worker.submit(Job { roots, forget, buffers: self.docs.buffers(), versions: self.docs.versions() });
    }

    fn send(&self, m: Message) {
        let _ = self.shared.sender.send(m);
    }

    fn reply_error(&self, id: RequestId, code: i32, why: &str) {
        self.send(Message::Response(Response::new_err(id, code, why.to_owned())));
    }
}
