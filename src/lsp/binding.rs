//! Hover on a `binding: n`: the WGSL declaration it meets, in the shader of the pass's
//! pipeline (group 0 for a pass's `inputs`, group 1 for a pipeline's `material`).

use std::path::Path;

use crate::load::reader::read;
use crate::load::tree::{Kind, Node};

use super::lookup::{around, declaration_for, named_file};
use super::server::Server;
use super::symbols::SymKind;

/// What the binding number at `offset` meets, as markdown.
pub fn hover(s: &Server, key: &Path, text: &str, offset: usize) -> Option<String> {
    let root = read(text, true).ok()?.root;
    let mut found = None;
    find(&root, offset, None, None, &mut found);
    let (binding, owner) = found?;
    let group = if owner.field("shader").is_some() { 1 } else { 0 };
    let (shader_from, shader) = match owner.field("shader").and_then(Node::as_str) {
        Some(sh) => (key.to_path_buf(), sh.to_owned()),
        None => pipeline_shader(s, key, owner.field("pipeline")?.as_str()?)?,
    };
    let shader_key = named_file(s, &shader_from, &shader);
    let wgsl = s.text(&shader_key)?;
    let (line, decl) = declaration(&wgsl, group, binding)?;
    Some(format!(
        "**binding** {binding} of group {group} meets\n```wgsl\n{decl}\n```\n{}:{}",
        shader_key.display(),
        line + 1
    ))
}

/// The shader of a pipeline declared in the files around `key`, and the file it is named in.
fn pipeline_shader(s: &Server, key: &Path, pipeline: &str) -> Option<(std::path::PathBuf, String)> {
    let files = around(s, key);
    let (decl_key, start) = declaration_for(s, &files, key, SymKind::Pipeline, pipeline)?;
    let f = files.iter().find(|f| f.key == decl_key)?;
    let d = f.symbols.iter().find(|d| d.start == start)?;
    let item = super::describe::item_text(&f.text, d.start)?;
    let node = read(item, true).ok()?.root;
    let node = match &node.kind {
        Kind::Tuple(_, inner) if inner.len() == 1 => inner[0].clone(),
        _ => node,
    };
    Some((f.key.clone(), node.field("shader")?.as_str()?.to_owned()))
}

/// The binding number at `offset`, and the innermost item above it that names a pipeline
/// or a shader.
fn find<'a>(
    node: &'a Node,
    offset: usize,
    field: Option<&str>,
    owner: Option<&'a Node>,
    out: &mut Option<(u32, &'a Node)>,
) {
    if !(node.span.start as usize..=node.span.end as usize).contains(&offset) {
        return;
    }
    match &node.kind {
        Kind::Number(n) if field == Some("binding") => {
            if let (Ok(b), Some(o)) = (n.parse(), owner) {
                *out = Some((b, o));
            }
        }
        Kind::Struct(_, fields) => {
            let owns = node.field("pipeline").is_some() || node.field("shader").is_some();
            let owner = if owns { Some(node) } else { owner };
            fields.iter().for_each(|f| find(&f.value, offset, Some(&f.name), owner, out));
        }
        Kind::Tuple(_, items) | Kind::List(items) => items.iter().for_each(|n| find(n, offset, field, owner, out)),
        _ => {}
    }
}

/// The 0-based line and text of WGSL's `@group(g) @binding(b)` declaration (up to its `;`).
pub fn declaration(wgsl: &str, group: u32, binding: u32) -> Option<(usize, String)> {
    let squash = |l: &str| l.split_whitespace().collect::<String>();
    let (g, b) = (format!("@group({group})"), format!("@binding({binding})"));
    let lines: Vec<&str> = wgsl.lines().collect();
    let at = lines.iter().position(|l| {
        let l = squash(l);
        l.contains(&g) && l.contains(&b)
    })?;
    let mut decl = Vec::new();
    for l in &lines[at..lines.len().min(at + 4)] {
        decl.push(l.trim());
        if l.contains(';') {
            break;
        }
    }
    Some((at, decl.join(" ")))
}
