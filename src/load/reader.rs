//! RON text to a [`Node`] tree, by recursive descent: ron's syntax (attributes, unit, tuple
//! and named structs, enums, lists, maps, options, strings, characters, numbers, comments),
//! and, in graph files, `$` references. The first syntax error stops it, located; nesting
//! deeper than [`MAX_DEPTH`] is refused before it can exhaust the stack, and no input makes
//! it panic (the `graph` fuzz target reads through it).

use super::cursor::Cursor;
use super::strings;
use super::tree::{Entry, Field, Kind, Node, RefForm, SmallStr, Span};

/// Nesting deeper than this is refused.
pub const MAX_DEPTH: usize = 64;

/// Why reading stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Why {
    /// The text holds nothing but blanks and comments.
    Blank,
    /// The text ends inside a value.
    Eof,
    /// A syntax error, in ron's words.
    Syntax(String),
    /// Nesting deeper than [`MAX_DEPTH`].
    TooDeep,
    /// A `$( )` or `${ }` that does not close.
    Reference(String),
}

/// A located reading error.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadError {
    /// What went wrong.
    pub why: Why,
    /// Byte offset.
    pub at: usize,
    /// Bytes to underline.
    pub len: usize,
}

impl ReadError {
    pub(super) fn new(why: Why, at: usize, len: usize) -> ReadError {
        ReadError { why, at, len: len.max(1) }
    }
}

/// A file read: its value, and what later steps want to know without walking it.
#[derive(Clone, Debug)]
pub struct Read {
    /// The top-level value.
    pub root: Node,
    /// Whether some map has a key twice (reported by validation, as serde keeps the last).
    pub duplicate_keys: bool,
    /// Whether a `$` reference stands anywhere.
    pub refs: bool,
    /// Whether `#![enable(explicit_struct_names)]` asks for every struct's name.
    pub explicit_struct_names: bool,
}

/// Reads `text`; `refs` reads `$` references (graph files), else `$` is an error as in ron.
pub fn read(text: &str, refs: bool) -> Result<Read, ReadError> {
    let mut r = Reader { c: Cursor::new(text), refs, depth: 0, read: None };
    r.c.skip_ws()?;
    if r.c.at_end() {
        return Err(ReadError::new(Why::Blank, 0, 1));
    }
    let mut explicit = false;
    while r.c.peek() == Some(b'#') {
        explicit |= r.attribute()?;
        r.c.skip_ws()?;
    }
    let root = r.value()?;
    r.c.skip_ws()?;
    if !r.c.at_end() {
        return Err(r.syntax("non-whitespace trailing characters", 1));
    }
    let flags = r.read.unwrap_or((false, false));
    Ok(Read { root, duplicate_keys: flags.0, refs: flags.1, explicit_struct_names: explicit })
}

struct Reader<'a> {
    c: Cursor<'a>,
    refs: bool,
    depth: usize,
    /// (a map has a key twice, a reference was read), once either is known.
    read: Option<(bool, bool)>,
}

impl Reader<'_> {
    fn syntax(&self, message: &str, len: usize) -> ReadError {
        ReadError::new(Why::Syntax(message.into()), self.c.pos, len)
    }

    fn eof(&self) -> ReadError {
        ReadError::new(Why::Eof, self.c.last_end, 1)
    }

    fn unexpected(&self) -> ReadError {
        match self.c.peek_char() {
            Some(ch) => self.syntax(&format!("unexpected char {ch:?}"), 1),
            None => self.eof(),
        }
    }

    fn note(&mut self, duplicate_keys: bool, refs: bool) {
        let (d, r) = self.read.unwrap_or_default();
        self.read = Some((d || duplicate_keys, r || refs));
    }

    /// One value, after blanks.
    fn value(&mut self) -> Result<Node, ReadError> {
        self.c.skip_ws()?;
        let start = self.c.pos;
        let span = self.c.span(start, start);
        let b = self.c.bytes();
        let kind = match self.c.peek() {
            None => return Err(self.eof()),
            Some(b'(') => return self.group(span, None),
            Some(b'[') => self.list()?,
            Some(b'{') => self.map()?,
            Some(b'"') => strings::string(&mut self.c, self.refs)?,
            Some(b'\'') => strings::char_literal(&mut self.c)?,
            Some(b'$') if self.refs => return self.reference(span, None),
            Some(b'r') if matches!(b.get(start + 1), Some(b'"')) || b[start..].starts_with(b"r##") => {
                strings::raw_string(&mut self.c)?
            }
            Some(b'r') if b[start..].starts_with(b"r#\"") => strings::raw_string(&mut self.c)?,
            Some(b'b')
                if matches!(b.get(start + 1), Some(b'"' | b'\''))
                    || b[start..].starts_with(b"br\"")
                    || b[start..].starts_with(b"br#") =>
            {
                strings::bytes_literal(&mut self.c)?
            }
            Some(_) if self.c.at_number() => {
                let n = self.c.number_len();
                let text = &self.c.text[start..start + n];
                self.c.advance(n);
                Kind::Number(text.into())
            }
            Some(_) => return self.named(span),
        };
        if matches!(kind, Kind::Text(_)) {
            self.note(false, true);
        }
        Ok(Node::new(Span { end: self.c.pos as u32, ..span }, kind))
    }

    /// An identifier at the cursor (`r#` raw ones included), moved past.
    fn identifier(&mut self) -> Option<SmallStr> {
        let raw = self.c.rest().starts_with("r#");
        if raw {
            let n = self.c.rest()[2..]
                .char_indices()
                .find(|&(_, ch)| !(matches!(ch, '.' | '+' | '-') || unicode_ident::is_xid_continue(ch)))
                .map_or(self.c.rest().len() - 2, |(i, _)| i);
            if n == 0 {
                return None;
            }
            let name = self.c.rest()[2..2 + n].into();
            self.c.advance(2 + n);
            return Some(name);
        }
        let n = self.c.ident_len();
        if n == 0 {
            return None;
        }
        let name = self.c.rest()[..n].into();
        self.c.advance(n);
        Some(name)
    }

    /// An identifier, and what follows it: `Name(...)`, `Name$ref`, `true`, or the bare word.
    fn named(&mut self, span: Span) -> Result<Node, ReadError> {
        let Some(name) = self.identifier() else { return Err(self.unexpected()) };
        let after_name = self.c.pos;
        let done = |c: &Cursor<'_>, kind| Node::new(Span { end: c.pos as u32, ..span }, kind);
        match &*name {
            "true" => return Ok(done(&self.c, Kind::Bool(true))),
            "false" => return Ok(done(&self.c, Kind::Bool(false))),
            _ => {}
        }
        self.c.skip_ws()?;
        match self.c.peek() {
            Some(b'(') => self.group(span, Some(name)),
            Some(b'$') if self.refs => self.reference(span, Some(name)),
            _ => {
                self.c.pos = after_name;
                Ok(done(&self.c, Kind::Ident(name)))
            }
        }
    }

    /// A `$` reference in a value position. A `$(` or `${` that does not close leaves no
    /// way to read on: it stops the reader (a lone `$` is kept, for composition to report).
    fn reference(&mut self, span: Span, name: Option<SmallStr>) -> Result<Node, ReadError> {
        let at = self.c.pos;
        let end_of_text = self.c.text.len();
        let (mut reference, end) = strings::reference(&mut self.c, at, end_of_text);
        if reference.form == RefForm::Bad && matches!(self.c.bytes().get(at + 1), Some(b'(' | b'{')) {
            return Err(ReadError::new(Why::Reference(reference.text.to_string()), at, end - at));
        }
        reference.name = name;
        self.c.pos = end;
        self.c.advance(0);
        self.note(false, true);
        Ok(Node::new(Span { end: end as u32, ..span }, Kind::Ref(Box::new(reference))))
    }

    fn enter(&mut self) -> Result<(), ReadError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ReadError::new(Why::TooDeep, self.c.pos, 1));
        }
        self.c.advance(1);
        Ok(())
    }

    /// What follows a value in a group: a comma, or the closing `close`. Returns whether the
    /// group goes on.
    fn separator(&mut self, close: u8) -> Result<bool, ReadError> {
        self.c.skip_ws()?;
        match self.c.peek() {
            Some(b',') => {
                self.c.advance(1);
                self.c.skip_ws()?;
                Ok(self.c.peek() != Some(close))
            }
            Some(c) if c == close => Ok(false),
            None => Err(self.eof()),
            Some(_) => Err(self.syntax("expected comma", 1)),
        }
    }

    fn close(&mut self, close: u8) -> Result<(), ReadError> {
        match self.c.peek() {
            Some(c) if c == close => {
                self.c.advance(1);
                self.depth -= 1;
                Ok(())
            }
            None => Err(self.eof()),
            Some(_) => Err(self.unexpected()),
        }
    }

    /// `(...)`, named or not: a struct if it starts with `field:`, else a tuple.
    fn group(&mut self, span: Span, name: Option<SmallStr>) -> Result<Node, ReadError> {
        self.enter()?;
        self.c.skip_ws()?;
        let kind = if self.starts_field() {
            let mut fields = Vec::new();
            loop {
                fields.push(self.field()?);
                if !self.separator(b')')? {
                    break;
                }
            }
            Kind::Struct(name, fields)
        } else {
            let mut items = Vec::new();
            if self.c.peek() != Some(b')') {
                loop {
                    items.push(self.value()?);
                    if !self.separator(b')')? {
                        break;
                    }
                }
            }
            Kind::Tuple(name, items)
        };
        self.close(b')')?;
        Ok(Node::new(Span { end: self.c.pos as u32, ..span }, kind))
    }

    /// Whether `ident :` is at the cursor (which stays where it is).
    fn starts_field(&mut self) -> bool {
        let (pos, last) = (self.c.pos, self.c.last_end);
        let named = self.identifier().is_some() && self.c.skip_ws().is_ok() && self.c.peek() == Some(b':');
        (self.c.pos, self.c.last_end) = (pos, last);
        named
    }

    fn field(&mut self) -> Result<Field, ReadError> {
        self.c.skip_ws()?;
        let start = self.c.pos;
        let Some(name) = self.identifier() else {
            return Err(if self.c.at_end() { self.eof() } else { self.syntax("expected identifier", 1) });
        };
        let name_span = self.c.span_from(start);
        self.c.skip_ws()?;
        if self.c.peek() != Some(b':') {
            return Err(if self.c.at_end() { self.eof() } else { self.syntax("expected colon", 1) });
        }
        self.c.advance(1);
        let value = self.value()?;
        Ok(Field { name, name_span, value })
    }

    fn list(&mut self) -> Result<Kind, ReadError> {
        self.enter()?;
        self.c.skip_ws()?;
        let mut items = Vec::new();
        if self.c.peek() != Some(b']') {
            loop {
                items.push(self.value()?);
                if !self.separator(b']')? {
                    break;
                }
            }
        }
        self.close(b']')?;
        Ok(Kind::List(items))
    }

    fn map(&mut self) -> Result<Kind, ReadError> {
        self.enter()?;
        self.c.skip_ws()?;
        let mut entries = Vec::new();
        if self.c.peek() != Some(b'}') {
            loop {
                let key = self.value()?;
                self.c.skip_ws()?;
                if self.c.peek() != Some(b':') {
                    return Err(if self.c.at_end() { self.eof() } else { self.syntax("expected colon", 1) });
                }
                self.c.advance(1);
                let value = self.value()?;
                entries.push(Entry { key, value });
                if !self.separator(b'}')? {
                    break;
                }
            }
        }
        self.close(b'}')?;
        if has_duplicate_keys(&entries) {
            self.note(true, false);
        }
        Ok(Kind::Map(entries))
    }

    /// `#![enable(...)]` (or `#![type = "..."]`, ignored); returns whether it enables
    /// explicit struct names.
    fn attribute(&mut self) -> Result<bool, ReadError> {
        let expected = |r: &Self| r.syntax("expected an `#![enable(...)]` attribute", 1);
        for token in [b'#', b'!', b'['] {
            self.c.skip_ws()?;
            if self.c.peek() != Some(token) {
                return Err(expected(self));
            }
            self.c.advance(1);
        }
        self.c.skip_ws()?;
        match self.identifier().as_deref() {
            Some("enable") => self.extensions(),
            Some("type" | "schema") => {
                self.c.skip_ws()?;
                if self.c.peek() != Some(b'=') {
                    return Err(expected(self));
                }
                let _ = self.value()?;
                self.c.skip_ws()?;
                if self.c.peek() != Some(b']') {
                    return Err(self.syntax("expected closing `)]` after the enable attribute", 1));
                }
                self.c.advance(1);
                Ok(false)
            }
            _ => Err(expected(self)),
        }
    }

    fn extensions(&mut self) -> Result<bool, ReadError> {
        const KNOWN: [&str; 4] =
            ["unwrap_newtypes", "implicit_some", "unwrap_variant_newtypes", "explicit_struct_names"];
        self.c.skip_ws()?;
        if self.c.peek() != Some(b'(') {
            return Err(self.syntax("expected an `#![enable(...)]` attribute", 1));
        }
        self.c.advance(1);
        let mut explicit = false;
        loop {
            self.c.skip_ws()?;
            let at = self.c.pos;
            let Some(name) = self.identifier() else { break };
            if !KNOWN.contains(&&*name) {
                return Err(ReadError::new(Why::Syntax(format!("no RON extension named `{name}`")), at, name.len()));
            }
            explicit |= &*name == "explicit_struct_names";
            self.c.skip_ws()?;
            if self.c.peek() != Some(b',') {
                break;
            }
            self.c.advance(1);
        }
        self.c.skip_ws()?;
        if !self.c.rest().starts_with(")") {
            return Err(self.syntax("expected closing `)]` after the enable attribute", 1));
        }
        self.c.advance(1);
        self.c.skip_ws()?;
        if self.c.peek() != Some(b']') {
            return Err(self.syntax("expected closing `)]` after the enable attribute", 1));
        }
        self.c.advance(1);
        Ok(explicit)
    }
}

/// Whether two keys of a map are the same (compared as their text, as written).
fn has_duplicate_keys(entries: &[Entry]) -> bool {
    let mut keys: Vec<&str> = entries.iter().filter_map(|e| super::lookup::key_text(&e.key)).collect();
    keys.sort_unstable();
    keys.windows(2).any(|w| w[0] == w[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::print::to_ron;

    fn root(text: &str) -> Node {
        read(text, true).unwrap_or_else(|e| panic!("{text}: {e:?}")).root
    }

    fn error(text: &str) -> (Why, usize) {
        let e = read(text, true).expect_err(text);
        (e.why, e.at)
    }

    #[test]
    fn reads_every_form() {
        let text = r##"#![enable(implicit_some)] // attributes first
        /* a /* nested */ comment */
        Graph(
            unit: Load, tuple: Fixed(1, 2), named: Scale(x: 0.5), plain: (a: 1), pair: (1, "a"),
            empty: (), named_empty: Objects(), list: [1, 2,], map: {"k": Some(2), "n": None},
            raw: r#"a "b""#, escaped: "\u{e9}\n", chars: ['c', '\''], numbers: [0x1F, -1_000, 2.5e-3, 3u8, inf, -NaN],
            bytes: b"ab", flags: (true, false), raw_ident: r#type,
        )"##;
        let expected = r#"Graph(unit: Load, tuple: Fixed(1, 2), named: Scale(x: 0.5), plain: (a: 1), pair: (1, "a"), empty: (), named_empty: Objects(), list: [1, 2], map: {"k": Some(2), "n": None}, raw: "a \"b\"", escaped: "é\n", chars: ['c', '\''], numbers: [0x1F, -1_000, 2.5e-3, 3u8, inf, -NaN], bytes: b"ab", flags: (true, false), raw_ident: type)"#;
        assert_eq!(to_ron(&root(text)), expected);
    }

    #[test]
    fn spans_have_lines_and_columns() {
        let text = "Graph(\n  // é comment\n  née: \"é\", list: [1,\n 22],\n)";
        let r = root(text);
        let Kind::Struct(Some(name), fields) = &r.kind else { panic!() };
        assert_eq!((&**name, r.span.start, r.span.end), ("Graph", 0, text.len() as u32));
        let f = &fields[0];
        assert_eq!((f.name_span.line, f.name_span.col), (3, 3));
        // Columns count characters: `"é"` starts after `née: `.
        assert_eq!((f.value.span.line, f.value.span.col), (3, 8));
        assert_eq!(&text[f.value.span.range()], "\"é\"");
        let Kind::List(items) = &fields[1].value.kind else { panic!() };
        assert_eq!((items[1].span.line, items[1].span.col), (4, 2));
        assert_eq!(&text[items[1].span.range()], "22");
        assert_eq!(&text[fields[1].value.span.range()], "[1,\n 22]");
    }

    #[test]
    fn errors_are_located() {
        let cases: [(&str, Why, usize); 10] = [
            ("(a: 1 b: 2)", Why::Syntax("expected comma".into()), 6),
            ("{\"a\" 1}", Why::Syntax("expected colon".into()), 5),
            ("(a: 1, (b: 2))", Why::Syntax("expected identifier".into()), 7),
            ("[1, @]", Why::Syntax("unexpected char '@'".into()), 4),
            ("Graph(a: [1,\n", Why::Eof, 12),
            ("(a: \"open)", Why::Syntax("expected end of string".into()), 4),
            ("1 2", Why::Syntax("non-whitespace trailing characters".into()), 2),
            ("  /* never closed", Why::Syntax("unclosed block comment".into()), 2),
            ("#![enable(nothing)] 1", Why::Syntax("no RON extension named `nothing`".into()), 10),
            ("(a: $(open", Why::Reference("`$(` without its closing `)`".into()), 4),
        ];
        for (text, why, at) in cases {
            assert_eq!(error(text), (why, at), "{text}");
        }
        assert_eq!(error(" // only\n /* comments */ ").0, Why::Blank);
        assert_eq!(error("").0, Why::Blank);
    }

    #[test]
    fn references_are_nodes_in_graph_files() {
        let r = root(r#"(a: $x, b: ${f}, c: $(p && !q), d: Clear$c, e: "${name}_d", f: "$")"#);
        let Kind::Struct(_, fields) = &r.kind else { panic!() };
        let forms: Vec<String> = fields
            .iter()
            .map(|f| match &f.value.kind {
                Kind::Ref(r) => format!("{:?} {} {:?}", r.form, r.text, r.name),
                Kind::Text(p) => format!("text of {}", p.len()),
                other => format!("{other:?}"),
            })
            .collect();
        assert_eq!(
            forms,
            ["Name x None", "Braced f None", "Expr p && !q None", "Name c Some(\"Clear\")", "text of 2", "text of 1"]
        );
        assert!(read("(a: $x)", true).unwrap().refs);
        // Elsewhere `$` is what ron says it is.
        assert_eq!(read("(a: $x)", false).unwrap_err().why, Why::Syntax("unexpected char '$'".into()));
        assert!(matches!(&read("\"$x\"", false).unwrap().root.kind, Kind::Str(s) if &**s == "$x"));
    }

    #[test]
    fn nesting_is_limited() {
        let ok = format!("{}{}", "[".repeat(MAX_DEPTH), "]".repeat(MAX_DEPTH));
        assert!(read(&ok, false).is_ok());
        let deep = format!("(a: {}{})", "[".repeat(MAX_DEPTH), "]".repeat(MAX_DEPTH));
        let e = read(&deep, false).unwrap_err();
        assert_eq!((e.why, e.at), (Why::TooDeep, 4 + MAX_DEPTH - 1));
        assert!(read(&"[".repeat(100_000), false).is_err());
    }

    #[test]
    fn duplicate_map_keys_are_noticed() {
        assert!(read("{\"a\": 1, \"b\": 2, \"a\": 3}", false).unwrap().duplicate_keys);
        assert!(!read("{\"a\": 1, \"b\": {\"a\": 2}}", false).unwrap().duplicate_keys);
    }

    /// Pseudo-random text from RON's characters, and every prefix of a real file: never a
    /// panic, and every error inside the text.
    #[test]
    fn garbage_never_panics() {
        let alphabet: Vec<char> = "()[]{}:,\"'$#!/*\\ \n\tabrxe0159._-+éGraph(Some\u{85}".chars().collect();
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for _ in 0..20_000 {
            let len = (next() % 60) as usize;
            let text: String = (0..len).map(|_| alphabet[(next() % alphabet.len() as u64) as usize]).collect();
            for refs in [false, true] {
                if let Err(e) = read(&text, refs) {
                    assert!(e.at <= text.len(), "{text:?}: {e:?}");
                }
            }
            if let Ok(r) = read(&text, true) {
                let _ = crate::load::de::from_node::<crate::desc::GraphDesc>(&r.root, false);
            }
        }
        let real = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/graphs/ponds.ron")).unwrap();
        for cut in (0..real.len()).filter(|&i| real.is_char_boundary(i)) {
            let _ = read(&real[..cut], true);
        }
    }
}
