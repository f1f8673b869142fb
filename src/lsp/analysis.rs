//! One root validated as `tidegraph validate` validates it, from the editor's buffers: a
//! graph compiled with its scene and shaders, a scene loaded, or a WGSL file that no graph
//! uses compiled alone. What it read is what it depends on.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use crate::compile::{compile_source_cached, Compiled, FileKind, ShaderCache};
use crate::compose::Settings;
use crate::diag::{Diagnostic, Diagnostics, Source};
use crate::project::{Project, PROJECT_FILE};
use crate::source::with_source;

use super::overlay::{Buffers, Overlay, Paths};

/// What a root is validated as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootKind {
    /// A graph file, with everything it names.
    Graph,
    /// A scene file alone.
    Scene,
    /// A WGSL file no graph uses, compiled alone.
    Shader,
}

/// What validating one root found.
pub struct Analysis {
    /// Every error and warning, each naming its file (by key).
    pub diagnostics: Vec<Diagnostic>,
    /// Every file it read, by key.
    pub deps: BTreeSet<PathBuf>,
    /// The compiled graph, where it compiled.
    pub compiled: Option<Arc<Compiled>>,
}

/// Validates `key` as `kind`, reading `buffers` over the files. `cache` keeps a graph's
/// shaders from one keystroke to the next.
pub fn analyze(paths: &Paths, buffers: &Buffers, key: &Path, kind: RootKind, cache: &mut ShaderCache) -> Analysis {
    let overlay = Rc::new(Overlay::new(paths.clone(), buffers.clone()));
    let (diagnostics, compiled) = with_source(overlay.clone(), || {
        let what = match kind {
            RootKind::Graph => "Graph",
            RootKind::Scene => "Scene",
            RootKind::Shader => "WGSL",
        };
        let text = match crate::load::read_source(key, what) {
            Ok(s) => s,
            Err(e) => return (e.0, None),
        };
        match kind {
            RootKind::Graph => graph(text, cache),
            RootKind::Scene => (scene(text), None),
            RootKind::Shader => (shader(text), None),
        }
    });
    Analysis { diagnostics, deps: overlay.asked(), compiled }
}

fn graph(text: Source, cache: &mut ShaderCache) -> (Vec<Diagnostic>, Option<Arc<Compiled>>) {
    cache.forget_changed();
    let settings = project_settings();
    match compile_source_cached(text, None, &settings, cache) {
        Ok(c) => (c.warnings.0.clone(), Some(Arc::new(c))),
        Err(Diagnostics(d)) => (d, None),
    }
}

fn scene(text: Source) -> Vec<Diagnostic> {
    match crate::scene_file::load_scene_source(text) {
        Ok(s) => s.warnings.0,
        Err(Diagnostics(d)) => d,
    }
}

fn shader(text: Source) -> Vec<Diagnostic> {
    match crate::shader::ShaderInfo::from_source(text) {
        Ok(_) => Vec::new(),
        Err(Diagnostics(d)) => d,
    }
}

/// The project file's option values, as the command line takes them; a project file that
/// does not read gives none (its own errors are the project file's, not the graph's).
pub fn project_settings() -> Settings {
    project().map(|p| p.settings()).unwrap_or_else(Settings::none)
}

/// The project file at the workspace root, if there is one that reads.
pub fn project() -> Option<Project> {
    let path = Path::new(PROJECT_FILE);
    crate::source::is_file(path).then(|| Project::read(path).ok()).flatten()
}

/// What a file is validated as, judged as `validate` judges it: WGSL by its extension,
/// RON by its text.
pub fn kind_of(key: &Path, text: &str) -> Option<RootKind> {
    match key.extension().and_then(|e| e.to_str()) {
        Some("wgsl") => Some(RootKind::Shader),
        Some("ron") if key.file_name().is_some_and(|n| n == PROJECT_FILE) => None,
        Some("ron") => Some(match crate::compile::sniff_text(text) {
            FileKind::Graph => RootKind::Graph,
            FileKind::Scene => RootKind::Scene,
        }),
        _ => None,
    }
}
