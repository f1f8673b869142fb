//! Completion: names where a field names something (`texture: "` offers the textures
//! declared around the file), field names where a field goes, and enum values where a
//! field takes one, each with its documentation from `docs/graph-format.md`.

use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionParams, CompletionResponse, Documentation, MarkupContent, MarkupKind,
};

use super::context::{context, Context};
use super::fields;
use super::lookup::{around, place};
use super::server::Server;
use super::symbols::{used_by, SymKind};

/// The completions at the position.
pub fn completion(s: &mut Server, p: CompletionParams) -> Result<Option<CompletionResponse>, (i32, String)> {
    let (key, text, offset) = place(s, &p.text_document_position)?;
    let cx = context(&text, offset);
    let items = if cx.at_field_name() {
        field_names(&cx)
    } else if let Some(field) = cx.field.as_deref() {
        match used_by(field) {
            Some(kind) if !matches!(kind, SymKind::File | SymKind::Entry) => names(s, &key, kind, &cx, &text[..offset]),
            _ => values(&cx, field),
        }
    } else {
        Vec::new()
    };
    Ok(Some(CompletionResponse::Array(items)))
}

fn field_names(cx: &Context) -> Vec<CompletionItem> {
    fields::of(cx.list())
        .into_iter()
        .filter(|f| f.name.starts_with(&cx.prefix))
        .map(|f| CompletionItem {
            label: f.name.clone(),
            kind: Some(CompletionItemKind::FIELD),
            insert_text: Some(format!("{}: ", f.name)),
            documentation: Some(doc(f.markdown())),
            ..Default::default()
        })
        .collect()
}

fn values(cx: &Context, field: &str) -> Vec<CompletionItem> {
    let Some(f) = fields::find(cx.list(), field) else { return Vec::new() };
    f.values()
        .into_iter()
        .filter(|v| v.starts_with(&cx.prefix) && !cx.in_string)
        .map(|v| CompletionItem {
            label: v.to_owned(),
            kind: Some(CompletionItemKind::ENUM_MEMBER),
            detail: Some(format!("{} of {}", f.name, f.list)),
            documentation: Some(doc(f.markdown())),
            ..Default::default()
        })
        .collect()
}

fn names(s: &Server, key: &std::path::Path, kind: SymKind, cx: &Context, before: &str) -> Vec<CompletionItem> {
    let mut files = around(s, key);
    // The text being typed rarely reads whole: what stands before the cursor, closed.
    for f in files.iter_mut().filter(|f| f.key == key && f.symbols.is_empty()) {
        f.symbols = super::symbols::index(&closed(before, cx));
    }
    let mut seen = std::collections::BTreeSet::new();
    let decls = files.iter().flat_map(|f| f.symbols.iter().map(move |d| (f, d)));
    decls
        .filter(|(_, d)| d.decl && kind.meets(d.kind) && d.name.starts_with(&cx.prefix))
        .filter(|(_, d)| seen.insert(d.name.clone()))
        .map(|(f, d)| CompletionItem {
            label: d.name.clone(),
            kind: Some(CompletionItemKind::REFERENCE),
            detail: Some(format!("{} in {}", d.kind.word(), f.key.display())),
            insert_text: Some(if cx.in_string { d.name.clone() } else { format!("\"{}\"", d.name) }),
            ..Default::default()
        })
        .collect()
}

/// The text before the cursor made whole: the word being typed dropped, the string and
/// the value being written closed, then every open bracket.
pub fn closed(before: &str, cx: &Context) -> String {
    let mut t = before.to_owned();
    if cx.in_string {
        t.push('"');
    } else {
        t.truncate(t.len() - cx.prefix.len().min(t.len()));
        if cx.field.is_some() {
            t.push_str("()");
        }
    }
    for (bracket, _) in cx.open.iter().rev() {
        t.push(match bracket {
            '(' => ')',
            '[' => ']',
            _ => '}',
        });
    }
    t
}

fn doc(value: String) -> Documentation {
    Documentation::MarkupContent(MarkupContent { kind: MarkupKind::Markdown, value })
}
