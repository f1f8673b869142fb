//! RON files to description types: each file read once into a tree ([`super::reader`]),
//! the description deserialized from the tree ([`super::de`]), and every error (reading,
//! deserializing, and any later check's) located from the tree, with the codes and words
//! users know.

use std::path::Path;
use std::sync::Arc;

use serde::de::DeserializeOwned;

use super::de::from_node;
use super::de_error::{DeError, What};
use super::lookup;
use super::origin::Unit;
use super::reader::{ReadError, Why, MAX_DEPTH};
use super::tree::Node;
use crate::diag::{Code, Diagnostic, Diagnostics, Location, Source};
use crate::names::did_you_mean;

/// A parsed file: the value, its text, and the tree that says where each value stands.
#[derive(Clone, Debug)]
pub struct Parsed<T> {
    /// The description.
    pub value: T,
    /// The text, for messages.
    pub source: Source,
    /// Map keys given twice, by path (`passes[3].params.tint`): errors serde cannot see.
    pub duplicate_keys: Vec<String>,
    /// The file, and for a composed graph the tree of what composition made (each item
    /// noting the file it was written in).
    unit: Arc<Unit>,
    composed: Option<Arc<Node>>,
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

/// Parses RON text already read (without `$` references: those are graph composition's).
pub fn parse_str<T: DeserializeOwned>(source: Source, what: &str) -> Result<Parsed<T>, Diagnostics> {
    parse_unit(Unit::read(source, false), what)
}

/// Deserializes a file already read.
pub(crate) fn parse_unit<T: DeserializeOwned>(unit: Arc<Unit>, what: &str) -> Result<Parsed<T>, Diagnostics> {
    let read = unit.read.as_ref().map_err(|e| Diagnostics(vec![read_diagnostic(&unit, e, what)]))?;
    let value =
        from_node(&read.root, read.explicit_struct_names).map_err(|e| Diagnostics(vec![de_diagnostic(&unit, &e)]))?;
    let duplicate_keys = if read.duplicate_keys { lookup::duplicate_keys(&read.root) } else { Vec::new() };
    Ok(Parsed { value, source: unit.source.clone(), duplicate_keys, unit, composed: None })
}

/// Deserializes one node of a file (a section, an include, a template's body); the error
/// is one diagnostic.
pub(crate) fn parse_node<T: DeserializeOwned>(unit: &Unit, node: &Node) -> Result<T, Diagnostics> {
    let explicit = unit.read.as_ref().is_ok_and(|r| r.explicit_struct_names);
    from_node(node, explicit).map_err(|e| Diagnostics(vec![de_diagnostic(unit, &e)]))
}

/// Deserializes a node on its own (a template argument checked against its type).
pub(crate) fn parse_value<T: DeserializeOwned>(node: &Node) -> Result<T, DeError> {
    from_node(node, false)
}

/// Deserializes a file's struct as if the fields `skip` were not there (a graph file's
/// composition sections).
pub(crate) fn parse_skipping<T: DeserializeOwned>(
    unit: &Unit,
    node: &Node,
    skip: &'static [&'static str],
) -> Result<T, Diagnostics> {
    let explicit = unit.read.as_ref().is_ok_and(|r| r.explicit_struct_names);
    super::de::from_node_skipping(node, explicit, skip).map_err(|e| Diagnostics(vec![de_diagnostic(unit, &e)]))
}

/// A reading error as a diagnostic.
pub(crate) fn read_diagnostic(unit: &Unit, e: &ReadError, what: &str) -> Diagnostic {
    let (code, message) = match &e.why {
        Why::Blank => {
            let empty = if unit.source.text.trim().is_empty() { "empty" } else { "only comments" };
            return Diagnostic::file(
                Code::BadFile,
                &unit.source.path,
                format!("the file is {empty}; expected a {what}"),
            );
        }
        Why::Eof => (Code::Syntax, format!("unexpected end of file in this {what}")),
        Why::Syntax(m) => (Code::Syntax, m.clone()),
        Why::TooDeep => (Code::TooDeep, format!("nesting deeper than {MAX_DEPTH} levels")),
        Why::Reference(m) => (Code::ExpressionSyntax, m.clone()),
    };
    unit.error_at(code, e.at, e.len, message)
}

/// A deserialization error as a diagnostic, with ron's codes and a "did you mean".
pub(crate) fn de_diagnostic(unit: &Unit, e: &DeError) -> Diagnostic {
    let (code, help) = match &e.what {
        What::UnknownField { found, expected, .. } => (Code::UnknownField, Some(suggest(found, expected))),
        What::MissingField { .. } => (Code::MissingField, None),
        What::DuplicateField { .. } => (Code::DuplicateField, None),
        What::UnknownVariant { found, expected, .. } => (Code::UnknownVariant, Some(suggest(found, expected))),
        What::WrongType(_) => (Code::WrongType, None),
        What::Syntax(_) => (Code::Syntax, None),
    };
    let (start, len) = e.at.unwrap_or((0, 1));
    let mut d = unit.error_at(code, start, len, e.to_string());
    d.help = help;
    d
}

fn suggest(found: &str, expected: &[&str]) -> String {
    match did_you_mean(found, expected.iter().copied()) {
        Some(best) => format!("did you mean `{best}`?"),
        None => format!("expected one of: {}", expected.join(", ")),
    }
}

impl<T> Parsed<T> {
    /// A description read from `unit` as it is, located through the unit's own tree.
    pub(crate) fn from_unit(value: T, unit: Arc<Unit>) -> Parsed<T> {
        let keys = match &unit.read {
            Ok(r) if r.duplicate_keys => lookup::duplicate_keys(&r.root),
            _ => Vec::new(),
        };
        Parsed { value, source: unit.source.clone(), duplicate_keys: keys, unit, composed: None }
    }

    /// A composed graph's description, located through the tree composition made: each of
    /// its items notes the file it was written in.
    pub(crate) fn composed(value: T, root: Arc<Unit>, tree: Node, duplicate_keys: Vec<String>) -> Parsed<T> {
        let source = root.source.clone();
        Parsed { value, source, duplicate_keys, unit: root, composed: Some(Arc::new(tree)) }
    }

    /// The value, and the rest: what locates a path of it in the text, for checks made later
    /// (at an output size) on the value moved elsewhere.
    pub fn into_parts(self) -> (T, Parsed<()>) {
        let Parsed { value, source, duplicate_keys, unit, composed } = self;
        (value, Parsed { value: (), source, duplicate_keys, unit, composed })
    }

    /// A diagnostic at the value stored under `path` (or its nearest ancestor that exists),
    /// in the file that value was written in, with the notes of the item it belongs to.
    pub fn error(&self, code: Code, path: &str, message: impl Into<String>) -> Diagnostic {
        let Some(root) = self.composed.as_deref().or(self.unit.root()) else {
            return Diagnostic::at(code, &self.source, Location { line: 1, col: 1, len: 1 }, message);
        };
        let found = lookup::find(root, path);
        let unit = found.origin.map_or(&self.unit, |o| &o.unit);
        let mut d = match found.key {
            Some(k) => unit.error_over(code, k, message),
            None => unit.error_on(code, found.node, message),
        };
        if let Some(o) = found.origin {
            d.notes.extend(o.notes.iter().cloned());
        }
        d
    }
}
