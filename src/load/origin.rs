//! A file read once ([`Unit`]: its text and its tree), and where each item of a composed
//! graph came from ([`ItemOrigin`]: the file its nodes' spans are in, the include chain, the
//! template instance), so that a message about any node points at the user's own text.

use std::sync::Arc;

use super::lookup;
use super::reader::{read, Read, ReadError};
use super::tree::{Node, Span};
use crate::diag::{Code, Diagnostic, Location, Source};

/// One file: its text, and the tree read from it (or why it could not be read).
#[derive(Debug)]
pub struct Unit {
    /// The text as written.
    pub source: Source,
    /// The path as messages print it, made once (notes name it for every item).
    shown: String,
    /// The tree, or the reading error (reported where the file is needed).
    pub read: Result<Read, ReadError>,
}

impl Unit {
    /// Reads `source`; `refs` reads `$` references (graph files).
    pub fn read(source: Source, refs: bool) -> Arc<Unit> {
        let read = read(&source.text, refs);
        let shown = source.path.display().to_string();
        Arc::new(Unit { source, shown, read })
    }

    /// The tree's root, if the file could be read.
    pub fn root(&self) -> Option<&Node> {
        self.read.as_ref().ok().map(|r| &r.root)
    }

    /// The location of `len` bytes at `start`, using the line and column a span knows.
    pub fn locate(&self, start: usize, len: usize) -> Location {
        self.source.locate(start, len.max(1))
    }

    /// The location of a node's head (its name, its opening bracket, or the scalar).
    pub fn locate_node(&self, node: &Node) -> Location {
        let (start, len) = node.head();
        self.locate_known(node.span, start, len)
    }

    /// A location at `start` (inside `span`, whose line and column are known).
    fn locate_known(&self, span: Span, start: usize, len: usize) -> Location {
        if span.start as usize != start || span.line == 0 {
            return self.locate(start, len);
        }
        let chars = self.source.text.get(start..start + len).map_or(1, |s| s.chars().count());
        Location { line: span.line as usize, col: span.col as usize, len: chars.max(1) }
    }

    /// A diagnostic at `len` bytes from `start`.
    pub fn error_at(&self, code: Code, start: usize, len: usize, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(code, &self.source, self.locate(start, len), message)
    }

    /// A diagnostic covering a node's whole span (a value as written, such as a name).
    pub fn error_over(&self, code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        let loc = self.locate_known(span, span.start as usize, span.len());
        Diagnostic::at(code, &self.source, loc, message)
    }

    /// A diagnostic at a node's head.
    pub fn error_on(&self, code: Code, node: &Node, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(code, &self.source, self.locate_node(node), message)
    }

    /// A diagnostic at the value under `path` in this file's own tree (or its nearest
    /// ancestor that exists).
    pub fn error(&self, code: Code, path: &str, message: impl Into<String>) -> Diagnostic {
        match self.root() {
            Some(root) => {
                let found = lookup::find(root, path);
                let loc = match found.key {
                    Some(k) => self.locate_known(k, k.start as usize, k.len()),
                    None => self.locate_node(found.node),
                };
                Diagnostic::at(code, &self.source, loc, message)
            }
            None => Diagnostic::at(code, &self.source, Location { line: 1, col: 1, len: 1 }, message),
        }
    }

    /// `file:line:col` of a node, for notes.
    pub fn place_of(&self, node: &Node) -> String {
        use std::fmt::Write;
        let (line, col) = if node.span.line > 0 {
            (node.span.line as usize, node.span.col as usize)
        } else {
            let loc = self.locate_node(node);
            (loc.line, loc.col)
        };
        let mut s = String::with_capacity(self.shown.len() + 12);
        s.push_str(&self.shown);
        let _ = write!(s, ":{line}:{col}");
        s
    }

    /// `file:line:col` of the value under `path`, for notes.
    pub fn place(&self, path: &str) -> String {
        match self.root() {
            Some(root) => self.place_of(lookup::find(root, path).node),
            None => format!("{}:1:1", self.source.path.display()),
        }
    }
}

/// Where one item (a texture, a pass) of a composed graph comes from.
#[derive(Clone, Debug)]
pub struct ItemOrigin {
    /// The file its nodes' spans are in.
    pub unit: Arc<Unit>,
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
    /// The written value's span.
    pub at: Span,
}
