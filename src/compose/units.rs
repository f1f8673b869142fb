//! The files of a composed graph: the root and what it includes, each read once into its
//! tree, with their composition sections (`options`, `includes`, `templates`, `instances`)
//! found in the tree and the include chain kept for messages. An include cycle is a located
//! error with its chain.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use crate::diag::{Code, Diagnostics};
use crate::load::tree::{Kind, Node};
use crate::load::{parse_node, read_diagnostic, read_source, resolve, Unit};
use crate::source::normalize;

/// The top-level fields composition handles itself; the rest is a plain graph.
pub const SECTIONS: [&str; 4] = ["options", "includes", "templates", "instances"];

/// One file of the composition.
#[derive(Debug)]
pub struct FileUnit {
    /// Its text and tree.
    pub unit: Arc<Unit>,
    /// "included from ..." lines, innermost first.
    pub notes: Vec<String>,
    /// What `$prefix` stands for in it.
    pub prefix: String,
    /// Whether only its templates are used.
    pub templates_only: bool,
    /// Whether the prefix goes on its names by itself: it has one, and the file does not
    /// write `$prefix` (a file that does places it where it wants).
    pub auto_prefix: bool,
}

impl FileUnit {
    /// A composition section's value, if the file has it.
    pub fn section(&self, name: &str) -> Option<&Node> {
        self.unit.root()?.field(name).filter(|_| SECTIONS.contains(&name))
    }
}

/// One entry of `includes`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Include", deny_unknown_fields)]
struct IncludeDesc {
    /// The graph file, relative to the including file.
    file: String,
    /// Put on every name the included file declares, and on its references to them, so
    /// that they stay apart from the includer's (a file that writes `"${prefix}x"` itself
    /// is left as it is).
    #[serde(default)]
    prefix: String,
    /// Take only the file's templates (its textures, passes and options stay out).
    #[serde(default)]
    templates_only: bool,
}

/// Reads the root and every file it includes, depth first (errors are collected).
pub fn collect(root: Arc<Unit>, diags: &mut Diagnostics) -> Vec<FileUnit> {
    let mut out = Vec::new();
    let mut stack = vec![normalize(&root.source.path)];
    visit(root, Vec::new(), String::new(), false, &mut stack, &mut out, diags);
    out
}

fn visit(
    unit: Arc<Unit>,
    notes: Vec<String>,
    prefix: String,
    templates_only: bool,
    stack: &mut Vec<PathBuf>,
    out: &mut Vec<FileUnit>,
    diags: &mut Diagnostics,
) {
    let text = &unit.source.text;
    let auto_prefix = !prefix.is_empty() && !text.contains("$prefix") && !text.contains("${prefix}");
    let file = FileUnit { unit: unit.clone(), notes: notes.clone(), prefix, templates_only, auto_prefix };
    let includes = file.section("includes").is_some();
    out.push(file);
    if !includes {
        return;
    }
    let Some(field) = unit.root().and_then(|r| r.field("includes")) else { return };
    let items = match &field.kind {
        Kind::List(items) | Kind::Tuple(None, items) => items,
        _ => {
            diags.push(unit.error_over(Code::WrongType, field.span, "`includes` is a list of `(file: \"...\")`"));
            return;
        }
    };
    for (i, item) in items.iter().enumerate() {
        let desc: IncludeDesc = match parse_node(&unit, item) {
            Ok(d) => d,
            Err(e) => {
                diags.extend(e);
                continue;
            }
        };
        let Some((source, path)) = included(&unit, i, &desc, stack, out, diags) else { continue };
        let here = unit.place(&format!("includes[{i}].file"));
        let mut inner_notes = vec![format!("included from {here}")];
        inner_notes.extend(notes.iter().cloned());
        let inner = Unit::read(source, true);
        if let Err(e) = &inner.read {
            diags.push(read_diagnostic(&inner, e, "Graph"));
        }
        stack.push(path);
        visit(inner, inner_notes, desc.prefix, templates_only || desc.templates_only, stack, out, diags);
        stack.pop();
    }
}

/// The text of include `i`, unless it is a cycle, already read with this prefix, or cannot
/// be read.
fn included(
    unit: &Unit,
    i: usize,
    desc: &IncludeDesc,
    stack: &[PathBuf],
    out: &[FileUnit],
    diags: &mut Diagnostics,
) -> Option<(crate::diag::Source, PathBuf)> {
    let path = normalize(&resolve(&unit.source.path, &desc.file));
    let at = format!("includes[{i}].file");
    if let Some(first) = stack.iter().position(|p| *p == path) {
        let chain: Vec<String> = stack[first..].iter().chain([&path]).map(|p| p.display().to_string()).collect();
        let message = format!("`{}` includes itself", path.display());
        diags.push(
            unit.error(Code::IncludeCycle, &at, message)
                .with_note(format!("the include chain: {}", chain.join(" -> "))),
        );
        return None;
    }
    if out.iter().any(|u| normalize(&u.unit.source.path) == path && u.prefix == desc.prefix) {
        return None;
    }
    match read_source(&path, "Graph") {
        Ok(s) => Some((s, path)),
        Err(_) => {
            let message = format!("included file `{}` cannot be read", path.display());
            diags.push(unit.error(Code::MissingFile, &at, message));
            None
        }
    }
}

/// A path written in `from` (relative to it) as the root graph would write it, so that the
/// checks and the renderer, which resolve against the root, find the same file.
pub fn rebase(from: &Path, root: &Path, written: &str) -> String {
    if from == root || Path::new(written).is_absolute() {
        return written.to_owned();
    }
    use std::path::Component;
    let target = resolve(from, written);
    let base = normalize(root.parent().unwrap_or(Path::new("")));
    fn parts(p: &Path) -> Vec<Component<'_>> {
        p.components().filter(|c| !matches!(c, Component::CurDir)).collect()
    }
    let (t, b) = (parts(&target), parts(&base));
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if b[common..].iter().any(|c| matches!(c, Component::ParentDir)) {
        return std::path::absolute(&target).unwrap_or(target).display().to_string();
    }
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out.display().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rebases_relative_to_the_root() {
        let root = Path::new("graphs/ponds.ron");
        assert_eq!(rebase(Path::new("graphs/lake.ron"), root, "../shaders/lit.wgsl"), "../shaders/lit.wgsl");
        assert_eq!(rebase(Path::new("graphs/lib/x.ron"), root, "../../shaders/a.wgsl"), "../shaders/a.wgsl");
        assert_eq!(rebase(Path::new("other/x.ron"), Path::new("g.ron"), "a.wgsl"), "other/a.wgsl");
    }
}
