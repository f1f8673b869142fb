//! Finding a name across files: the file asked about, the files it includes, and the graphs
//! that include it (with theirs), each read from its buffer or the disk and indexed.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use lsp_types::{Location, Position, TextDocumentPositionParams};

use super::encoding::LineIndex;
use super::server::Server;
use super::symbols::{at, index, SymKind, Symbol};

/// One indexed file.
pub struct Indexed {
    /// Its key.
    pub key: PathBuf,
    /// Its text.
    pub text: Arc<str>,
    /// Its names.
    pub symbols: Vec<Symbol>,
}

/// The error of a request about a file the server cannot read.
pub fn unreadable(key: &Path) -> (i32, String) {
    (lsp_server::ErrorCode::InvalidParams as i32, format!("`{}` is neither open nor readable", key.display()))
}

/// The key, text and byte offset a position names.
pub fn place(server: &Server, p: &TextDocumentPositionParams) -> Result<(PathBuf, Arc<str>, usize), (i32, String)> {
    let key = server
        .key_of(&p.text_document.uri)
        .ok_or_else(|| (lsp_server::ErrorCode::InvalidParams as i32, "not a file: URI".to_owned()))?;
    let text = server.text(&key).ok_or_else(|| unreadable(&key))?;
    let offset = LineIndex::new(&text, server.shared.encoding).offset(p.position);
    Ok((key, text, offset))
}

/// The files a name in `key` may be declared or used in.
pub fn around(server: &Server, key: &Path) -> Vec<Indexed> {
    let mut keys = server.workspace.closure(key);
    for user in server.workspace.users(key) {
        keys.extend(server.workspace.closure(&user));
    }
    keys.insert(key.to_path_buf());
    keys.into_iter()
        .filter(|k| k.extension().is_some_and(|e| e == "ron"))
        .filter_map(|k| {
            let text = server.text(&k)?;
            let symbols = index(&text);
            Some(Indexed { key: k, text, symbols })
        })
        .collect()
}

/// The symbol at an offset of a file's text.
pub fn symbol_at(text: &str, offset: usize) -> Option<Symbol> {
    at(&index(text), offset).cloned()
}

/// Every declaration and use of `name` as `kind` across `files`, declarations first.
pub fn occurrences<'a>(files: &'a [Indexed], kind: SymKind, name: &str) -> Vec<(&'a Indexed, &'a Symbol)> {
    let mut out: Vec<(&Indexed, &Symbol)> = files
        .iter()
        .flat_map(|f| f.symbols.iter().map(move |s| (f, s)))
        .filter(|(_, s)| s.name == name && (kind.meets(s.kind) || s.kind.meets(kind)))
        .collect();
    out.sort_by_key(|(_, s)| !s.decl);
    out
}

/// Where a use of `name` in `from` is declared: in `from` itself, else in the first file
/// of what it includes that declares it (the file's key and the declaration's start).
pub fn declaration_for(
    server: &Server,
    files: &[Indexed],
    from: &Path,
    kind: SymKind,
    name: &str,
) -> Option<(PathBuf, usize)> {
    let scope = server.workspace.closure(from);
    let decls = occurrences(files, kind, name).into_iter().filter(|(f, d)| d.decl && scope.contains(&f.key));
    let mut decls: Vec<(&Indexed, &Symbol)> = decls.collect();
    decls.sort_by_key(|(f, _)| f.key != from);
    decls.first().map(|(f, d)| (f.key.clone(), d.start))
}

/// The declaration and uses of the name `sym` of `key` stands for: in each file, the
/// occurrences whose declaration is the same one (a pipeline `lit` of one graph is not
/// another graph's). A name declared nowhere: its occurrences in `key` alone.
pub fn same_name<'a>(
    server: &Server,
    files: &'a [Indexed],
    key: &Path,
    sym: &Symbol,
) -> Vec<(&'a Indexed, &'a Symbol)> {
    let target = match sym.decl {
        true => Some((key.to_path_buf(), sym.start)),
        false => declaration_for(server, files, key, sym.kind, &sym.name),
    };
    let all = occurrences(files, sym.kind, &sym.name);
    let Some(target) = target else {
        return all.into_iter().filter(|(f, _)| f.key == key).collect();
    };
    let mut resolved: std::collections::BTreeMap<&Path, Option<(PathBuf, usize)>> = Default::default();
    all.into_iter()
        .filter(|(f, o)| match o.decl {
            true => (f.key.clone(), o.start) == target,
            false => {
                let r = resolved
                    .entry(&f.key)
                    .or_insert_with(|| declaration_for(server, files, &f.key, sym.kind, &sym.name));
                r.as_ref() == Some(&target)
            }
        })
        .collect()
}

/// The location of a byte range of an indexed file.
pub fn location(server: &Server, file: &Indexed, start: usize, end: usize) -> Option<Location> {
    let uri = super::publish::uri_of(&server.shared.paths, &file.key)?;
    let index = LineIndex::new(&file.text, server.shared.encoding);
    Some(Location { uri, range: lsp_types::Range::new(index.position(start), index.position(end)) })
}

/// The start of a file, at a line.
pub fn file_location(server: &Server, key: &Path, line: u32) -> Option<Location> {
    let uri = super::publish::uri_of(&server.shared.paths, key)?;
    let pos = Position::new(line, 0);
    Some(Location { uri, range: lsp_types::Range::new(pos, pos) })
}

/// The key of a file a RON file names (relative to it).
pub fn named_file(server: &Server, from: &Path, name: &str) -> PathBuf {
    let paths = &server.shared.paths;
    paths.key(&paths.absolute(&crate::load::resolve(from, name)))
}
