//! Where each item of a composed graph was written: the file, the path of the item in that
//! file, and notes (the include chain, the template instance), so that a check of the
//! composed graph points at the user's own text.

use std::sync::{Arc, OnceLock};

use rustc_hash::FxHashMap;

use super::SpanMap;
use crate::diag::{Code, Diagnostic, Location, Source};

/// One file's text with its spans, scanned on first use.
#[derive(Debug)]
pub struct Unit {
    /// The text as written.
    pub source: Source,
    /// The text the spans are scanned from: the source with anything the scanner would
    /// misread (expressions) masked, at the same offsets.
    scan: String,
    spans: OnceLock<SpanMap>,
}

impl Unit {
    /// A file's text; `scan` is the same text with expressions masked.
    pub fn new(source: Source, scan: String) -> Arc<Unit> {
        Arc::new(Unit { source, scan, spans: OnceLock::new() })
    }

    /// The masked text.
    pub fn scan_text(&self) -> &str {
        &self.scan
    }

    /// Where each value stands.
    pub fn spans(&self) -> &SpanMap {
        self.spans.get_or_init(|| SpanMap::scan(&self.scan))
    }

    /// A diagnostic at the value stored under `path` (or its nearest recorded ancestor).
    pub fn error(&self, code: Code, path: &str, message: impl Into<String>) -> Diagnostic {
        let location = match self.spans().find(path) {
            Some(span) => self.source.locate(span.offset, span.len),
            None => Location { line: 1, col: 1, len: 1 },
        };
        Diagnostic::at(code, &self.source, location, message)
    }

    /// The `file:line:col` of a path, for notes.
    pub fn place(&self, path: &str) -> String {
        let loc = self
            .spans()
            .find(path)
            .map_or(Location { line: 1, col: 1, len: 1 }, |s| self.source.locate(s.offset, s.len));
        format!("{}:{}:{}", self.source.path.display(), loc.line, loc.col)
    }
}

/// Where one item (`passes[3]`) of the composed graph comes from.
#[derive(Clone, Debug)]
pub struct ItemOrigin {
    /// The file.
    pub unit: Arc<Unit>,
    /// The item's path in that file (`templates[0].passes[1]`).
    pub path: String,
    /// Lines added to every message about it.
    pub notes: Vec<String>,
    /// The template instance that made it, if one did.
    pub made_by: Option<MadeBy>,
}

/// The template instance that made an item, and where the name it goes by was decided.
#[derive(Clone, Debug)]
pub struct MadeBy {
    /// The instance's index in the composition's list of instances.
    pub instance: usize,
    /// Where the instance's name was written: its `name`, or the argument it came from.
    pub named_at: Arc<NamedAt>,
}

/// A place in a file's text where a name was written.
#[derive(Debug)]
pub struct NamedAt {
    /// The file.
    pub unit: Arc<Unit>,
    /// The written value's byte range.
    pub at: std::ops::Range<usize>,
}

/// The origins of a composed graph's items, by their path in the composed graph.
#[derive(Clone, Debug, Default)]
pub struct Origins {
    /// `passes[3]` to where it was written.
    pub items: FxHashMap<String, ItemOrigin>,
}

impl Origins {
    /// A diagnostic at `path` of the composed graph, placed where its item was written.
    pub fn error(&self, code: Code, path: &str, message: String) -> Option<Diagnostic> {
        let mut end = path.find(']')? + 1;
        // A finer origin (an input of a pass whose conditional inputs were resolved) wins.
        if let Some(inner) = path[end..].find(']').map(|e| end + e + 1) {
            if self.items.contains_key(&path[..inner]) {
                end = inner;
            }
        }
        let origin = self.items.get(&path[..end])?;
        let rest = &path[end..];
        let mut d = origin.unit.error(code, &format!("{}{rest}", origin.path), message);
        d.notes.extend(origin.notes.iter().cloned());
        Some(d)
    }
}
