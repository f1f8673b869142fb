//! The outline of RON text: where a struct's fields, a list's items and a map's entries stand,
//! as byte ranges. Composition cuts sections out of a file (templates, instances, options)
//! and parses them alone, so it needs the extent of a value, which serde does not give.
//! Like the span scanner, it never panics on any text.

use std::ops::Range;

/// One `name: value` of a struct.
#[derive(Clone, Debug)]
pub struct Field {
    /// The field's name.
    pub name: String,
    /// Where the name starts.
    pub name_at: usize,
    /// The value's text.
    pub value: Range<usize>,
}

/// Skips blanks and comments from `pos`.
pub fn skip_ws(src: &[u8], mut pos: usize) -> usize {
    loop {
        match src.get(pos) {
            Some(c) if c.is_ascii_whitespace() => pos += 1,
            Some(b'/') if src.get(pos + 1) == Some(&b'/') => {
                while pos < src.len() && src[pos] != b'\n' {
                    pos += 1;
                }
            }
            Some(b'/') if src.get(pos + 1) == Some(&b'*') => {
                pos += 2;
                let mut nest = 1;
                while nest > 0 && pos < src.len() {
                    if src[pos..].starts_with(b"/*") {
                        nest += 1;
                        pos += 2;
                    } else if src[pos..].starts_with(b"*/") {
                        nest -= 1;
                        pos += 2;
                    } else {
                        pos += 1;
                    }
                }
            }
            _ => return pos,
        }
    }
}

/// The end of the string literal starting at `pos` (a `"`).
pub fn string_end(src: &[u8], mut pos: usize) -> usize {
    pos += 1;
    while let Some(&c) = src.get(pos) {
        pos += 1;
        if c == b'\\' {
            pos += 1;
        } else if c == b'"' {
            break;
        }
    }
    pos.min(src.len())
}

/// The end of the value starting at `pos`: a balanced bracket group, a string, or a token
/// (an identifier followed by its parentheses, a number, a `$` reference).
pub fn value_end(src: &[u8], pos: usize) -> usize {
    let mut pos = skip_ws(src, pos);
    let mut depth = 0usize;
    loop {
        let Some(&c) = src.get(pos) else { return pos };
        match c {
            b'"' => pos = string_end(src, pos),
            b'(' | b'[' | b'{' => {
                depth += 1;
                pos += 1;
            }
            b')' | b']' | b'}' => {
                if depth == 0 {
                    return pos;
                }
                depth -= 1;
                pos += 1;
                if depth == 0 {
                    return pos;
                }
            }
            b',' | b':' if depth == 0 => return pos,
            b'/' if matches!(src.get(pos + 1), Some(b'/') | Some(b'*')) => {
                if depth == 0 {
                    return pos;
                }
                pos = skip_ws(src, pos);
            }
            c if c.is_ascii_whitespace() && depth == 0 => {
                // An identifier may be followed by its parentheses: `Scale (0.5)`.
                let next = skip_ws(src, pos);
                if src.get(next) == Some(&b'(') {
                    pos = next;
                } else {
                    return pos;
                }
            }
            _ => pos += 1,
        }
    }
}

/// Items of the delimited group opening at `open` (`(`, `[` or `{`), each split at top-level
/// commas, blanks trimmed.
fn items(src: &[u8], open: usize) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut pos = open + 1;
    loop {
        pos = skip_ws(src, pos);
        match src.get(pos) {
            None => return out,
            Some(b')' | b']' | b'}') => return out,
            Some(b',') => {
                pos += 1;
                continue;
            }
            _ => {}
        }
        let start = pos;
        // An item is values separated by `:` (a field or a map entry).
        loop {
            let end = value_end(src, pos);
            let end = if end == pos { pos + 1 } else { end };
            pos = skip_ws(src, end);
            if src.get(pos) == Some(&b':') {
                pos += 1;
                continue;
            }
            out.push(start..end.min(src.len()));
            break;
        }
    }
}

/// The fields of the struct whose `(` is at `open`.
pub fn struct_fields(src: &[u8], open: usize) -> Vec<Field> {
    items(src, open)
        .into_iter()
        .filter_map(|r| {
            let n = src[r.start..r.end].iter().take_while(|c| c.is_ascii_alphanumeric() || **c == b'_').count();
            let colon = skip_ws(src, r.start + n);
            (n > 0 && src.get(colon) == Some(&b':')).then(|| Field {
                name: String::from_utf8_lossy(&src[r.start..r.start + n]).into_owned(),
                name_at: r.start,
                value: skip_ws(src, colon + 1)..r.end,
            })
        })
        .collect()
}

/// The items of the list whose `[` is at `open`.
pub fn list_items(src: &[u8], open: usize) -> Vec<Range<usize>> {
    items(src, open)
}

/// The entries of the map whose `{` is at `open`: key text (quotes removed), key range, value.
pub fn map_entries(src: &[u8], open: usize) -> Vec<(String, Range<usize>, Range<usize>)> {
    items(src, open)
        .into_iter()
        .filter_map(|r| {
            let key_end = value_end(src, r.start);
            let colon = skip_ws(src, key_end);
            (src.get(colon) == Some(&b':')).then(|| {
                let key = String::from_utf8_lossy(&src[r.start..key_end]).trim().trim_matches('"').to_owned();
                (key, r.start..key_end, skip_ws(src, colon + 1)..r.end)
            })
        })
        .collect()
}

/// Where the `(` of a top-level struct stands (`Graph(`, after attributes and comments), or
/// of its first group when the value is a bare list or struct.
pub fn top_open(src: &[u8]) -> Option<usize> {
    let mut pos = skip_ws(src, 0);
    while src.get(pos) == Some(&b'#') {
        while pos < src.len() && src[pos] != b']' {
            pos += 1;
        }
        pos = skip_ws(src, pos + 1);
    }
    while pos < src.len() && (src[pos].is_ascii_alphanumeric() || src[pos] == b'_') {
        pos += 1;
    }
    pos = skip_ws(src, pos);
    (src.get(pos) == Some(&b'(')).then_some(pos)
}

/// The opening delimiter at the start of a value range, if it is a group.
pub fn group_open(src: &[u8], value: &Range<usize>) -> Option<usize> {
    let mut pos = value.start;
    while pos < value.end && (src[pos].is_ascii_alphanumeric() || src[pos] == b'_') {
        pos += 1;
    }
    pos = skip_ws(src, pos);
    (pos < value.end && matches!(src[pos], b'(' | b'[' | b'{')).then_some(pos)
}

/// `text` with the bytes of `range` turned to spaces, newlines kept: every other offset, and
/// so every line and column, stays where it was.
pub fn blank(text: &mut [u8], range: Range<usize>) {
    let len = text.len();
    for b in &mut text[range.start.min(len)..range.end.min(len)] {
        if *b != b'\n' {
            *b = b' ';
        }
    }
}

/// The range of a whole field with the comma after it, for blanking.
pub fn field_extent(src: &[u8], field: &Field) -> Range<usize> {
    let after = skip_ws(src, field.value.end);
    let end = if src.get(after) == Some(&b',') { after + 1 } else { field.value.end };
    field.name_at..end
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outlines_nested_values() {
        let text = b"Graph(a: Scale (0.5), b: [(x: \"s,)\"), $y], c: {\"k\": $(p && q), \"m\": 1}, // c\n d: r)";
        let open = top_open(text).unwrap();
        let fields = struct_fields(text, open);
        let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "c", "d"]);
        let at = |r: &Range<usize>| std::str::from_utf8(&text[r.clone()]).unwrap().to_owned();
        assert_eq!(at(&fields[0].value), "Scale (0.5)");
        let list = list_items(text, group_open(text, &fields[1].value).unwrap());
        assert_eq!(list.iter().map(at).collect::<Vec<_>>(), ["(x: \"s,)\")", "$y"]);
        let map = map_entries(text, group_open(text, &fields[2].value).unwrap());
        assert_eq!(map[0].0, "k");
        assert_eq!(at(&map[0].2), "$(p && q)");
        assert_eq!(at(&fields[3].value), "r");
    }
}
