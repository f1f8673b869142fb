//! The reader's position in the text: blanks and comments (nested block comments included),
//! identifiers and number tokens as ron reads them, and each node's line and column,
//! counted once as the reader moves forward (never by rescanning a line).

use unicode_ident::{is_xid_continue, is_xid_start};

use super::reader::{ReadError, Why};
use super::tree::Span;

/// A position in the text, moving forward.
pub(super) struct Cursor<'a> {
    /// The text.
    pub text: &'a str,
    /// Where the reader is.
    pub pos: usize,
    /// The end of the last token read: an unexpected end of file is reported there.
    pub last_end: usize,
    /// The line and column of `counted`, which only moves forward.
    counted: usize,
    line: u32,
    col: u32,
}

impl<'a> Cursor<'a> {
    pub fn new(text: &'a str) -> Cursor<'a> {
        Cursor { text, pos: 0, last_end: 0, counted: 0, line: 1, col: 1 }
    }

    pub fn bytes(&self) -> &'a [u8] {
        self.text.as_bytes()
    }

    pub fn peek(&self) -> Option<u8> {
        self.bytes().get(self.pos).copied()
    }

    pub fn rest(&self) -> &'a str {
        self.text.get(self.pos..).unwrap_or("")
    }

    pub fn at_end(&self) -> bool {
        self.pos >= self.text.len()
    }

    /// The character at the cursor.
    pub fn peek_char(&self) -> Option<char> {
        self.rest().chars().next()
    }

    /// Moves past `n` bytes of a token.
    pub fn advance(&mut self, n: usize) {
        self.pos = (self.pos + n).min(self.text.len());
        self.last_end = self.pos;
    }

    /// The span from `start` to the cursor. Spans are asked for in the order their starts
    /// appear in the text, so counting lines and columns up to `start` is linear overall.
    pub fn span_from(&mut self, start: usize) -> Span {
        let (line, col) = self.line_col(start);
        Span { start: start as u32, end: self.pos as u32, line, col }
    }

    /// A span from `start` to `end`, not necessarily at the cursor.
    pub fn span(&mut self, start: usize, end: usize) -> Span {
        let (line, col) = self.line_col(start);
        Span { start: start as u32, end: end as u32, line, col }
    }

    fn line_col(&mut self, at: usize) -> (u32, u32) {
        if at < self.counted {
            // Only a reader going back (which it does not) would land here.
            (self.counted, self.line, self.col) = (0, 1, 1);
        }
        let between = &self.bytes()[self.counted..at.min(self.text.len())];
        let (tail, lines) = match between.iter().rposition(|&b| b == b'\n') {
            Some(last) => (&between[last + 1..], between[..=last].iter().filter(|&&b| b == b'\n').count()),
            None => (between, 0),
        };
        if lines > 0 {
            self.line += lines as u32;
            self.col = 1;
        }
        // Columns count characters: every byte that does not continue one.
        self.col += tail.iter().filter(|&&b| b & 0xC0 != 0x80).count() as u32;
        self.counted = at.max(self.counted);
        (self.line, self.col)
    }

    /// Skips blanks and comments; an unclosed block comment is an error at its opening.
    /// Inlined for the usual case (ASCII blanks, or none), which is most of a file.
    #[inline]
    pub fn skip_ws(&mut self) -> Result<(), ReadError> {
        let b = self.text.as_bytes();
        while let Some(&c) = b.get(self.pos) {
            match c {
                b' ' | b'\t' | b'\n' | b'\r' | 0x0B | 0x0C => self.pos += 1,
                b'/' | 0x80.. => return self.skip_comments_and_more(),
                _ => return Ok(()),
            }
        }
        Ok(())
    }

    /// [`Cursor::skip_ws`] at a comment or a character beyond ASCII.
    #[cold]
    fn skip_comments_and_more(&mut self) -> Result<(), ReadError> {
        let b = self.text.as_bytes();
        loop {
            match b.get(self.pos) {
                Some(b' ' | b'\t' | b'\n' | b'\r' | 0x0B | 0x0C) => self.pos += 1,
                Some(b'/') if b.get(self.pos + 1) == Some(&b'/') => {
                    self.pos = self.rest().find('\n').map_or(self.text.len(), |n| self.pos + n);
                }
                Some(b'/') if b.get(self.pos + 1) == Some(&b'*') => self.block_comment()?,
                Some(b'/') => {
                    let after = self.text[self.pos + 1..].chars().next();
                    let why = after.map_or(Why::Eof, |c| Why::Syntax(format!("unexpected char {c:?}")));
                    return Err(ReadError::new(why, self.pos + 1, 1));
                }
                // ron's blanks beyond ASCII.
                Some(c) if *c >= 0x80 => match self.peek_char() {
                    Some(c @ ('\u{85}' | '\u{200E}' | '\u{200F}' | '\u{2028}' | '\u{2029}')) => {
                        self.pos += c.len_utf8()
                    }
                    _ => return Ok(()),
                },
                _ => return Ok(()),
            }
        }
    }

    fn block_comment(&mut self) -> Result<(), ReadError> {
        let open = self.pos;
        self.pos += 2;
        let mut depth = 1;
        while depth > 0 {
            let Some(next) = self.rest().find(['/', '*']) else {
                return Err(ReadError::new(Why::Syntax("unclosed block comment".into()), open, 2));
            };
            self.pos += next;
            if self.rest().starts_with("/*") {
                depth += 1;
                self.pos += 2;
            } else if self.rest().starts_with("*/") {
                depth -= 1;
                self.pos += 2;
            } else {
                self.pos += 1;
            }
        }
        Ok(())
    }

    /// The length of the identifier at the cursor (0 if none), without a raw `r#`: ASCII
    /// ones byte by byte, others by Unicode's identifier characters, as ron reads them.
    pub fn ident_len(&self) -> usize {
        let b = &self.bytes()[self.pos.min(self.text.len())..];
        let ascii = |c: &u8| c.is_ascii_alphanumeric() || *c == b'_';
        match b.first() {
            Some(c) if c.is_ascii_alphabetic() || *c == b'_' => {
                let n = b.iter().position(|c| !ascii(c)).unwrap_or(b.len());
                if b.get(n).is_some_and(|c| *c >= 0x80) {
                    self.unicode_ident_len()
                } else {
                    n
                }
            }
            Some(c) if *c >= 0x80 => self.unicode_ident_len(),
            _ => 0,
        }
    }

    fn unicode_ident_len(&self) -> usize {
        let rest = self.rest();
        let mut chars = rest.char_indices();
        match chars.next() {
            Some((_, c)) if c == '_' || is_xid_start(c) => {}
            _ => return 0,
        }
        chars.find(|&(_, c)| !is_xid_continue(c)).map_or(rest.len(), |(i, _)| i)
    }

    /// The length of the number token at the cursor: ron's number characters (digits,
    /// letters for bases, exponents and suffixes, `_`, `.`, and a sign after an exponent),
    /// after an optional sign.
    pub fn number_len(&self) -> usize {
        let b = &self.bytes()[self.pos..];
        let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
        let hex = b[i..].starts_with(b"0x");
        while let Some(&c) = b.get(i) {
            let sign_after_exponent =
                matches!(c, b'+' | b'-') && !hex && matches!(b.get(i.wrapping_sub(1)), Some(b'e' | b'E'));
            if c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || sign_after_exponent {
                i += 1;
            } else {
                break;
            }
        }
        i
    }

    /// Whether a number starts at the cursor: a digit, or a sign or `.` before one, or a
    /// signed `inf` or `NaN`.
    pub fn at_number(&self) -> bool {
        let b = &self.bytes()[self.pos..];
        match b.first() {
            Some(c) if c.is_ascii_digit() => true,
            Some(b'.') => b.get(1).is_some_and(u8::is_ascii_digit),
            Some(b'+' | b'-') => {
                b.get(1).is_some_and(|c| c.is_ascii_digit() || *c == b'.')
                    || b[1..].starts_with(b"inf")
                    || b[1..].starts_with(b"NaN")
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_lines_and_columns_in_characters() {
        let mut c = Cursor::new("ab\n\u{e9}t\u{e9}\n  x");
        let x = c.text.find('x').unwrap();
        assert_eq!(c.span(1, 2).col, 2);
        let s = c.span(x, x + 1);
        assert_eq!((s.line, s.col), (3, 3));
        let t = c.text.find('t').unwrap();
        let mut c = Cursor::new(c.text);
        assert_eq!(c.span(t, t).col, 2);
    }

    #[test]
    fn skips_nested_comments_and_reports_unclosed_ones() {
        let mut c = Cursor::new("  /* a /* b */ c */ // d\n x");
        c.skip_ws().unwrap();
        assert_eq!(c.peek(), Some(b'x'));
        let mut c = Cursor::new("  /* a /* b */ c ");
        let e = c.skip_ws().unwrap_err();
        assert_eq!((e.at, e.len), (2, 2));
    }

    #[test]
    fn reads_number_tokens_as_ron_writes_them() {
        for (text, len) in [("1.5e-3,", 6), ("-0x1F)", 5), ("1_000u32 ", 8), ("2.0f32]", 6), ("+inf,", 4)] {
            let c = Cursor::new(text);
            assert!(c.at_number(), "{text}");
            assert_eq!(c.number_len(), len, "{text}");
        }
        assert!(!Cursor::new("-x").at_number());
    }
}
