//! Where each value of a RON file stands, by path (`passes[2].inputs[0].texture`).
//!
//! serde drops positions once a value is deserialized, so later checks (unknown names,
//! mismatched formats) find their place here instead. The scanner runs only on text that
//! RON has already accepted, but never panics on anything. A valid file never needs its
//! spans, so [`Parsed`](super::Parsed) scans for them only when the first message asks.

use rustc_hash::FxHashMap;

/// Byte offset and length of a value's first token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    /// Byte offset.
    pub offset: usize,
    /// Byte length.
    pub len: usize,
}

/// The spans of every value of a file, by path.
#[derive(Clone, Debug, Default)]
pub struct SpanMap {
    spans: FxHashMap<String, Span>,
    /// Map keys that appear twice in one map: path of the second one.
    pub duplicate_keys: Vec<String>,
}

impl SpanMap {
    /// Scans RON text.
    pub fn scan(text: &str) -> SpanMap {
        Scanner::run(text, true)
    }

    /// Whether a map of the text has a key twice. Such keys are errors that serde cannot see
    /// (a map keeps the last value), so every file is checked: where the text has no map at
    /// all, without a scan, and otherwise by a scan that records nothing else.
    pub fn has_duplicate_keys(text: &str) -> bool {
        text.as_bytes().contains(&b'{') && !Scanner::run(text, false).duplicate_keys.is_empty()
    }

    /// Whether the text holds nothing but blanks and comments.
    pub fn is_blank(text: &str) -> bool {
        let mut s = Scanner::new(text, false);
        s.skip_ws();
        s.pos >= s.src.len()
    }

    /// The span of a path, or of its nearest recorded ancestor.
    pub fn find(&self, path: &str) -> Option<Span> {
        let mut p = path;
        loop {
            if let Some(s) = self.spans.get(p) {
                return Some(*s);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }
}

struct Scanner<'a> {
    src: &'a [u8],
    pos: usize,
    map: SpanMap,
    depth: usize,
    /// Whether to record spans and build paths; off, only duplicate map keys are found.
    record: bool,
}

const MAX_DEPTH: usize = 128;

impl<'a> Scanner<'a> {
    fn new(text: &'a str, record: bool) -> Scanner<'a> {
        Scanner { src: text.as_bytes(), pos: 0, map: SpanMap::default(), depth: 0, record }
    }

    fn run(text: &str, record: bool) -> SpanMap {
        let mut s = Scanner::new(text, record);
        s.skip_ws();
        while s.peek() == Some(b'#') {
            s.skip_attribute();
            s.skip_ws();
        }
        let mut path = String::new();
        s.value(&mut path);
        s.map
    }

    /// Appends a path segment (when recording); returns the length to truncate back to.
    fn enter(&self, path: &mut String, segment: std::fmt::Arguments<'_>) -> usize {
        let len = path.len();
        if self.record {
            use std::fmt::Write;
            let _ = path.write_fmt(segment);
        }
        len
    }

    fn peek(&self) -> Option<u8> {
        self.src.get(self.pos).copied()
    }

    fn skip_ws(&mut self) {
        loop {
            match self.peek() {
                Some(c) if c.is_ascii_whitespace() => self.pos += 1,
                Some(b'/') if self.src.get(self.pos + 1) == Some(&b'/') => {
                    while let Some(c) = self.peek() {
                        self.pos += 1;
                        if c == b'\n' {
                            break;
                        }
                    }
                }
                Some(b'/') if self.src.get(self.pos + 1) == Some(&b'*') => {
                    self.pos += 2;
                    let mut nest = 1;
                    while nest > 0 && self.pos < self.src.len() {
                        if self.src[self.pos..].starts_with(b"/*") {
                            nest += 1;
                            self.pos += 2;
                        } else if self.src[self.pos..].starts_with(b"*/") {
                            nest -= 1;
                            self.pos += 2;
                        } else {
                            self.pos += 1;
                        }
                    }
                }
                _ => return,
            }
        }
    }

    fn skip_attribute(&mut self) {
        // `#![enable(...)]`: skip to the matching `]`.
        let mut nest = 0;
        while let Some(c) = self.peek() {
            self.pos += 1;
            match c {
                b'[' => nest += 1,
                b']' => {
                    nest -= 1;
                    if nest <= 0 {
                        return;
                    }
                }
                _ => {}
            }
        }
    }

    fn record(&mut self, path: &str, offset: usize, len: usize) {
        if self.record {
            self.map.spans.insert(path.to_owned(), Span { offset, len: len.max(1) });
        }
    }

    fn ident_len(&self, at: usize) -> usize {
        self.src[at.min(self.src.len())..].iter().take_while(|c| c.is_ascii_alphanumeric() || **c == b'_').count()
    }

    /// Scans one value and records it at `path`.
    fn value(&mut self, path: &mut String) {
        self.skip_ws();
        let start = self.pos;
        let Some(c) = self.peek() else { return };
        if self.depth > MAX_DEPTH {
            self.pos = self.src.len();
            return;
        }
        self.depth += 1;
        match c {
            b'"' => {
                self.string();
                self.record(path, start, self.pos - start);
            }
            b'r' if matches!(self.src.get(self.pos + 1), Some(b'#') | Some(b'"')) => {
                self.raw_string();
                self.record(path, start, self.pos - start);
            }
            b'\'' => {
                self.pos += 1;
                while let Some(c) = self.peek() {
                    self.pos += 1;
                    if c == b'\\' {
                        self.pos += 1;
                    } else if c == b'\'' {
                        break;
                    }
                }
                self.record(path, start, self.pos - start);
            }
            b'(' => {
                self.record(path, start, 1);
                self.parens(path);
            }
            b'[' => {
                self.record(path, start, 1);
                self.list(path);
            }
            b'{' => {
                self.record(path, start, 1);
                self.map(path);
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                let n = self.ident_len(self.pos);
                self.pos += n;
                self.record(path, start, n);
                self.skip_ws();
                if self.peek() == Some(b'(') {
                    self.parens(path);
                }
            }
            _ => {
                // Numbers and anything unexpected: up to the next delimiter.
                while let Some(c) = self.peek() {
                    if matches!(c, b',' | b')' | b']' | b'}' | b':') || c.is_ascii_whitespace() {
                        break;
                    }
                    self.pos += 1;
                }
                if self.pos == start {
                    self.pos += 1;
                }
                self.record(path, start, self.pos - start);
            }
        }
        self.depth -= 1;
    }

    fn string(&mut self) {
        self.pos += 1;
        while let Some(c) = self.peek() {
            self.pos += 1;
            if c == b'\\' {
                self.pos += 1;
            } else if c == b'"' {
                break;
            }
        }
    }

    fn raw_string(&mut self) {
        self.pos += 1;
        let hashes = self.src[self.pos..].iter().take_while(|c| **c == b'#').count();
        self.pos += hashes + 1;
        let mut close = vec![b'"'];
        close.extend(std::iter::repeat_n(b'#', hashes));
        while self.pos < self.src.len() && !self.src[self.pos..].starts_with(&close) {
            self.pos += 1;
        }
        self.pos = (self.pos + close.len()).min(self.src.len());
    }

    /// After `(`: named fields or tuple elements, up to `)`.
    fn parens(&mut self, path: &mut String) {
        self.pos += 1;
        let mut index = 0;
        loop {
            self.skip_ws();
            match self.peek() {
                None => return,
                Some(b')') => {
                    self.pos += 1;
                    return;
                }
                Some(b',') => {
                    self.pos += 1;
                    continue;
                }
                _ => {}
            }
            let before = self.pos;
            let dot = if path.is_empty() { "" } else { "." };
            if let Some(field) = self.field_name() {
                let len = self.enter(path, format_args!("{dot}{field}"));
                self.value(path);
                path.truncate(len);
            } else {
                let len = self.enter(path, format_args!("{dot}{index}"));
                self.value(path);
                path.truncate(len);
                index += 1;
            }
            if self.pos == before {
                self.pos += 1;
            }
        }
    }

    /// `ident :` at the cursor: consumes it and returns the name.
    fn field_name(&mut self) -> Option<&'a str> {
        let n = self.ident_len(self.pos);
        if n == 0 || !(self.src[self.pos].is_ascii_alphabetic() || self.src[self.pos] == b'_') {
            return None;
        }
        let save = self.pos;
        self.pos += n;
        self.skip_ws();
        if self.peek() == Some(b':') && self.src.get(self.pos + 1) != Some(&b':') {
            self.pos += 1;
            // An identifier is ASCII, so always valid UTF-8.
            let src: &'a [u8] = self.src;
            std::str::from_utf8(&src[save..save + n]).ok()
        } else {
            self.pos = save;
            None
        }
    }

    fn list(&mut self, path: &mut String) {
        self.pos += 1;
        let mut index = 0;
        loop {
            self.skip_ws();
            match self.peek() {
                None => return,
                Some(b']') => {
                    self.pos += 1;
                    return;
                }
                Some(b',') => {
                    self.pos += 1;
                    continue;
                }
                _ => {}
            }
            let before = self.pos;
            let len = self.enter(path, format_args!("[{index}]"));
            self.value(path);
            path.truncate(len);
            index += 1;
            if self.pos == before {
                self.pos += 1;
            }
        }
    }

    fn map(&mut self, path: &mut String) {
        self.pos += 1;
        let mut seen = std::collections::HashSet::new();
        loop {
            self.skip_ws();
            match self.peek() {
                None => return,
                Some(b'}') => {
                    self.pos += 1;
                    return;
                }
                Some(b',') => {
                    self.pos += 1;
                    continue;
                }
                _ => {}
            }
            let before = self.pos;
            let key_start = self.pos;
            let mut key_path = String::new();
            self.value(&mut key_path);
            let raw = String::from_utf8_lossy(&self.src[key_start..self.pos]).into_owned();
            let key = raw.trim().trim_matches('"').to_owned();
            self.skip_ws();
            if self.peek() == Some(b':') {
                self.pos += 1;
            }
            let dot = if path.is_empty() { "" } else { "." };
            let len = self.enter(path, format_args!("{dot}{key}"));
            self.record(path, key_start, raw.trim().len());
            if !seen.insert(key) {
                self.map.duplicate_keys.push(path.clone());
            }
            // The key's span stays recorded under `path.key@`; the value's under `path.key`.
            let key_span = self.map.spans.get(path.as_str()).copied();
            self.value(path);
            if let (Some(s), true) = (key_span, self.record) {
                self.map.spans.insert(format!("{path}@"), s);
            }
            path.truncate(len);
            if self.pos == before {
                self.pos += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_values() {
        let text = "// c\nGraph(\n  output: \"frame\",\n  passes: [\n    Render(name: \"a\", inputs: [Texture(binding: 1, texture: \"t\")]),\n  ],\n  m: {\"k\": 1.0, \"k\": 2},\n)";
        let m = SpanMap::scan(text);
        let at = |p: &str| {
            let s = m.find(p).unwrap();
            &text[s.offset..s.offset + s.len]
        };
        assert_eq!(at("output"), "\"frame\"");
        assert_eq!(at("passes[0].name"), "\"a\"");
        assert_eq!(at("passes[0].inputs[0].texture"), "\"t\"");
        assert_eq!(at("passes[0].inputs[0].binding"), "1");
        assert_eq!(at("passes[0].nothing"), "Render");
        assert_eq!(m.duplicate_keys, vec!["m.k".to_string()]);
    }
}
