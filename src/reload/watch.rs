//! File events, debounced, filtered and normalised.
//!
//! The folders holding the graph's files are watched rather than the files themselves, so
//! that a file deleted and written again, or an editor's save-by-rename, is still seen.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use notify_debouncer_full::notify::{EventKind, RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{new_debouncer, DebounceEventResult, Debouncer, RecommendedCache};

/// How long events settle before a reload: long enough to merge an editor's write, rename and
/// metadata events, short enough to feel immediate.
pub const DEFAULT_DEBOUNCE: Duration = Duration::from_millis(30);

/// Files of these kinds matter even before a graph uses them: an edit that fixes a graph may
/// be the file it names and could not read (a new include, a new shader).
const SOURCES: [&str; 2] = ["ron", "wgsl"];

/// A debounced watcher over the folders of a set of files.
pub struct Watcher {
    debouncer: Debouncer<RecommendedWatcher, RecommendedCache>,
    events: Receiver<DebounceEventResult>,
    folders: BTreeSet<PathBuf>,
    /// Every file given to [`Watcher::watch_files`], normalised: whatever its kind (a glTF
    /// file, its buffers and images, a JPEG), a change to it is reported.
    files: BTreeSet<PathBuf>,
    ignored: BTreeSet<PathBuf>,
}

/// A batch of relevant changes.
#[derive(Clone, Debug)]
pub struct Changes {
    /// The files that changed, normalised, without repeats.
    pub paths: Vec<PathBuf>,
    /// When the first of them happened (for latency: the debounce is `now - first`).
    pub first: Instant,
}

impl Watcher {
    /// A watcher with the given debounce time.
    pub fn new(debounce: Duration) -> Result<Watcher, String> {
        let (tx, events) = std::sync::mpsc::channel();
        let debouncer = new_debouncer(debounce, Some(debounce / 3), tx).map_err(|e| e.to_string())?;
        Ok(Watcher { debouncer, events, folders: BTreeSet::new(), files: BTreeSet::new(), ignored: BTreeSet::new() })
    }

    /// Watches `files` through their folders (in addition to those already watched): a
    /// change to any of them is reported, and so is one to any graph, scene or shader source
    /// in those folders.
    pub fn watch_files(&mut self, files: &[PathBuf]) -> Result<(), String> {
        for f in files {
            let file = normalise(f);
            let folder = file.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."));
            self.files.insert(file);
            if self.folders.contains(&folder) || !folder.is_dir() {
                continue;
            }
            self.debouncer
                .watch(&folder, RecursiveMode::NonRecursive)
                .map_err(|e| format!("cannot watch `{}`: {e}", folder.display()))?;
            self.folders.insert(folder);
        }
        Ok(())
    }

    /// Never reports changes to this file (the PNG that watch mode itself writes).
    pub fn ignore(&mut self, file: &Path) {
        self.ignored.insert(normalise(file));
    }

    /// Waits up to `timeout` for relevant changes.
    pub fn wait(&self, timeout: Duration) -> Option<Changes> {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let batch = match self.events.recv_timeout(left) {
                Ok(Ok(batch)) => batch,
                Ok(Err(_)) => continue,
                Err(RecvTimeoutError::Timeout) | Err(RecvTimeoutError::Disconnected) => return None,
            };
            let mut paths = BTreeSet::new();
            let mut first: Option<Instant> = None;
            for e in batch {
                if matches!(e.event.kind, EventKind::Access(_)) {
                    continue;
                }
                for p in &e.event.paths {
                    let p = normalise(p);
                    let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                    let source = p.extension().is_some_and(|x| SOURCES.iter().any(|r| x == *r));
                    let relevant = source || self.files.contains(&p);
                    if relevant && !name.starts_with('.') && !self.ignored.contains(&p) {
                        paths.insert(p);
                        first = Some(first.map_or(e.time, |f: Instant| f.min(e.time)));
                    }
                }
            }
            if let Some(first) = first {
                return Some(Changes { paths: paths.into_iter().collect(), first });
            }
        }
    }
}

/// An absolute path with `.` and `..` resolved, whether or not the file exists right now.
pub fn normalise(p: &Path) -> PathBuf {
    let abs = if p.is_absolute() { p.to_path_buf() } else { std::env::current_dir().unwrap_or_default().join(p) };
    // The folder exists even while its file is being replaced: resolve links through it.
    match (abs.parent().and_then(|d| d.canonicalize().ok()), abs.file_name()) {
        (Some(dir), Some(name)) => dir.join(name),
        _ => crate::source::normalize(&abs),
    }
}
