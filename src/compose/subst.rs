//! `$name`, `${name}` and `$(expression)` replaced in RON text, with a map from the new text's
//! offsets back to the written ones, so that a parse error in the result points at what the
//! user wrote.
//!
//! In a value position a reference becomes RON (`"pond"`, `0.5`, `Scale(0.5)`); inside a
//! string it becomes the plain text (`"${name}_depth"` is `"pond_depth"`). Comments are left
//! alone.

use std::ops::Range;

use crate::diag::Code;

/// What a reference stands for: `Ok(text)` to put in its place, or the error's code and message.
pub type Lookup<'a> = dyn FnMut(Reference<'_>) -> Result<String, (Code, String)> + 'a;

/// One reference in the text.
#[derive(Clone, Copy, Debug)]
pub struct Reference<'t> {
    /// The name, or the expression's text.
    pub text: &'t str,
    /// Whether it is `$( )`.
    pub is_expr: bool,
    /// Whether it stands inside a string literal.
    pub in_string: bool,
    /// Whether it is written `${name}`: plain text even in a value position (a format's
    /// name from a choice option).
    pub braced: bool,
    /// Where the reference's text (`text`) starts in the original.
    pub at: usize,
}

/// A substitution error: where in the original text, and the message.
#[derive(Clone, Debug)]
pub struct SubstError {
    /// The reference's range in the original text.
    pub at: Range<usize>,
    /// What is wrong.
    pub message: String,
    /// Its code.
    pub code: Code,
}

/// The text after substitution and the way back.
#[derive(Clone, Debug, Default)]
pub struct Substituted {
    /// The new text.
    pub text: String,
    /// `(new offset, old offset, old length, new length)` of each replaced reference, in order.
    pieces: Vec<(usize, usize, usize, usize)>,
    /// The step this one was applied after: offsets map back through it too.
    before: Option<Box<Substituted>>,
}

impl Substituted {
    /// `text` with `insert` put at each of the offsets `at` (increasing).
    pub fn with_insertions(text: &str, at: &[usize], insert: &str) -> Substituted {
        let mut out =
            Substituted { text: String::with_capacity(text.len() + at.len() * insert.len()), ..Default::default() };
        let mut copied = 0;
        for &a in at {
            out.text.push_str(&text[copied..a]);
            out.pieces.push((out.text.len(), a, 0, insert.len()));
            out.text.push_str(insert);
            copied = a;
        }
        out.text.push_str(&text[copied..]);
        out
    }

    /// This step, applied to `before`'s text, mapped back through `before` too.
    pub fn after(mut self, before: Substituted) -> Substituted {
        self.before = Some(Box::new(before));
        self
    }

    /// The original offset of an offset in the new text.
    pub fn original(&self, offset: usize) -> usize {
        let here = self.own_original(offset);
        self.before.as_ref().map_or(here, |b| b.original(here))
    }

    fn own_original(&self, offset: usize) -> usize {
        let mut shift: isize = 0;
        for &(new_at, old_at, old_len, new_len) in &self.pieces {
            if offset < new_at {
                break;
            }
            if offset < new_at + new_len {
                return old_at;
            }
            shift = (old_at + old_len) as isize - (new_at + new_len) as isize;
        }
        (offset as isize + shift).max(0) as usize
    }

    /// Whether anything was replaced.
    pub fn changed(&self) -> bool {
        !self.pieces.is_empty() || self.before.as_ref().is_some_and(|b| b.changed())
    }
}

/// `text` with the inside of every `$( )` and `${ }` turned to `_`, at the same offsets: the
/// span scanner then reads each reference as one token.
pub fn mask(text: &str) -> String {
    if !text.contains('$') {
        return text.to_owned();
    }
    let mut bytes = text.as_bytes().to_vec();
    let mut i = 0;
    while i + 1 < bytes.len() {
        let close = match (bytes[i], bytes[i + 1]) {
            (b'$', b'(') => b')',
            (b'$', b'{') => b'}',
            _ => {
                i += 1;
                continue;
            }
        };
        let mut depth = 0;
        let mut j = i + 1;
        while j < bytes.len() {
            let c = bytes[j];
            if c == bytes[i + 1] {
                depth += 1;
            } else if c == close {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            j += 1;
        }
        for b in &mut bytes[i + 1..(j + 1).min(text.len())] {
            if b.is_ascii() && *b != b'\n' {
                *b = b'_';
            }
        }
        i = j + 1;
    }
    String::from_utf8(bytes).unwrap_or_else(|_| text.to_owned())
}

/// Replaces every reference of `text` through `lookup`. Errors are collected, one per
/// reference.
pub fn substitute(text: &str, lookup: &mut Lookup<'_>) -> Result<Substituted, Vec<SubstError>> {
    let src = text.as_bytes();
    if !src.contains(&b'$') {
        return Ok(Substituted { text: text.to_owned(), ..Default::default() });
    }
    let mut out = Substituted { text: String::with_capacity(text.len()), ..Default::default() };
    let mut errors = Vec::new();
    let mut copied = 0;
    let mut pos = 0;
    let mut in_string = false;
    while pos < src.len() {
        let c = src[pos];
        if in_string {
            match c {
                b'\\' => {
                    pos += 2;
                    continue;
                }
                b'"' => in_string = false,
                _ => {}
            }
        } else {
            match c {
                b'"' => in_string = true,
                b'/' if matches!(src.get(pos + 1), Some(b'/') | Some(b'*')) => {
                    pos = super::skim::skip_ws(src, pos);
                    continue;
                }
                _ => {}
            }
        }
        if c != b'$' {
            pos += 1;
            continue;
        }
        let braced = src.get(pos + 1) == Some(&b'{');
        let (inner, end, is_expr) = match src.get(pos + 1) {
            Some(b'(') => {
                let mut depth = 0;
                let mut e = pos + 1;
                while e < src.len() {
                    match src[e] {
                        b'(' => depth += 1,
                        b')' => {
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                    e += 1;
                }
                if e >= src.len() {
                    errors.push(SubstError {
                        at: pos..src.len(),
                        message: "`$(` without its closing `)`".into(),
                        code: Code::ExpressionSyntax,
                    });
                    break;
                }
                (pos + 2..e, e + 1, true)
            }
            Some(b'{') => match text[pos..].find('}') {
                Some(close) => (pos + 2..pos + close, pos + close + 1, false),
                None => {
                    errors.push(SubstError {
                        at: pos..pos + 2,
                        message: "`${` without its closing `}`".into(),
                        code: Code::ExpressionSyntax,
                    });
                    break;
                }
            },
            _ => {
                let n = src[pos + 1..].iter().take_while(|c| c.is_ascii_alphanumeric() || **c == b'_').count();
                if n == 0 {
                    errors.push(SubstError {
                        at: pos..pos + 1,
                        message: "`$` must be followed by a name, `{name}` or `(expression)`".into(),
                        code: Code::ExpressionSyntax,
                    });
                    pos += 1;
                    continue;
                }
                (pos + 1..pos + 1 + n, pos + 1 + n, false)
            }
        };
        let reference = Reference { text: &text[inner.clone()], is_expr, in_string, braced, at: inner.start };
        match lookup(reference) {
            Ok(new) => {
                out.text.push_str(&text[copied..pos]);
                out.pieces.push((out.text.len(), pos, end - pos, new.len()));
                out.text.push_str(&new);
                copied = end;
            }
            Err((code, message)) => errors.push(SubstError { at: pos..end, message, code }),
        }
        pos = end;
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    out.text.push_str(&text[copied..]);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_and_maps_back() {
        let text = r#"(a: $x, b: "${x}_d", c: $(x + 1), // $not
 d: 7)"#;
        let mut look = |r: Reference<'_>| -> Result<String, (Code, String)> {
            Ok(match (r.text, r.in_string) {
                ("x", false) => "\"long\"".into(),
                ("x", true) => "long".into(),
                (_, _) => "2".into(),
            })
        };
        let s = substitute(text, &mut look).unwrap();
        assert_eq!(s.text, "(a: \"long\", b: \"long_d\", c: 2, // $not\n d: 7)");
        let d_new = s.text.find("d:").unwrap();
        assert_eq!(s.original(d_new), text.find("d:").unwrap());
        let a_new = s.text.find("\"long\"").unwrap() + 2;
        assert_eq!(s.original(a_new), text.find("$x").unwrap());
    }

    #[test]
    fn errors_point_at_the_reference() {
        let mut look = |r: Reference<'_>| -> Result<String, (Code, String)> {
            Err((Code::UnknownOption, format!("no {}", r.text)))
        };
        let e = substitute("(a: 1, b: $nope)", &mut look).unwrap_err();
        assert_eq!(e[0].at, 10..15);
    }
}
