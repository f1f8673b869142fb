//! Hover: what tidegraph knows of the name under the cursor. A texture and a pass are
//! described from the last compile of a graph that reads the file (sizes at the server's
//! output size, who writes and reads, lifetime, memory slot, place in the order, culling);
//! every declared name shows its declaration; a file names itself.

use lsp_types::{Hover, HoverContents, HoverParams, MarkupContent, MarkupKind};

use super::describe::{pass, texture};
use super::lookup::{around, location, place, same_name};
use super::server::Server;
use super::symbols::{index, SymKind};

/// The declaration text shown is cut after this many lines.
const MAX_LINES: usize = 12;

/// The hover of the position.
pub fn hover(s: &mut Server, p: HoverParams) -> Result<Option<Hover>, (i32, String)> {
    let (key, text, offset) = place(s, &p.text_document_position_params)?;
    let symbols = index(&text);
    let Some(sym) = super::symbols::at(&symbols, offset) else {
        return Ok(super::binding::hover(s, &key, &text, offset).map(|m| markdown(m, None)));
    };
    let mut parts = vec![format!("**{}** `{}`", sym.kind.word(), sym.name)];
    let compiled = s.shared.store.lock().unwrap_or_else(|e| e.into_inner()).compiled_for(&key);
    if let Some(c) = compiled.as_deref() {
        let described = match sym.kind {
            SymKind::Texture => texture(c, &sym.name, s.size),
            SymKind::Pass => pass(c, &sym.name),
            _ => None,
        };
        parts.extend(described);
    }
    if sym.kind == SymKind::File {
        let target = super::lookup::named_file(s, &key, &sym.name);
        parts.push(format!("`{}`", target.display()));
    } else {
        let files = around(s, &key);
        let decl = same_name(s, &files, &key, sym).into_iter().find(|(_, d)| d.decl);
        if let Some((f, d)) = decl {
            if let Some(item) = super::describe::item_text(&f.text, d.start) {
                let shown: Vec<&str> = item.lines().take(MAX_LINES).collect();
                parts.push(format!("```ron\n{}\n```\n{}", shown.join("\n"), f.key.display()));
            }
        }
    }
    let file = super::lookup::Indexed { key, text, symbols: Vec::new() };
    let range = location(s, &file, sym.start, sym.end).map(|l| l.range);
    Ok(Some(markdown(parts.join("\n\n"), range)))
}

fn markdown(value: String, range: Option<lsp_types::Range>) -> Hover {
    Hover { contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }), range }
}
