//! `deserialize_any`: a node read without a type, as untagged enums (`ParamValue`, an
//! option's `Value`) read it through serde's buffered content. As in ron, a bare word is
//! its text, a number is an integer unless float characters reach further, `None` and
//! `Some(...)` are options and `()` is the unit.

use serde::de::{self, DeserializeSeed, Visitor};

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
        // A named value is an enum to serde's content: a map from the name to the value.
        Kind::Struct(Some(name), _) | Kind::Tuple(Some(name), _) => {
            v.visit_map(Named { name: Some(name), value: De { newtype: true, ..d } })
        }
        Kind::Struct(_, fields) => Fields::visit(d, fields, v),
        Kind::Tuple(_, items) | Kind::List(items) => Items::visit(d, items, v),
        Kind::Map(entries) => Entries::visit(d, entries, v),
        Kind::Ref(_) => Err(DeError::syntax("unexpected char '$'")),
    }
    .map_err(here)
}

/// `Name(...)` as a map of one entry, the name to what the parentheses hold.
struct Named<'a> {
    name: Option<&'a str>,
    value: De<'a>,
}

impl<'de> de::MapAccess<'de> for Named<'de> {
    type Error = DeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, DeError> {
        match self.name.take() {
            Some(name) => seed.deserialize(de::value::BorrowedStrDeserializer::<DeError>::new(name)).map(Some),
            None => Ok(None),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        seed.deserialize(self.value)
    }
}
