//! Validation off the main thread, so that requests are answered while a graph compiles.
//! Jobs coalesce: the worker takes whatever has queued up as one job of the latest buffers,
//! and a root whose validation a later edit superseded is validated again instead of being
//! published; each root's diagnostics go out as soon as it is done.

use std::collections::{BTreeMap, BTreeSet};
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::thread;

use crossbeam_channel::{unbounded, Receiver, Sender};
use lsp_server::{Message, Notification};
use lsp_types::{notification::Notification as _, PublishDiagnosticsParams};

use super::analysis::{analyze, Analysis, RootKind};
use super::encoding::Encoding;
use super::overlay::{Buffers, Paths};
use super::publish::{convert, uri_of};
use super::store::Store;
use crate::compile::ShaderCache;
use crate::diag::{Code, Diagnostic};

/// What the main thread and the worker share.
pub struct Shared {
    /// The workspace's paths.
    pub paths: Paths,
    /// The client's position unit.
    pub encoding: Encoding,
    /// Every root's state.
    pub store: Mutex<Store>,
    /// Messages to the client.
    pub sender: Sender<Message>,
}

/// Roots to validate, against these buffers.
#[derive(Default)]
pub struct Job {
    /// The roots and what each is validated as.
    pub roots: BTreeMap<PathBuf, RootKind>,
    /// Roots to forget (closed, and nothing open reads them), their diagnostics cleared.
    pub forget: BTreeSet<PathBuf>,
    /// The open documents' texts.
    pub buffers: Buffers,
    /// The open documents' versions.
    pub versions: Arc<BTreeMap<PathBuf, i32>>,
}

impl Job {
    /// `later` queued after this: its buffers are the newer.
    fn merge(&mut self, later: Job) {
        for k in &later.roots {
            self.forget.remove(k.0);
        }
        for k in &later.forget {
            self.roots.remove(k);
        }
        self.roots.extend(later.roots);
        self.forget.extend(later.forget);
        self.buffers = later.buffers;
        self.versions = later.versions;
    }
}

/// The worker's end of the queue.
pub struct Worker {
    jobs: Sender<Job>,
}

impl Worker {
    /// Starts the worker thread.
    pub fn spawn(shared: Arc<Shared>) -> Worker {
        let (jobs, queue) = unbounded();
        thread::Builder::new()
            .name("tidegraph-lsp-validate".into())
            .spawn(move || run(&shared, &queue))
            .expect("a thread for validation");
        Worker { jobs }
    }

    /// Queues a job.
    pub fn submit(&self, job: Job) {
        let _ = self.jobs.send(job);
    }
}

fn run(shared: &Shared, queue: &Receiver<Job>) {
    let mut caches: BTreeMap<PathBuf, ShaderCache> = BTreeMap::new();
    let mut pending: Option<Job> = None;
    loop {
        let mut job = match pending.take() {
            Some(j) => j,
            None => match queue.recv() {
                Ok(j) => j,
                Err(_) => return,
            },
        };
        drain(queue, &mut job);
        for key in std::mem::take(&mut job.forget) {
            caches.remove(&key);
            let touched = lock(shared).remove(&key);
            publish(shared, &job, &touched);
        }
        let Some((key, kind)) = job.roots.pop_first() else { continue };
        let cache = caches.entry(key.clone()).or_default();
        let analysis = guarded(&shared.paths, &job.buffers, &key, kind, cache);
        drain(queue, &mut job);
        // An edit since superseded this result: the root is in the job again.
        if !job.roots.contains_key(&key) {
            let touched = lock(shared).update(&key, kind, analysis);
            publish(shared, &job, &touched);
        }
        pending = Some(job);
    }
}

fn drain(queue: &Receiver<Job>, job: &mut Job) {
    while let Ok(next) = queue.try_recv() {
        job.merge(next);
    }
}

/// [`analyze`], a panic in it turned into a diagnostic: bad input never ends the server.
fn guarded(paths: &Paths, buffers: &Buffers, key: &Path, kind: RootKind, cache: &mut ShaderCache) -> Analysis {
    let result = std::panic::catch_unwind(AssertUnwindSafe(|| analyze(paths, buffers, key, kind, cache)));
    result.unwrap_or_else(|_| {
        // What the cache held when it panicked is not trusted again.
        *cache = ShaderCache::default();
        let message = "tidegraph could not validate this file (an internal error); other files are still served";
        Analysis {
            diagnostics: vec![Diagnostic::file(Code::BadFile, key, message)],
            deps: [key.to_path_buf()].into(),
            compiled: None,
        }
    })
}

fn lock(shared: &Shared) -> std::sync::MutexGuard<'_, Store> {
    // A panic while the lock was held leaves the store as it was between two updates.
    shared.store.lock().unwrap_or_else(|e| e.into_inner())
}

/// Sends each file's diagnostics: every root's that lie in it (none clears them).
pub fn publish(shared: &Shared, job: &Job, files: &BTreeSet<PathBuf>) {
    for file in files {
        let Some(uri) = uri_of(&shared.paths, file) else { continue };
        let diagnostics = {
            let store = lock(shared);
            store
                .diagnostics_in(file)
                .into_iter()
                .map(|d| convert(d, &shared.paths, &job.buffers, shared.encoding))
                .collect()
        };
        let params = PublishDiagnosticsParams { uri, diagnostics, version: job.versions.get(file).copied() };
        let method = lsp_types::notification::PublishDiagnostics::METHOD.to_owned();
        let _ = shared.sender.send(Message::Notification(Notification::new(method, params)));
    }
}
