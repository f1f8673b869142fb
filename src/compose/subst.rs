//! `$name`, `${name}` and `$(expression)` replaced on the tree. In a value position a
//! reference becomes the value's node (`"pond"`, `0.5`, `Scale(0.5)`), standing where the
//! reference was written and noting what it named; inside a string it becomes the value's
//! plain text (`"${name}_depth"` is `"pond_depth"`); `${name}` in a value position is its
//! text read as RON (a format's name from a choice option); `Clear$clear` gives the tuple
//! the name before it. Errors are collected, one per reference.

use std::sync::Arc;

use crate::diag::Code;
use crate::load::print::to_ron;
use crate::load::reader::read;
use crate::load::tree::{Entry, Field, Kind, Node, Note, Piece, RefForm, Reference, Span};

/// What a reference stands for.
pub(super) enum Put {
    /// A value, for a value position.
    Value(Node),
    /// Plain text: inside a string, or read as RON in a value position.
    Text(String),
}

/// What a reference stands for in a value position (`false`) or inside a string (`true`),
/// with what it named, or the error's code and message.
pub(super) type Resolve<'a> = dyn FnMut(&Reference, bool) -> Result<(Put, String), (Code, String)> + 'a;

/// A reference that could not be replaced: where it was written, and why.
#[derive(Clone, Debug)]
pub(super) struct SubstError {
    /// The reference.
    pub span: Span,
    /// Its code.
    pub code: Code,
    /// What is wrong.
    pub message: String,
}

/// `node` with every reference replaced; the fields of its struct named in `skip` left out
/// (sections composition reads itself). A reference that fails stays as it was.
pub(super) fn substitute(node: &Node, skip: &[&str], resolve: &mut Resolve<'_>, errors: &mut Vec<SubstError>) -> Node {
    match &node.kind {
        Kind::Struct(name, fields) if !skip.is_empty() => {
            let kept = fields.iter().filter(|f| !skip.contains(&&*f.name));
            let fields = kept.map(|f| field(f, resolve, errors)).collect();
            Node { span: node.span, kind: Kind::Struct(name.clone(), fields), note: node.note.clone() }
        }
        _ => walk(node, resolve, errors),
    }
}

fn field(f: &Field, resolve: &mut Resolve<'_>, errors: &mut Vec<SubstError>) -> Field {
    Field { name: f.name.clone(), name_span: f.name_span, value: walk(&f.value, resolve, errors) }
}

fn walk(node: &Node, resolve: &mut Resolve<'_>, errors: &mut Vec<SubstError>) -> Node {
    let kind = match &node.kind {
        Kind::Ref(r) => return reference(node, r, resolve, errors),
        Kind::Text(pieces) => Kind::Str(text(pieces, resolve, errors).into()),
        Kind::Struct(name, fields) => {
            Kind::Struct(name.clone(), fields.iter().map(|f| field(f, resolve, errors)).collect())
        }
        Kind::Tuple(name, items) => Kind::Tuple(name.clone(), items.iter().map(|n| walk(n, resolve, errors)).collect()),
        Kind::List(items) => Kind::List(items.iter().map(|n| walk(n, resolve, errors)).collect()),
        Kind::Map(entries) => Kind::Map(
            entries
                .iter()
                .map(|e| Entry { key: walk(&e.key, resolve, errors), value: walk(&e.value, resolve, errors) })
                .collect(),
        ),
        other => other.clone(),
    };
    Node { span: node.span, kind, note: node.note.clone() }
}

fn bad(r: &Reference) -> SubstError {
    SubstError { span: r.span, code: Code::ExpressionSyntax, message: r.text.to_string() }
}

/// A reference in a value position: the value's node where the reference stands.
fn reference(node: &Node, r: &Reference, resolve: &mut Resolve<'_>, errors: &mut Vec<SubstError>) -> Node {
    if r.form == RefForm::Bad {
        errors.push(bad(r));
        return node.clone();
    }
    let (put, from) = match resolve(r, false) {
        Ok(p) => p,
        Err((code, message)) => {
            errors.push(SubstError { span: r.span, code, message });
            return node.clone();
        }
    };
    let mut value = match put {
        Put::Value(v) => v,
        Put::Text(t) => match read(&t, false) {
            Ok(read) => read.root,
            Err(_) => {
                let message = format!("`{}` stands for `{t}` here, which is not a RON value", r.written());
                errors.push(SubstError { span: r.span, code: Code::Syntax, message });
                return node.clone();
            }
        },
    };
    if let Some(name) = &r.name {
        value.kind = match value.kind {
            Kind::Tuple(None, items) => Kind::Tuple(Some(name.clone()), items),
            Kind::Struct(None, fields) => Kind::Struct(Some(name.clone()), fields),
            _ => {
                let message = format!(
                    "`{}` after `{name}` must stand for a tuple or a struct, not `{}`",
                    r.written(),
                    to_ron(&value)
                );
                errors.push(SubstError { span: r.span, code: Code::WrongType, message });
                return node.clone();
            }
        };
    }
    // Inside, errors point at the reference; the value as a whole also covers a name before it.
    value.put_at(r.span);
    value.span = node.span;
    value.note = Some(Note::Put(Arc::from(from)));
    value
}

/// A string's pieces joined, each reference replaced by its plain text.
fn text(pieces: &[Piece], resolve: &mut Resolve<'_>, errors: &mut Vec<SubstError>) -> String {
    let mut out = String::new();
    for p in pieces {
        match p {
            Piece::Lit(s) => out.push_str(s),
            Piece::Ref(r) if r.form == RefForm::Bad => errors.push(bad(r)),
            Piece::Ref(r) => match resolve(r, true) {
                Ok((Put::Text(t), _)) => out.push_str(&t),
                Ok((Put::Value(v), _)) => out.push_str(&to_ron(&v)),
                Err((code, message)) => errors.push(SubstError { span: r.span, code, message }),
            },
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn subst(text: &str) -> (String, Vec<SubstError>) {
        let root = read(text, true).unwrap().root;
        let mut resolve = |r: &Reference, in_string: bool| -> Result<(Put, String), (Code, String)> {
            match (&*r.text, in_string) {
                ("x", false) => Ok((Put::Value(read("\"long\"", false).unwrap().root), "x".into())),
                ("x", true) => Ok((Put::Text("long".into()), "x".into())),
                ("c", _) => Ok((Put::Value(read("(1, 2)", false).unwrap().root), "c".into())),
                ("f", _) => Ok((Put::Text("Rgba8Unorm".into()), "f".into())),
                (other, _) => Err((Code::UnknownOption, format!("no {other}"))),
            }
        };
        let mut errors = Vec::new();
        let node = substitute(&root, &["skip"], &mut resolve, &mut errors);
        (to_ron(&node), errors)
    }

    #[test]
    fn replaces_values_texts_and_named_tuples() {
        let (text, errors) = subst(
            r#"(a: $x, b: "${x}_d", c: Clear$c, d: ${f}, skip: $nope, // $not
 e: 7)"#,
        );
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(text, r#"(a: "long", b: "long_d", c: Clear(1, 2), d: Rgba8Unorm, e: 7)"#);
    }

    #[test]
    fn errors_point_at_the_reference() {
        let (_, errors) = subst("(a: 1, b: $nope, c: \"$ \")");
        assert_eq!(errors.len(), 2);
        assert_eq!((errors[0].span.start, errors[0].span.end), (10, 15));
        assert_eq!(errors[1].code, Code::ExpressionSyntax);
    }
}
