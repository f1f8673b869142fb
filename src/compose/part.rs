//! Parsing one part of a file alone (a section cut out, or a template's body after
//! substitution) with every message placed in the file as the user wrote it.

use std::ops::Range;

use serde::de::DeserializeOwned;

use super::skim;
use super::subst::Substituted;
use crate::diag::{Diagnostic, Diagnostics, Source};
use crate::load::{parse_str, Unit};

/// `unit`'s text with everything outside `keep` blanked and the ranges of `drop` blanked too:
/// offsets stay those of the file.
pub fn cut(unit: &Unit, keep: Range<usize>, drop: &[Range<usize>]) -> String {
    let mut bytes = unit.source.text.as_bytes().to_vec();
    skim::blank(&mut bytes, 0..keep.start);
    let len = bytes.len();
    skim::blank(&mut bytes, keep.end..len);
    for r in drop {
        skim::blank(&mut bytes, r.clone());
    }
    // Only ASCII bytes were replaced, by spaces: still UTF-8.
    String::from_utf8(bytes).unwrap_or_default()
}

/// Parses text derived from `unit` (cut and then substituted through `subst`), placing parse
/// errors at their offsets in the unit's own text.
pub fn parse<T: DeserializeOwned>(
    unit: &Unit,
    text: String,
    subst: Option<&Substituted>,
    what: &str,
) -> Result<T, Diagnostics> {
    let source = Source::new(unit.source.path.clone(), text);
    match parse_str::<T>(source.clone(), what) {
        Ok(p) => Ok(p.value),
        Err(d) => Err(Diagnostics(d.0.into_iter().map(|d| place(unit, &source, subst, d)).collect())),
    }
}

/// A diagnostic located in derived text, moved to the same place in the unit's text.
fn place(unit: &Unit, derived: &Source, subst: Option<&Substituted>, mut d: Diagnostic) -> Diagnostic {
    // File-level messages (empty file, unreadable) have no place to move.
    if d.location.line == 0 || d.source_line.is_none() {
        return d;
    }
    let Some(offset) = offset_of(derived, d.location.line, d.location.col) else { return d };
    let original = subst.map_or(offset, |s| s.original(offset));
    let len = if subst.is_some_and(|s| s.original(offset + d.location.len) != original + d.location.len) {
        1
    } else {
        d.location.len
    };
    let loc = unit.source.locate(original, len.max(1));
    d.location = crate::diag::Location { len: len.max(1), ..loc };
    d.source_line = unit.source.line(loc.line).map(str::to_owned);
    d
}

/// The byte offset of a 1-based line and character column.
fn offset_of(source: &Source, line: usize, col: usize) -> Option<usize> {
    let mut start = 0;
    for _ in 1..line {
        start += source.text[start..].find('\n')? + 1;
    }
    let rest = &source.text[start..];
    Some(start + rest.char_indices().nth(col.saturating_sub(1)).map_or(rest.len(), |(i, _)| i))
}

/// A located error at a byte range of the unit's text.
pub fn error_at(unit: &Unit, code: crate::diag::Code, at: Range<usize>, message: impl Into<String>) -> Diagnostic {
    let loc = unit.source.locate(at.start, at.end.saturating_sub(at.start).max(1));
    Diagnostic::at(code, &unit.source, loc, message)
}

/// The text of a range.
pub fn text(unit: &Unit, r: &Range<usize>) -> String {
    unit.source.text.get(r.clone()).unwrap_or("").to_owned()
}
