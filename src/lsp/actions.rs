//! Code actions: the fixes a diagnostic spells out. A "did you mean `x`?" replaces the
//! underlined name with `x`; an "expected one of: a, b" offers each.

use std::collections::HashMap;

use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, CodeActionParams, CodeActionResponse, TextEdit, WorkspaceEdit,
};

use super::encoding::LineIndex;
use super::server::Server;

/// At most this many "expected one of" choices are offered.
const MAX_CHOICES: usize = 8;

/// The quick fixes for the diagnostics the client sends.
pub fn code_actions(s: &mut Server, p: CodeActionParams) -> Result<Option<CodeActionResponse>, (i32, String)> {
    let key = s.key_of(&p.text_document.uri).ok_or_else(|| super::lookup::unreadable(std::path::Path::new("?")))?;
    let text = s.text(&key).ok_or_else(|| super::lookup::unreadable(&key))?;
    let index = LineIndex::new(&text, s.shared.encoding);
    let mut out = Vec::new();
    for d in p.context.diagnostics.iter().filter(|d| d.source.as_deref() == Some("tidegraph")) {
        let help = d.data.as_ref().and_then(|v| v.get("help")).and_then(|h| h.as_str()).unwrap_or_default();
        let (a, b) = (index.offset(d.range.start), index.offset(d.range.end));
        let written = text.get(a.min(b)..b.max(a)).unwrap_or_default();
        for choice in fixes(help) {
            let quoted = written.len() >= 2 && written.starts_with('"') && written.ends_with('"');
            let new_text = if quoted { format!("\"{choice}\"") } else { choice.to_owned() };
            let edit = TextEdit { range: d.range, new_text };
            let changes = HashMap::from([(p.text_document.uri.clone(), vec![edit])]);
            out.push(CodeActionOrCommand::CodeAction(CodeAction {
                title: format!("Change to `{choice}`"),
                kind: Some(CodeActionKind::QUICKFIX),
                diagnostics: Some(vec![d.clone()]),
                edit: Some(WorkspaceEdit { changes: Some(changes), ..Default::default() }),
                is_preferred: Some(help.starts_with("did you mean")),
                ..Default::default()
            }));
        }
    }
    Ok(Some(out))
}

/// The names a help line offers.
pub fn fixes(help: &str) -> Vec<&str> {
    if let Some(rest) = help.strip_prefix("did you mean `") {
        return rest.split('`').next().into_iter().filter(|n| !n.is_empty()).collect();
    }
    match help.strip_prefix("expected one of: ") {
        Some(rest) => {
            rest.split(", ").map(|n| n.trim_matches('`')).filter(|n| !n.is_empty()).take(MAX_CHOICES).collect()
        }
        None => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn help_lines_give_their_names() {
        assert_eq!(super::fixes("did you mean `frame`?"), ["frame"]);
        assert_eq!(super::fixes("expected one of: plane, scale"), ["plane", "scale"]);
        assert!(super::fixes("clear it here").is_empty());
    }
}
