//! A node written back as RON text on one line (`Scale(0.5)`, `"pond"`, `(1, 0, 0, 1)`), for
//! messages that quote a value and for a template argument's text inside a string.

use std::fmt::Write;

use super::tree::{Kind, Node, Piece};

/// The node as RON.
pub fn to_ron(node: &Node) -> String {
    let mut out = String::new();
    write(node, &mut out);
    out
}

fn write(node: &Node, out: &mut String) {
    match &node.kind {
        Kind::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Kind::Number(n) | Kind::Ident(n) => out.push_str(n),
        Kind::Str(s) => {
            let _ = write!(out, "{s:?}");
        }
        Kind::Text(pieces) => {
            out.push('"');
            for p in pieces {
                match p {
                    Piece::Lit(s) => out.push_str(s.escape_debug().to_string().as_str()),
                    Piece::Ref(r) => out.push_str(&r.written()),
                }
            }
            out.push('"');
        }
        Kind::Char(c) => {
            let _ = write!(out, "{c:?}");
        }
        Kind::Bytes(b) => {
            let _ = write!(out, "b\"{}\"", b.escape_ascii());
        }
        Kind::Struct(name, fields) => {
            out.push_str(name.as_deref().unwrap_or(""));
            out.push('(');
            for (i, f) in fields.iter().enumerate() {
                out.push_str(if i > 0 { ", " } else { "" });
                out.push_str(&f.name);
                out.push_str(": ");
                write(&f.value, out);
            }
            out.push(')');
        }
        Kind::Tuple(name, items) => {
            out.push_str(name.as_deref().unwrap_or(""));
            sequence(items, '(', ')', out);
        }
        Kind::List(items) => sequence(items, '[', ']', out),
        Kind::Map(entries) => {
            out.push('{');
            for (i, e) in entries.iter().enumerate() {
                out.push_str(if i > 0 { ", " } else { "" });
                write(&e.key, out);
                out.push_str(": ");
                write(&e.value, out);
            }
            out.push('}');
        }
        Kind::Ref(r) => {
            out.push_str(r.name.as_deref().unwrap_or(""));
            out.push_str(&r.written());
        }
    }
}

fn sequence(items: &[Node], open: char, close: char, out: &mut String) {
    out.push(open);
    for (i, item) in items.iter().enumerate() {
        out.push_str(if i > 0 { ", " } else { "" });
        write(item, out);
    }
    out.push(close);
}

#[cfg(test)]
mod tests {
    use super::super::reader::read;
    use super::*;

    #[test]
    fn writes_values_back() {
        for text in ["Scale(0.5)", "\"pond\"", "(0.45, 0.62, 0.85, 1.0)", "[a, (x: 1, y: \"b\")]", "{\"k\": Some(2)}"] {
            assert_eq!(to_ron(&read(text, false).unwrap().root), text);
        }
        assert_eq!(to_ron(&read("\"${name}_x\"", true).unwrap().root), "\"${name}_x\"");
    }
}
