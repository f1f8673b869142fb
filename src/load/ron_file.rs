//! RON text to description types, with every parser error located and coded.

use std::path::Path;
use std::sync::OnceLock;

use serde::de::DeserializeOwned;

use super::SpanMap;
use crate::diag::{Code, Diagnostic, Diagnostics, Location, Source};
use crate::names::did_you_mean;

/// Nesting deeper than this is refused (and never overflows the stack).
const RECURSION_LIMIT: usize = 64;

/// A parsed file: the value, its text, and where each value stands in the text.
#[derive(Clone, Debug)]
pub struct Parsed<T> {
    /// The description.
    pub value: T,
    /// The text, for messages.
    pub source: Source,
    /// Map keys given twice, by path (`passes[3].params.tint`): errors serde cannot see.
    pub duplicate_keys: Vec<String>,
    /// Where each value stands: scanned when the first message needs a place.
    spans: OnceLock<SpanMap>,
    /// For a composed graph (includes, templates, options): where each item was written.
    pub origins: Option<std::sync::Arc<super::Origins>>,
}

/// Reads and parses a RON file. `what` names the expected top-level value in messages.
pub fn parse_file<T: DeserializeOwned>(path: &Path, what: &str) -> Result<Parsed<T>, Diagnostics> {
    parse_str(read_source(path, what)?, what)
}

/// Reads a text file into a [`Source`], with located errors for missing, directory and
/// non-UTF-8 files.
pub fn read_source(path: &Path, what: &str) -> Result<Source, Diagnostics> {
    let bytes = match crate::source::read(path) {
        Ok(b) => b,
        Err(e) => {
            let msg = if crate::source::is_dir(path) {
                format!("`{}` is a directory, expected a {what} file", path.display())
            } else {
                format!("cannot read {what} file `{}`: {e}", path.display())
            };
            return Err(Diagnostics(vec![Diagnostic::file(Code::MissingFile, path, msg)]));
        }
    };
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let offset = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let source = Source::new(path, text);
            let loc = source.locate(offset, 1);
            return Err(Diagnostics(vec![Diagnostic::at(
                Code::BadFile,
                &source,
                loc,
                format!("the file is not UTF-8 text (bad byte at offset {offset}); expected a {what}"),
            )]));
        }
    };
    Ok(Source::new(path, text))
}

/// Parses RON text already read.
pub fn parse_str<T: DeserializeOwned>(source: Source, what: &str) -> Result<Parsed<T>, Diagnostics> {
    if SpanMap::is_blank(&source.text) {
        let empty = if source.text.trim().is_empty() { "empty" } else { "only comments" };
        return Err(Diagnostics(vec![Diagnostic::file(
            Code::BadFile,
            &source.path,
            format!("the file is {empty}; expected a {what}"),
        )]));
    }
    let options = ron::Options::default()
        .with_default_extension(
            ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES | ron::extensions::Extensions::IMPLICIT_SOME,
        )
        .with_recursion_limit(RECURSION_LIMIT);
    match options.from_str::<T>(&source.text) {
        Ok(value) => Ok(Parsed::new(value, source)),
        Err(err) => Err(Diagnostics(vec![ron_diagnostic(&source, &err, what)])),
    }
}

fn ron_diagnostic(source: &Source, err: &ron::error::SpannedError, what: &str) -> Diagnostic {
    use ron::Error as E;
    let start = err.span.start;
    let end = err.span.end;
    let len = if end.line == start.line && end.col > start.col { end.col - start.col } else { 1 };
    let mut location = Location { line: start.line.max(1), col: start.col.max(1), len };
    // RON sometimes reports the position just before a value: step over the blanks.
    if let Some(text) = source.line(location.line) {
        let skip = text.chars().skip(location.col - 1).take_while(|c| c.is_whitespace()).count();
        if location.col - 1 + skip < text.chars().count() {
            location.col += skip;
        }
    }
    let (code, message, help) = match &err.code {
        E::NoSuchStructField { expected, found, outer } => (
            Code::UnknownField,
            format!("unknown field `{found}`{}", outer_text(outer)),
            Some(suggest(found, expected)),
        ),
        E::MissingStructField { field, outer } => {
            (Code::MissingField, format!("missing field `{field}`{}", outer_text(outer)), None)
        }
        E::DuplicateStructField { field, outer } => {
            (Code::DuplicateField, format!("field `{field}` appears twice{}", outer_text(outer)), None)
        }
        E::NoSuchEnumVariant { expected, found, outer } => (
            Code::UnknownVariant,
            format!("unknown variant `{found}`{}", outer_text(outer)),
            Some(suggest(found, expected)),
        ),
        E::ExceededRecursionLimit => (Code::TooDeep, format!("nesting deeper than {RECURSION_LIMIT} levels"), None),
        E::Eof => (Code::Syntax, format!("unexpected end of file in this {what}"), None),
        E::InvalidValueForType { .. }
        | E::ExpectedDifferentLength { .. }
        | E::Message(_)
        | E::ExpectedBoolean
        | E::ExpectedFloat
        | E::ExpectedInteger
        | E::ExpectedString
        | E::IntegerOutOfBounds
        | E::ExpectedArray
        | E::ExpectedMap
        | E::ExpectedOption
        | E::ExpectedUnit
        | E::ExpectedStructLike
        | E::ExpectedNamedStructLike(_)
        | E::ExpectedDifferentStructName { .. } => (Code::WrongType, lower_first(&err.code.to_string()), None),
        other => (Code::Syntax, lower_first(&other.to_string()), None),
    };
    let mut d = Diagnostic::at(code, source, location, message);
    d.help = help;
    d
}

fn outer_text(outer: &Option<String>) -> String {
    outer.as_ref().map(|o| format!(" in `{o}`")).unwrap_or_default()
}

fn suggest(found: &str, expected: &[&str]) -> String {
    match did_you_mean(found, expected.iter().copied()) {
        Some(best) => format!("did you mean `{best}`?"),
        None => format!("expected one of: {}", expected.join(", ")),
    }
}

fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

impl<T> Parsed<T> {
    /// A value parsed from `source`.
    pub fn new(value: T, source: Source) -> Parsed<T> {
        let spans = OnceLock::new();
        // Repeated keys are reported with their place: the full scan they need is kept.
        let duplicate_keys = if SpanMap::has_duplicate_keys(&source.text) {
            let map = SpanMap::scan(&source.text);
            let keys = map.duplicate_keys.clone();
            let _ = spans.set(map);
            keys
        } else {
            Vec::new()
        };
        Parsed { value, source, duplicate_keys, spans, origins: None }
    }

    /// [`Parsed::new`] with the spans scanned from `scan`, the text with what the scanner
    /// would misread masked at the same offsets.
    pub fn with_scan_text(value: T, source: Source, scan: &str) -> Parsed<T> {
        let map = SpanMap::scan(scan);
        let duplicate_keys = map.duplicate_keys.clone();
        let spans = OnceLock::new();
        let _ = spans.set(map);
        Parsed { value, source, duplicate_keys, spans, origins: None }
    }

    /// The value, and the rest: what locates a path of it in the text, for checks made later
    /// (at an output size) on the value moved elsewhere.
    pub fn into_parts(self) -> (T, Parsed<()>) {
        let Parsed { value, source, duplicate_keys, spans, origins } = self;
        (value, Parsed { value: (), source, duplicate_keys, spans, origins })
    }

    /// Where each value stands in the text.
    pub fn spans(&self) -> &SpanMap {
        self.spans.get_or_init(|| SpanMap::scan(&self.source.text))
    }

    /// A diagnostic at the value stored under `path` (or its nearest recorded ancestor).
    pub fn error(&self, code: Code, path: &str, message: impl Into<String>) -> Diagnostic {
        let message = message.into();
        if let Some(d) = self.origins.as_ref().and_then(|o| o.error(code, path, message.clone())) {
            return d;
        }
        let location = match self.spans().find(path) {
            Some(span) => self.source.locate(span.offset, span.len),
            None => Location { line: 1, col: 1, len: 1 },
        };
        Diagnostic::at(code, &self.source, location, message)
    }
}
