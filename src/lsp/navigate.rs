//! Go to definition and find references: every name by its kind across the file, what it
//! includes and what includes it; a file a graph names at its start; an entry point at its
//! `fn` in the pipeline's shader.

use std::path::Path;

use lsp_types::{GotoDefinitionParams, GotoDefinitionResponse, Location, ReferenceParams};

use super::lookup::{
    around, declaration_for, file_location, location, named_file, occurrences, place, same_name, Indexed,
};
use super::server::Server;
use super::symbols::{index, SymKind, Symbol};

/// Where the name under the cursor is declared.
pub fn definition(s: &mut Server, p: GotoDefinitionParams) -> Result<Option<GotoDefinitionResponse>, (i32, String)> {
    let (key, text, offset) = place(s, &p.text_document_position_params)?;
    let symbols = index(&text);
    let Some(sym) = super::symbols::at(&symbols, offset) else { return Ok(None) };
    let found: Vec<Location> = match sym.kind {
        SymKind::File => file_location(s, &named_file(s, &key, &sym.name), 0).into_iter().collect(),
        SymKind::Entry => entry_point(s, &key, &symbols, sym).into_iter().collect(),
        kind => {
            let files = around(s, &key);
            let decl = declaration_for(s, &files, &key, kind, &sym.name);
            let decls = occurrences(&files, kind, &sym.name)
                .into_iter()
                .filter(|(f, d)| d.decl && decl == Some((f.key.clone(), d.start)));
            decls.filter_map(|(f, d)| location(s, f, d.start, d.end)).collect()
        }
    };
    Ok((!found.is_empty()).then_some(GotoDefinitionResponse::Array(found)))
}

/// Every use of the name under the cursor (and its declaration, where asked).
pub fn references(s: &mut Server, p: ReferenceParams) -> Result<Option<Vec<Location>>, (i32, String)> {
    let (key, text, offset) = place(s, &p.text_document_position)?;
    let Some(sym) = super::lookup::symbol_at(&text, offset) else { return Ok(None) };
    if matches!(sym.kind, SymKind::File | SymKind::Entry) {
        return Ok(None);
    }
    let files: Vec<Indexed> = around(s, &key);
    let with_decl = p.context.include_declaration;
    let found: Vec<Location> = same_name(s, &files, &key, &sym)
        .into_iter()
        .filter(|(_, o)| with_decl || !o.decl)
        .filter_map(|(f, o)| location(s, f, o.start, o.end))
        .collect();
    Ok(Some(found))
}

/// The `fn` of an entry point in the shader of the pipeline it is written in (the nearest
/// `shader` before it, else after it).
fn entry_point(s: &Server, key: &Path, symbols: &[Symbol], entry: &Symbol) -> Option<Location> {
    let shaders = symbols.iter().filter(|x| x.field == "shader");
    let shader = shaders.clone().rfind(|x| x.start < entry.start).or_else(|| shaders.clone().next())?;
    let shader_key = named_file(s, key, &shader.name);
    let wgsl = s.text(&shader_key)?;
    let line = fn_line(&wgsl, &entry.name)?;
    file_location(s, &shader_key, line)
}

/// The 0-based line where WGSL text declares `fn name`.
pub fn fn_line(wgsl: &str, name: &str) -> Option<u32> {
    wgsl.lines()
        .position(|l| {
            let Some(rest) = l.trim_start().split("fn ").nth(1) else { return false };
            rest.trim_start().strip_prefix(name).is_some_and(|r| r.trim_start().starts_with('('))
        })
        .map(|l| l as u32)
}
