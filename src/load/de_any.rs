//! `deserialize_any`: a node read without a type, as untagged enums (`ParamValue`, an
//! option's `Value`) read it through serde's buffered content. As in ron, a bare word is
//! its text, a number is an integer unless float characters reach further, `None` and
//! `Some(...)` are options and `()` is the unit.

use serde::de::Visitor;

use super::de::{literal, number_error, start, unresolved, De};
use super::de_access::{Entries, Fields, Items};
use super::de_error::DeError;
use super::number::{self, Any};
use super::tree::Kind;

/// Reads `d` as whatever it is.
pub(super) fn any<'de, V: Visitor<'de>>(d: De<'de>, v: V) -> Result<V::Value, DeError> {
    unresolved(d.node)?;
    if d.newtype {
        // Inside a newtype's parentheses: fields, several values, or the one value.
        return match &d.node.kind {
            Kind::Struct(_, fields) => Fields::visit(d, fields, v),
            Kind::Tuple(_, items) if items.len() == 1 => any(d.at(&items[0]), v),
            Kind::Tuple(_, items) => Items::visit(d, items, v),
            _ => any(d.at(d.node), v),
        };
    }
    let here = |e: DeError| e.or_at(start(d.node));
    match &d.node.kind {
        Kind::Bool(b) => v.visit_bool(*b),
        Kind::Number(text) => match number::any(text).map_err(|e| number_error(e, d.node))? {
            Any::Unsigned(u) => v.visit_u64(u),
            Any::Signed(i) => v.visit_i64(i),
            Any::Float(f) => v.visit_f64(f),
        },
        Kind::Str(s) => v.visit_borrowed_str(s),
        Kind::Text(pieces) => v.visit_string(literal(pieces)),
        Kind::Char(c) => v.visit_char(*c),
        Kind::Bytes(b) => v.visit_borrowed_bytes(b),
        Kind::Ident(n) => match &**n {
            "None" => v.visit_none(),
            "inf" | "inff32" | "inff64" => v.visit_f64(f64::INFINITY),
            "NaN" | "NaNf32" | "NaNf64" => v.visit_f64(f64::NAN),
            _ => v.visit_borrowed_str(n),
        },
        Kind::Struct(Some(n), _) | Kind::Tuple(Some(n), _) if &**n == "Some" => v.visit_some(De { newtype: true, ..d }),
        Kind::Tuple(None, items) if items.is_empty() => v.visit_unit(),
        Kind::Struct(_, fields) => Fields::visit(d, fields, v),
        Kind::Tuple(_, items) | Kind::List(items) => Items::visit(d, items, v),
        Kind::Map(entries) => Entries::visit(d, entries, v),
        Kind::Ref(_) => Err(DeError::syntax("unexpected char '$'")),
    }
    .map_err(here)
}
