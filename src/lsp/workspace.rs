//! The workspace's graph and scene files, and what each names (includes, shaders, scene),
//! read from their trees without compiling: so that an edit to a shader or an included file
//! re-validates every graph that uses it, open or not, before any of them was compiled.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::analysis::{kind_of, RootKind};
use super::overlay::Paths;
use crate::load::reader::read;
use crate::load::tree::{Kind, Node};

/// Folders never scanned: build output and what version control keeps.
const SKIP: [&str; 3] = ["target", "node_modules", "fuzz"];
/// At most this many files are scanned: a workspace far larger is not a tidegraph project.
const MAX_FILES: usize = 2_000;

/// One RON file of the workspace.
#[derive(Clone, Debug)]
pub struct FileInfo {
    /// What it is.
    pub kind: RootKind,
    /// The files it names, by key (includes, shaders, its scene).
    pub names: BTreeSet<PathBuf>,
    /// Whether it is a graph without an `output`: a part for others to include.
    pub partial: bool,
}

/// Every graph and scene file found, by key.
#[derive(Default)]
pub struct Workspace {
    /// The files.
    pub files: BTreeMap<PathBuf, FileInfo>,
}

impl Workspace {
    /// Scans the root's folders for RON files.
    pub fn scan(paths: &Paths) -> Workspace {
        let mut out = Workspace::default();
        let mut stack = vec![paths.root.clone()];
        let mut seen = 0;
        while let Some(dir) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&dir) else { continue };
            for entry in entries.flatten() {
                let path = entry.path();
                let name = entry.file_name().to_string_lossy().into_owned();
                if name.starts_with('.') || SKIP.contains(&name.as_str()) {
                    continue;
                }
                if path.is_dir() {
                    stack.push(path);
                } else if name.ends_with(".ron") && seen < MAX_FILES {
                    seen += 1;
                    if let Ok(text) = std::fs::read_to_string(&path) {
                        out.update(paths, &paths.key(&path), &text);
                    }
                }
            }
        }
        out
    }

    /// Reads (again) what a file names.
    pub fn update(&mut self, paths: &Paths, key: &Path, text: &str) {
        match kind_of(key, text) {
            Some(kind @ (RootKind::Graph | RootKind::Scene)) => {
                let (names, partial) = named_files(paths, key, text);
                self.files
                    .insert(key.to_path_buf(), FileInfo { kind, names, partial: partial && kind == RootKind::Graph });
            }
            _ => {
                self.files.remove(key);
            }
        }
    }

    /// Every file a graph reads, through its includes.
    pub fn closure(&self, key: &Path) -> BTreeSet<PathBuf> {
        let mut out = BTreeSet::new();
        let mut stack = vec![key.to_path_buf()];
        while let Some(k) = stack.pop() {
            if !out.insert(k.clone()) {
                continue;
            }
            if let Some(info) = self.files.get(&k) {
                stack.extend(info.names.iter().cloned());
            }
        }
        out
    }

    /// The graphs whose files include `key` or name it (the scanned view).
    pub fn users(&self, key: &Path) -> Vec<PathBuf> {
        self.files
            .iter()
            .filter(|(k, info)| info.kind == RootKind::Graph && !info.partial && k.as_path() != key)
            .filter(|(k, _)| self.closure(k).contains(key))
            .map(|(k, _)| k.clone())
            .collect()
    }

    /// Whether a graph is a part that other graphs include, validated through them.
    pub fn is_part(&self, key: &Path) -> bool {
        self.files.get(key).is_some_and(|f| f.partial) && !self.users(key).is_empty()
    }
}

/// The files a RON file names, by key, and whether it is a graph without an `output`.
fn named_files(paths: &Paths, key: &Path, text: &str) -> (BTreeSet<PathBuf>, bool) {
    let mut out = BTreeSet::new();
    let Ok(read) = read(text, true) else { return (out, false) };
    let root = &read.root;
    let mut add = |node: Option<&Node>| {
        if let Some(s) = node.and_then(Node::as_str) {
            out.insert(paths.key(&paths.absolute(&crate::load::resolve(key, s))));
        }
    };
    add(root.field("scene"));
    for inc in items(root, "includes") {
        add(inc.field("file"));
    }
    let templates = items(root, "templates");
    for p in items(root, "pipelines").chain(templates.flat_map(|t| items(t, "pipelines"))) {
        add(p.field("shader"));
    }
    (out, root.field("output").is_none())
}

/// The items of a list field.
pub fn items<'a>(node: &'a Node, list: &str) -> impl Iterator<Item = &'a Node> {
    let items = match node.field(list).map(|n| &n.kind) {
        Some(Kind::List(items)) => items.as_slice(),
        _ => &[],
    };
    items.iter().map(|n| match &n.kind {
        // `Render(..)` of one struct: the struct's fields are the variant's.
        Kind::Tuple(Some(_), inner) if inner.len() == 1 => &inner[0],
        _ => n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graphs_name_their_includes_shaders_and_scenes() {
        let dir = tempfile::tempdir().unwrap();
        let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
        write("main.ron", r#"Graph(scene: "s.ron", output: "o", includes: [(file: "part.ron")], passes: [])"#);
        write(
            "part.ron",
            r#"Graph(pipelines: [Render(name: "p", shader: "p.wgsl")], templates: [(name: "t", pipelines: [Render(name: "q", shader: "q.wgsl")])])"#,
        );
        write("s.ron", r#"Scene(objects: [])"#);
        let paths = Paths { root: crate::source::normalize(dir.path()) };
        let ws = Workspace::scan(&paths);
        let closure = ws.closure(Path::new("main.ron"));
        let expected: BTreeSet<PathBuf> =
            ["main.ron", "part.ron", "p.wgsl", "q.wgsl", "s.ron"].iter().map(PathBuf::from).collect();
        assert_eq!(closure, expected);
        assert_eq!(ws.users(Path::new("q.wgsl")), [PathBuf::from("main.ron")]);
        assert!(ws.is_part(Path::new("part.ron")) && !ws.is_part(Path::new("main.ron")));
        assert_eq!(ws.files[Path::new("s.ron")].kind, RootKind::Scene);
    }
}
