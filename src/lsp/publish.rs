//! tidegraph's diagnostics as the protocol's: the range converted to the negotiated unit,
//! the code, the "did you mean" and the notes kept in the message (and the help in `data`,
//! for code actions), and the places notes name as related information.

use std::path::Path;

use lsp_types::{DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Url};

use super::encoding::{location_range, Encoding};
use super::overlay::{Buffers, Paths};
use crate::diag::Diagnostic;

/// The text of a file: its buffer where open, else what is on disk.
pub fn text_of(paths: &Paths, buffers: &Buffers, key: &Path) -> Option<String> {
    match buffers.get(key) {
        Some(t) => Some(t.to_string()),
        None => std::fs::read_to_string(paths.absolute(key)).ok(),
    }
}

/// The URI of a key.
pub fn uri_of(paths: &Paths, key: &Path) -> Option<Url> {
    Url::from_file_path(paths.absolute(key)).ok()
}

/// One diagnostic in the protocol's terms.
pub fn convert(d: &Diagnostic, paths: &Paths, buffers: &Buffers, encoding: Encoding) -> lsp_types::Diagnostic {
    let line = d.source_line.clone().or_else(|| line_of(paths, buffers, &d.file, d.location.line)).unwrap_or_default();
    let mut message = d.message.clone();
    if let Some(help) = &d.help {
        message.push('\n');
        message.push_str(help);
    }
    for n in &d.notes {
        message.push_str("\nnote: ");
        message.push_str(n);
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .notes
        .iter()
        .flat_map(|n| places(n).into_iter().map(move |p| (n, p)))
        .filter_map(|(note, (file, line, col))| {
            let key = Path::new(file);
            let text = line_of(paths, buffers, key, line)?;
            let loc = crate::diag::Location { line, col, len: 1 };
            let uri = uri_of(paths, key)?;
            Some(DiagnosticRelatedInformation {
                location: Location { uri, range: location_range(&loc, &text, encoding) },
                message: note.clone(),
            })
        })
        .collect();
    lsp_types::Diagnostic {
        range: location_range(&d.location, &line, encoding),
        severity: Some(if d.is_warning() { DiagnosticSeverity::WARNING } else { DiagnosticSeverity::ERROR }),
        code: Some(NumberOrString::String(d.code.id().to_owned())),
        source: Some("tidegraph".to_owned()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        data: d.help.as_ref().map(|h| serde_json::json!({ "help": h })),
        ..Default::default()
    }
}

fn line_of(paths: &Paths, buffers: &Buffers, key: &Path, line: usize) -> Option<String> {
    let text = text_of(paths, buffers, key)?;
    text.lines().nth(line.checked_sub(1)?).map(|l| l.trim_end_matches('\r').to_owned())
}

/// The `file:line:col` places a note names (`first declared at graphs/a.ron:3:5`).
pub fn places(note: &str) -> Vec<(&str, usize, usize)> {
    note.split(|c: char| c.is_whitespace() || c == ';' || c == ',' || c == '(' || c == ')')
        .filter_map(|word| {
            let word = word.trim_end_matches(['.', ':']);
            let mut parts = word.rsplitn(3, ':');
            let col = parts.next()?.parse().ok()?;
            let line = parts.next()?.parse().ok()?;
            let file = parts.next()?;
            (file.ends_with(".ron") || file.ends_with(".wgsl")).then_some((file, line, col))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_name_their_places() {
        let note = "first declared at graphs/a.ron:3:5; in instance `x` (graphs/b.wgsl:10:2).";
        assert_eq!(places(note), [("graphs/a.ron", 3, 5), ("graphs/b.wgsl", 10, 2)]);
        assert!(places("in the configuration a=1, b=2").is_empty());
    }
}
