//! The tree a RON file is read into: every value is a [`Node`] that keeps where it was
//! written (its [`Span`]), so that composition can move values around and every later
//! message still points at the user's text. `$` references (graph files only) are nodes of
//! their own until composition replaces them.

use std::sync::Arc;

use super::origin::ItemOrigin;
/// Identifiers, field names and strings: those of up to 23 bytes (almost all of a graph's)
/// are kept in place, so reading a file and dropping its tree allocates for none of them.
pub use smol_str::SmolStr as SmallStr;

/// Where a value was written: a byte range of its file, and the line and column (1-based,
/// in characters) where it starts. The file is the tree's, or the nearest enclosing item's
/// ([`Note::Item`]) in a composed graph.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Span {
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
    /// 1-based line of `start`.
    pub line: u32,
    /// 1-based column (in characters) of `start`.
    pub col: u32,
}

impl Span {
    /// The byte range.
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }

    /// Its length in bytes.
    pub fn len(self) -> usize {
        (self.end - self.start) as usize
    }
}

/// One value.
#[derive(Clone, Debug)]
pub struct Node {
    /// Where it was written.
    pub span: Span,
    /// What it is.
    pub kind: Kind,
    /// What composition knows about where it came from, if it moved.
    pub note: Option<Note>,
}

/// The kinds of value RON has, and our references.
#[derive(Clone, Debug)]
pub enum Kind {
    /// `true`, `false`.
    Bool(bool),
    /// A number as written (`-1_000`, `0x1F`, `2.5e-3`, `3u8`), converted by the type that
    /// reads it, as ron does (an `f32` field parses the text as an `f32`).
    Number(SmallStr),
    /// A string, escapes resolved.
    Str(SmallStr),
    /// A string with `$` references in it (graph files): its pieces, in order.
    Text(Vec<Piece>),
    /// `'c'`.
    Char(char),
    /// `b"..."`.
    Bytes(Box<[u8]>),
    /// A bare identifier: a unit variant, a unit struct, `None`, `inf`.
    Ident(SmallStr),
    /// `Name(field: value, ...)` or `(field: value, ...)`.
    Struct(Option<SmallStr>, Vec<Field>),
    /// `Name(value, ...)`, `(value, ...)`, `Name()` and `()`; `Some(x)` is one.
    Tuple(Option<SmallStr>, Vec<Node>),
    /// `[value, ...]`.
    List(Vec<Node>),
    /// `{key: value, ...}`.
    Map(Vec<Entry>),
    /// `$name`, `${name}`, `$(expression)`, or `Name$name`.
    Ref(Box<Reference>),
}

/// `name: value` in a struct.
#[derive(Clone, Debug)]
pub struct Field {
    /// The field's name.
    pub name: SmallStr,
    /// Where the name was written.
    pub name_span: Span,
    /// Its value.
    pub value: Node,
}

/// `key: value` in a map.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The key.
    pub key: Node,
    /// The value.
    pub value: Node,
}

/// A piece of a string with references.
#[derive(Clone, Debug)]
pub enum Piece {
    /// Text as it stands (escapes resolved).
    Lit(String),
    /// A reference, replaced by its value's plain text.
    Ref(Reference),
}

/// A `$` reference as written.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Which form.
    pub form: RefForm,
    /// The name, or the expression's text.
    pub text: SmallStr,
    /// Where the whole reference (`$name`, `${name}`, `$(...)`) was written.
    pub span: Span,
    /// The identifier written right before it (`Clear$clear`): the value is a tuple or a
    /// struct that takes this name.
    pub name: Option<SmallStr>,
}

/// The three forms of reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefForm {
    /// `$name`: the value as RON in a value position, its plain text in a string.
    Name,
    /// `${name}`: the plain text wherever it stands.
    Braced,
    /// `$(expression)`.
    Expr,
    /// A `$` that starts no reference: kept so that composition reports it with the others.
    Bad,
}

/// Where a node of a composed graph came from.
#[derive(Clone, Debug)]
pub enum Note {
    /// An item (a texture, a pass) of a composed graph: the file its spans are in, and the
    /// include chain and template instance that brought it.
    Item(Arc<ItemOrigin>),
    /// A value put in for a reference: its spans are the reference's; this says what the
    /// reference named (``parameter `plane` of `pond_reflection` ``), for tools such as an
    /// editor's hover; messages keep pointing at the reference.
    Put(#[allow(dead_code)] Arc<str>),
}

impl Node {
    /// A node of `kind` at `span`.
    pub fn new(span: Span, kind: Kind) -> Node {
        Node { span, kind, note: None }
    }

    /// The part of the span a message underlines: a name, an opening bracket, or the whole
    /// of a scalar. A value put in for a reference underlines the reference.
    pub fn head(&self) -> (usize, usize) {
        let start = self.span.start as usize;
        if matches!(self.note, Some(Note::Put(_))) {
            return (start, self.span.len().max(1));
        }
        match &self.kind {
            Kind::Struct(Some(n), _) | Kind::Tuple(Some(n), _) => (start, n.len()),
            Kind::Struct(None, _) | Kind::Tuple(None, _) | Kind::List(_) | Kind::Map(_) => (start, 1),
            _ => (start, self.span.len().max(1)),
        }
    }

    /// The field `name` of a struct.
    pub fn field(&self, name: &str) -> Option<&Node> {
        match &self.kind {
            Kind::Struct(_, fields) => fields.iter().find(|f| &*f.name == name).map(|f| &f.value),
            _ => None,
        }
    }

    /// The string, if it is one without references.
    pub fn as_str(&self) -> Option<&str> {
        match &self.kind {
            Kind::Str(s) => Some(s),
            _ => None,
        }
    }

    /// Whether a `$` reference stands anywhere in it.
    pub fn has_refs(&self) -> bool {
        match &self.kind {
            Kind::Ref(_) | Kind::Text(_) => true,
            Kind::Struct(_, fields) => fields.iter().any(|f| f.value.has_refs()),
            Kind::Tuple(_, items) | Kind::List(items) => items.iter().any(Node::has_refs),
            Kind::Map(entries) => entries.iter().any(|e| e.key.has_refs() || e.value.has_refs()),
            _ => false,
        }
    }

    /// The node and every node in it moved to `span` (a value put in for a reference stands
    /// where the reference was written).
    pub fn put_at(&mut self, span: Span) {
        self.span = span;
        match &mut self.kind {
            Kind::Struct(_, fields) => {
                for f in fields {
                    f.name_span = span;
                    f.value.put_at(span);
                }
            }
            Kind::Tuple(_, items) | Kind::List(items) => items.iter_mut().for_each(|n| n.put_at(span)),
            Kind::Map(entries) => {
                for e in entries {
                    e.key.put_at(span);
                    e.value.put_at(span);
                }
            }
            _ => {}
        }
    }
}

impl Reference {
    /// The reference as it was written: `$name`, `${name}`, `$(expression)`.
    pub fn written(&self) -> String {
        match self.form {
            RefForm::Name => format!("${}", self.text),
            RefForm::Braced => format!("${{{}}}", self.text),
            RefForm::Expr => format!("$({})", self.text),
            RefForm::Bad => "$".to_owned(),
        }
    }
}
