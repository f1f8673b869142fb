//! Rename: a texture, pass, template, option (any declared name) across every file that
//! declares or uses it, the strings' insides replaced.

use std::collections::HashMap;

use lsp_types::{PrepareRenameResponse, RenameParams, TextDocumentPositionParams, TextEdit, WorkspaceEdit};

use super::lookup::{around, location, place, same_name, symbol_at};
use super::server::Server;
use super::symbols::SymKind;

const INVALID: i32 = lsp_server::ErrorCode::InvalidParams as i32;

/// The range of the name under the cursor, where it can be renamed.
pub fn prepare(s: &mut Server, p: TextDocumentPositionParams) -> Result<Option<PrepareRenameResponse>, (i32, String)> {
    let (key, text, offset) = place(s, &p)?;
    let Some(sym) = symbol_at(&text, offset).filter(|x| !matches!(x.kind, SymKind::File | SymKind::Entry)) else {
        return Ok(None);
    };
    let (a, b) = sym.inner();
    let file = super::lookup::Indexed { key, text, symbols: Vec::new() };
    Ok(location(s, &file, a, b).map(|l| PrepareRenameResponse::Range(l.range)))
}

/// The edits that rename the name under the cursor everywhere.
pub fn rename(s: &mut Server, p: RenameParams) -> Result<Option<WorkspaceEdit>, (i32, String)> {
    let (key, text, offset) = place(s, &p.text_document_position)?;
    let new = p.new_name;
    if new.is_empty() || new.contains(['"', '\\', '$', '\n']) {
        return Err((INVALID, format!("`{new}` cannot be a name")));
    }
    let Some(sym) = symbol_at(&text, offset) else { return Err((INVALID, "no name here".to_owned())) };
    if matches!(sym.kind, SymKind::File | SymKind::Entry) {
        return Err((INVALID, format!("a {} is not renamed here", sym.kind.word())));
    }
    let files = around(s, &key);
    let mut changes: HashMap<lsp_types::Url, Vec<TextEdit>> = HashMap::new();
    for (f, o) in same_name(s, &files, &key, &sym) {
        let (a, b) = o.inner();
        if let Some(l) = location(s, f, a, b) {
            changes.entry(l.uri).or_default().push(TextEdit { range: l.range, new_text: new.clone() });
        }
    }
    Ok(Some(WorkspaceEdit { changes: Some(changes), ..Default::default() }))
}
