//! What the server knows of each root it validated: its diagnostics, the files it read, and
//! the last compile that succeeded (hover and navigation read it while the user types
//! through errors).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::compile::Compiled;
use crate::diag::Diagnostic;

use super::analysis::{Analysis, RootKind};

/// One root's state.
pub struct RootState {
    /// What it is validated as.
    pub kind: RootKind,
    /// Its latest diagnostics.
    pub diagnostics: Vec<Diagnostic>,
    /// The files its latest validation read.
    pub deps: BTreeSet<PathBuf>,
    /// Its last successful compile.
    pub compiled: Option<Arc<Compiled>>,
}

/// Every root's state, by key.
#[derive(Default)]
pub struct Store {
    /// The roots.
    pub roots: BTreeMap<PathBuf, RootState>,
}

impl Store {
    /// Records a validation of `key`; returns the files whose diagnostics may have changed
    /// (the root's among them).
    pub fn update(&mut self, key: &Path, kind: RootKind, analysis: Analysis) -> BTreeSet<PathBuf> {
        let mut touched: BTreeSet<PathBuf> = analysis.diagnostics.iter().map(|d| d.file.clone()).collect();
        // The root itself always: a clean file hears that it is clean.
        touched.insert(key.to_path_buf());
        let previous = self.roots.remove(key);
        let mut compiled = analysis.compiled;
        if let Some(p) = previous {
            touched.extend(p.diagnostics.into_iter().map(|d| d.file));
            compiled = compiled.or(p.compiled);
        }
        let state = RootState { kind, diagnostics: analysis.diagnostics, deps: analysis.deps, compiled };
        self.roots.insert(key.to_path_buf(), state);
        touched
    }

    /// Forgets a root; returns the files it had diagnostics in.
    pub fn remove(&mut self, key: &Path) -> BTreeSet<PathBuf> {
        self.roots.remove(key).map(|r| r.diagnostics.into_iter().map(|d| d.file).collect()).unwrap_or_default()
    }

    /// Every root's diagnostics in `file`, each once (a file two graphs include has its
    /// errors found twice).
    pub fn diagnostics_in(&self, file: &Path) -> Vec<&Diagnostic> {
        let mut out: Vec<&Diagnostic> = Vec::new();
        for d in self.roots.values().flat_map(|r| &r.diagnostics).filter(|d| d.file == file) {
            if !out.iter().any(|o| o.code == d.code && o.location == d.location && o.message == d.message) {
                out.push(d);
            }
        }
        out
    }

    /// The roots that read `file` when last validated.
    pub fn dependents(&self, file: &Path) -> Vec<PathBuf> {
        self.roots.iter().filter(|(_, r)| r.deps.contains(file)).map(|(k, _)| k.clone()).collect()
    }

    /// The last successful compile of a graph that reads `file` (the file itself first).
    pub fn compiled_for(&self, file: &Path) -> Option<Arc<Compiled>> {
        if let Some(c) = self.roots.get(file).and_then(|r| r.compiled.clone()) {
            return Some(c);
        }
        self.roots.values().filter(|r| r.deps.contains(file)).find_map(|r| r.compiled.clone())
    }
}
