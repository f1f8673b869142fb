//! The files of a composed graph: the root and what it includes, read once each, with their
//! composition sections (`options`, `includes`, `templates`, `instances`) found and the
//! include chain kept for messages. An include cycle is a located error with its chain.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use super::part;
use super::skim::{self, Field};
use crate::diag::{Code, Diagnostics};
use crate::load::{normalize, read_source, resolve, Unit};

/// The top-level fields composition handles itself; the rest is a plain graph.
pub const SECTIONS: [&str; 4] = ["options", "includes", "templates", "instances"];

/// One file of the composition.
#[derive(Debug)]
pub struct FileUnit {
    /// Its text and spans.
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
    /// Its composition sections, by name.
    pub sections: Vec<Field>,
}

impl FileUnit {
    /// A section's field, if the file has it.
    pub fn section(&self, name: &str) -> Option<&Field> {
        self.sections.iter().find(|f| f.name == name)
    }

    /// The ranges to blank before parsing the rest as a graph: every section with its comma.
    pub fn section_extents(&self) -> Vec<std::ops::Range<usize>> {
        let src = self.unit.source.text.as_bytes();
        self.sections.iter().map(|f| skim::field_extent(src, f)).collect()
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

/// Reads the root and every file it includes, depth first; `Err` only when the root itself
/// cannot be read as text (other errors are collected).
pub fn collect(root: Arc<Unit>, diags: &mut Diagnostics) -> Vec<FileUnit> {
    let mut out = Vec::new();
    let mut stack = vec![normalize(&root.source.path)];
    visit(root, Vec::new(), String::new(), false, &mut stack, &mut out, diags);
    out
}

fn sections_of(unit: &Unit) -> Vec<Field> {
    let src = unit.source.text.as_bytes();
    skim::top_open(src)
        .map(|open| {
            skim::struct_fields(src, open).into_iter().filter(|f| SECTIONS.contains(&f.name.as_str())).collect()
        })
        .unwrap_or_default()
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
    let sections = sections_of(&unit);
    let text = &unit.source.text;
    let auto_prefix = !prefix.is_empty() && !text.contains("$prefix") && !text.contains("${prefix}");
    let file = FileUnit { unit: unit.clone(), notes: notes.clone(), prefix, templates_only, auto_prefix, sections };
    let includes = file.section("includes").cloned();
    out.push(file);
    let Some(field) = includes else { return };
    let src = unit.source.text.as_bytes();
    let Some(open) = skim::group_open(src, &field.value) else {
        diags.push(part::error_at(
            &unit,
            Code::WrongType,
            field.value.clone(),
            "`includes` is a list of `(file: \"...\")`",
        ));
        return;
    };
    for (i, item) in skim::list_items(src, open).into_iter().enumerate() {
        let text = part::cut(&unit, item.clone(), &[]);
        let desc: IncludeDesc = match part::parse(&unit, text, None, "Include") {
            Ok(d) => d,
            Err(e) => {
                diags.extend(e);
                continue;
            }
        };
        let path = normalize(&resolve(&unit.source.path, &desc.file));
        let here = unit.place(&format!("includes[{i}].file"));
        if let Some(at) = stack.iter().position(|p| *p == path) {
            let chain: Vec<String> = stack[at..].iter().chain([&path]).map(|p| p.display().to_string()).collect();
            diags.push(
                unit.error(
                    Code::IncludeCycle,
                    &format!("includes[{i}].file"),
                    format!("`{}` includes itself", path.display()),
                )
                .with_note(format!("the include chain: {}", chain.join(" -> "))),
            );
            continue;
        }
        if out.iter().any(|u| normalize(&u.unit.source.path) == path && u.prefix == desc.prefix) {
            continue;
        }
        let source = match read_source(&path, "Graph") {
            Ok(s) => s,
            Err(_) => {
                diags.push(unit.error(
                    Code::MissingFile,
                    &format!("includes[{i}].file"),
                    format!("included file `{}` cannot be read", path.display()),
                ));
                continue;
            }
        };
        let mut inner_notes = vec![format!("included from {here}")];
        inner_notes.extend(notes.iter().cloned());
        stack.push(path);
        visit(super::unit(source), inner_notes, desc.prefix, templates_only || desc.templates_only, stack, out, diags);
        stack.pop();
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
