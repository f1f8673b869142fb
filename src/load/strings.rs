//! String-like literals: `"..."` with ron's escapes (and, in graph files, `$name`,
//! `${name}` and `$(expression)` inside), raw strings `r#"..."#`, characters `'c'`, byte
//! strings `b"..."` and byte literals `b'c'` (which ron reads as numbers).

use super::cursor::Cursor;
use super::reader::{ReadError, Why};
use super::tree::{Kind, Piece, RefForm, Reference};

fn syntax(message: &str, at: usize, len: usize) -> ReadError {
    ReadError::new(Why::Syntax(message.into()), at, len)
}

/// The string at the cursor (`"`): plain, or with references when `refs` is on.
pub(super) fn string(c: &mut Cursor<'_>, refs: bool) -> Result<Kind, ReadError> {
    let open = c.pos;
    let close = closing_quote(c.bytes(), open + 1).ok_or_else(|| syntax("expected end of string", open, 1))?;
    let raw = &c.text[open + 1..close];
    let plain = !(raw.contains('\\') || refs && raw.contains('$'));
    let kind = if plain {
        Kind::Str(raw.into())
    } else {
        let pieces = pieces(c, open + 1, close, refs)?;
        match pieces.as_slice() {
            [] => Kind::Str("".into()),
            [Piece::Lit(s)] => Kind::Str(s.as_str().into()),
            _ => Kind::Text(pieces),
        }
    };
    c.pos = close;
    c.advance(1);
    Ok(kind)
}

/// The offset of the `"` that closes a string whose text starts at `from`.
fn closing_quote(b: &[u8], mut from: usize) -> Option<usize> {
    while from < b.len() {
        match b[from] {
            b'\\' => from += 2,
            b'"' => return Some(from),
            _ => from += 1,
        }
    }
    None
}

/// The text from `from` to `to` as literal pieces (escapes resolved) and references.
fn pieces(c: &mut Cursor<'_>, from: usize, to: usize, refs: bool) -> Result<Vec<Piece>, ReadError> {
    let mut out = Vec::new();
    let mut lit = String::new();
    let mut i = from;
    while i < to {
        let rest = &c.text[i..to];
        let Some(next) = rest.find(|ch| ch == '\\' || (refs && ch == '$')) else {
            lit.push_str(rest);
            break;
        };
        lit.push_str(&rest[..next]);
        i += next;
        if c.bytes()[i] == b'\\' {
            i = escape(c.text, i, &mut lit, false)?;
            continue;
        }
        if !lit.is_empty() {
            out.push(Piece::Lit(std::mem::take(&mut lit)));
        }
        let (reference, end) = reference(c, i, to);
        out.push(Piece::Ref(reference));
        i = end;
    }
    if !lit.is_empty() {
        out.push(Piece::Lit(lit));
    }
    Ok(out)
}

/// The reference at `at` (a `$`), with the text ending at `to`: what it is and where it ends.
/// A malformed one is kept as [`RefForm::Bad`] with its message, for composition to report.
pub(super) fn reference(c: &mut Cursor<'_>, at: usize, to: usize) -> (Reference, usize) {
    let text = &c.text[at..to];
    let bad = |c: &mut Cursor<'_>, message: &str, len: usize| {
        let span = c.span(at, at + len);
        (Reference { form: RefForm::Bad, text: message.into(), span, name: None }, at + len)
    };
    let (form, inner, end) = match text.as_bytes().get(1) {
        Some(b'(') => match balanced(&text[1..]) {
            Some(close) => (RefForm::Expr, &text[2..close + 1], close + 2),
            None => return bad(c, "`$(` without its closing `)`", text.len()),
        },
        Some(b'{') => match text.find('}') {
            Some(close) => (RefForm::Braced, &text[2..close], close + 1),
            None => return bad(c, "`${` without its closing `}`", 2),
        },
        _ => {
            let n = text[1..].bytes().take_while(|b| b.is_ascii_alphanumeric() || *b == b'_').count();
            if n == 0 {
                return bad(c, "`$` must be followed by a name, `{name}` or `(expression)`", 1);
            }
            (RefForm::Name, &text[1..1 + n], 1 + n)
        }
    };
    let span = c.span(at, at + end);
    (Reference { form, text: inner.into(), span, name: None }, at + end)
}

/// The offset of the `)` matching the `(` that `text` starts with.
fn balanced(text: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (i, b) in text.bytes().enumerate() {
        match b {
            b'(' => depth += 1,
            b')' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

/// Resolves the escape at `at` (a `\`) into `out`; returns the offset after it. A `\` before
/// a line break continues the string on the next line, leading blanks skipped.
fn escape(text: &str, at: usize, out: &mut String, is_char: bool) -> Result<usize, ReadError> {
    let b = text.as_bytes();
    let fail = |message: &str| syntax(message, at, 2);
    let Some(&e) = b.get(at + 1) else { return Err(fail("unknown escape character")) };
    let simple = match e {
        b'\'' => Some('\''),
        b'"' => Some('"'),
        b'\\' => Some('\\'),
        b'n' => Some('\n'),
        b'r' => Some('\r'),
        b't' => Some('\t'),
        b'0' => Some('\0'),
        _ => None,
    };
    if let Some(ch) = simple {
        out.push(ch);
        return Ok(at + 2);
    }
    match e {
        b'\n' | b'\r' if !is_char && (e == b'\n' || b.get(at + 2) == Some(&b'\n')) => {
            let i = at + 2 + usize::from(e == b'\r');
            Ok(i + b[i..].iter().take_while(|c| matches!(c, b' ' | b'\t' | b'\n' | b'\r')).count())
        }
        b'x' => byte_escapes(text, at, out, is_char),
        b'u' => {
            let rest = &text[at + 2..];
            let body = rest.strip_prefix('{').ok_or_else(|| fail("missing { in Unicode escape"))?;
            let digits = body.bytes().take_while(|d| d.is_ascii_hexdigit()).count().min(6);
            if digits == 0 {
                return Err(fail("expected 1-6 digits, got 0 digits in Unicode escape"));
            }
            if body.as_bytes().get(digits) != Some(&b'}') {
                return Err(fail("no } at the end of Unicode escape"));
            }
            let value = u32::from_str_radix(&body[..digits], 16).unwrap_or(u32::MAX);
            out.push(char::from_u32(value).ok_or_else(|| fail("not a valid Unicode-escaped character"))?);
            Ok(at + 2 + 1 + digits + 1)
        }
        _ => Err(fail("unknown escape character")),
    }
}

/// `\xHH`, and the further `\xHH` a character of more than one UTF-8 byte needs.
fn byte_escapes(text: &str, at: usize, out: &mut String, is_char: bool) -> Result<usize, ReadError> {
    let fail = |message: &str| syntax(message, at, 2);
    let hex = |i: usize| {
        text.get(i..i + 2).and_then(|h| u8::from_str_radix(h, 16).ok()).ok_or_else(|| fail("non-hex digit found"))
    };
    let mut bytes = vec![hex(at + 2)?];
    let mut end = at + 4;
    loop {
        if let Ok(s) = std::str::from_utf8(&bytes) {
            out.push_str(s);
            return Ok(end);
        }
        if is_char || bytes.len() == 4 || !text[end..].starts_with("\\x") {
            return Err(fail("not a valid byte-escaped Unicode character"));
        }
        bytes.push(hex(end + 2)?);
        end += 4;
    }
}

/// A raw string at the cursor (`r"..."`, `r#"..."#`).
pub(super) fn raw_string(c: &mut Cursor<'_>) -> Result<Kind, ReadError> {
    let open = c.pos;
    let hashes = c.rest()[1..].bytes().take_while(|b| *b == b'#').count();
    let body = open + 1 + hashes;
    if c.bytes().get(body) != Some(&b'"') {
        return Err(syntax("expected string", open, 1));
    }
    let ending = format!("\"{}", "#".repeat(hashes));
    let close = c.text[body + 1..].find(&ending).ok_or_else(|| syntax("expected end of string", open, 1))?;
    let text = &c.text[body + 1..body + 1 + close];
    c.pos = body + 1 + close;
    c.advance(ending.len());
    Ok(Kind::Str(text.into()))
}

/// A character at the cursor (`'c'`, `'\n'`).
pub(super) fn char_literal(c: &mut Cursor<'_>) -> Result<Kind, ReadError> {
    let open = c.pos;
    let mut out = String::new();
    let after = match c.text[open + 1..].chars().next() {
        Some('\\') => escape(c.text, open + 1, &mut out, true)?,
        Some(ch) => {
            out.push(ch);
            open + 1 + ch.len_utf8()
        }
        None => return Err(ReadError::new(Why::Eof, c.last_end, 1)),
    };
    if c.bytes().get(after) != Some(&b'\'') {
        return Err(syntax("expected char", open, 1));
    }
    c.pos = after;
    c.advance(1);
    Ok(Kind::Char(out.chars().next().unwrap_or('\0')))
}

/// A byte string (`b"..."`, `br"..."`) or a byte literal (`b'c'`, a number) at the cursor.
pub(super) fn bytes_literal(c: &mut Cursor<'_>) -> Result<Kind, ReadError> {
    let open = c.pos;
    c.pos += 1;
    let kind = match c.peek() {
        Some(b'\'') => match char_literal(c)? {
            Kind::Char(ch) if ch.is_ascii() => Kind::Number((ch as u8).to_string().into()),
            _ => return Err(syntax("expected byte literal", open, 1)),
        },
        Some(b'r') => raw_string(c)?,
        _ => string(c, false)?,
    };
    Ok(match kind {
        Kind::Str(s) => Kind::Bytes(s.as_bytes().into()),
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, refs: bool) -> Result<Kind, ReadError> {
        let mut c = Cursor::new(text);
        match text.as_bytes()[0] {
            b'r' => raw_string(&mut c),
            b'\'' => char_literal(&mut c),
            b'b' => bytes_literal(&mut c),
            _ => string(&mut c, refs),
        }
    }

    fn plain(text: &str) -> String {
        match read(text, false).unwrap() {
            Kind::Str(s) => s.into(),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn resolves_escapes() {
        assert_eq!(plain(r#""a\"b\\c\n\t\0""#), "a\"b\\c\n\t\0");
        assert_eq!(plain(r#""\u{e9}\x41\xC3\xA9""#), "\u{e9}A\u{e9}");
        assert_eq!(plain("\"one \\\n    two\""), "one two");
        assert_eq!(plain(r##"r#"a "quoted" \n"#"##), "a \"quoted\" \\n");
        assert!(read(r#""\q""#, false).is_err());
        assert!(read(r#""\u{110000}""#, false).is_err());
        assert!(read("\"open", false).is_err());
    }

    #[test]
    fn chars_and_bytes() {
        assert!(matches!(read("'x'", false), Ok(Kind::Char('x'))));
        assert!(matches!(read(r"'\n'", false), Ok(Kind::Char('\n'))));
        assert!(matches!(read("b'a'", false), Ok(Kind::Number(n)) if &*n == "97"));
        assert!(matches!(read("b\"ab\"", false), Ok(Kind::Bytes(b)) if &*b == b"ab"));
        assert!(read("'xy'", false).is_err());
    }

    #[test]
    fn finds_references_in_strings() {
        let Kind::Text(p) = read(r#""${name}_depth $x $(a ? 'b' : 'c')""#, true).unwrap() else { panic!() };
        let forms: Vec<_> = p
            .iter()
            .map(|p| match p {
                Piece::Lit(s) => format!("lit {s}"),
                Piece::Ref(r) => format!("{:?} {}", r.form, r.text),
            })
            .collect();
        assert_eq!(forms, ["Braced name", "lit _depth ", "Name x", "lit  ", "Expr a ? 'b' : 'c'"]);
        // Off, `$` is a character like any other.
        assert!(matches!(read(r#""$x""#, false), Ok(Kind::Str(s)) if &*s == "$x"));
        let Kind::Text(p) = read(r#""a $ b""#, true).unwrap() else { panic!() };
        assert!(matches!(&p[1], Piece::Ref(r) if r.form == RefForm::Bad && r.span.start == 3));
    }
}
