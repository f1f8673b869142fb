//! serde's `Deserializer` over a [`Node`]: the description types read a tree as they read
//! RON text through ron, with the two extensions the files are read with (a newtype
//! variant's value written without its own parentheses, `Render(name: ...)`; `Some`
//! implied, `view: (layer: 1)`), and every error placed at the node it is about, in ron's
//! words (see [`super::de_error`]).

use serde::de::{self, DeserializeOwned, Visitor};

use super::de_access::{Entries, Fields, Items, Variant};
use super::de_error::DeError;
use super::number;
use super::tree::{Kind, Node, Piece};

/// Reads a `T` from `node`; `explicit` asks every struct for its name.
pub fn from_node<T: DeserializeOwned>(node: &Node, explicit: bool) -> Result<T, DeError> {
    T::deserialize(De::new(node, explicit))
}

/// Reads a `T` from the struct `node` as if the fields named in `skip` were not there (a
/// graph file's composition sections, a template's head).
pub fn from_node_skipping<T: DeserializeOwned>(
    node: &Node,
    explicit: bool,
    skip: &'static [&'static str],
) -> Result<T, DeError> {
    T::deserialize(De { skip, ..De::new(node, explicit) })
}

/// One node seen as the value of some type.
#[derive(Clone, Copy)]
pub(super) struct De<'a> {
    pub node: &'a Node,
    /// Inside a newtype variant or `Some(...)`: the node's parentheses are the value's own
    /// (`Render(name: "a")` is the variant `Render` of a struct written `(name: "a")`).
    pub newtype: bool,
    /// Every struct must be written with its name.
    pub explicit: bool,
    /// Fields of this node's struct that are not the value's (and not its children's).
    pub skip: &'static [&'static str],
}

/// Where a message about `node` points: its first byte.
pub(super) fn start(node: &Node) -> (usize, usize) {
    (node.span.start as usize, 1)
}

/// A string with references, as written (where nothing replaced them, they are text).
pub(super) fn literal(pieces: &[Piece]) -> String {
    pieces
        .iter()
        .map(|p| match p {
            Piece::Lit(s) => s.clone(),
            Piece::Ref(r) => r.written(),
        })
        .collect()
}

impl<'a> De<'a> {
    pub fn new(node: &'a Node, explicit: bool) -> De<'a> {
        De { node, newtype: false, explicit, skip: &[] }
    }

    pub fn at(self, node: &'a Node) -> De<'a> {
        De { node, newtype: false, explicit: self.explicit, skip: &[] }
    }

    fn wrong(&self, message: &str) -> DeError {
        DeError::wrong(message).or_at(start(self.node))
    }

    /// A struct written with another struct's name: the name is underlined.
    fn other_name(&self, expected: &str, found: &str) -> DeError {
        let message = format!("expected struct `{expected}` but found `{found}`");
        DeError::wrong(message).or_at((self.node.span.start as usize, found.len()))
    }

    /// The value inside a newtype's parentheses, where a plain value (a string, a number,
    /// an enum) is asked for: it must be the only one there.
    fn inner(self) -> Result<De<'a>, DeError> {
        unresolved(self.node)?;
        if !self.newtype {
            return Ok(self);
        }
        match &self.node.kind {
            Kind::Tuple(_, items) if items.len() == 1 => Ok(self.at(&items[0])),
            Kind::Tuple(_, items) if items.len() > 1 => {
                Err(DeError::syntax("expected closing `)`").or_at(start(&items[1])))
            }
            _ => Ok(self.at(self.node)),
        }
    }

    fn integer(self, bits: u32, signed: bool) -> Result<i128, DeError> {
        let d = self.inner()?;
        match &d.node.kind {
            Kind::Number(text) => number::integer(text, bits, signed).map_err(|e| number_error(e, d.node)),
            _ => Err(d.wrong("expected integer")),
        }
    }

    fn float<T: number::Float>(self) -> Result<T, DeError> {
        let d = self.inner()?;
        match &d.node.kind {
            Kind::Number(text) | Kind::Ident(text) => number::float(text).map_err(|e| number_error(e, d.node)),
            _ => Err(d.wrong("expected float")),
        }
    }

    /// A struct's fields: `Name(field: ...)` (the name checked against `name`), `(...)`, or
    /// `Name()`; inside a newtype, the node's own.
    fn struct_fields(self, name: &'static str) -> Result<&'a [super::tree::Field], DeError> {
        unresolved(self.node)?;
        let named_like = |found: &str| {
            if found != name && !name.is_empty() {
                Err(self.other_name(name, found))
            } else {
                Ok(())
            }
        };
        match &self.node.kind {
            Kind::Struct(found, fields) => {
                match (found, self.newtype) {
                    (Some(found), false) => named_like(found)?,
                    (None, false) if self.explicit => {
                        return Err(
                            self.wrong(&format!("expected the explicit struct name `{name}`, but none was found"))
                        )
                    }
                    _ => {}
                }
                Ok(fields)
            }
            Kind::Tuple(found, items) if items.is_empty() => {
                if let (Some(found), false) = (found, self.newtype) {
                    named_like(found)?;
                }
                Ok(&[])
            }
            Kind::Tuple(_, items) => Err(DeError::syntax("expected identifier").or_at(start(&items[0]))),
            Kind::Ident(found) if !self.newtype => {
                named_like(found)?;
                Err(self.wrong(&format!("expected opening `(` for struct `{name}`")))
            }
            _ if name.is_empty() => Err(self.wrong("expected opening `(`")),
            _ => Err(self.wrong(&format!("expected opening `(` for struct `{name}`"))),
        }
    }

    /// A tuple's values: `(a, b)`, or `Name(a, b)` where `name` is given; inside a newtype,
    /// the node's own.
    fn tuple_items(self, name: Option<&'static str>) -> Result<&'a [Node], DeError> {
        unresolved(self.node)?;
        let expected = || match name {
            Some(n) if !n.is_empty() => format!("expected opening `(` for struct `{n}`"),
            _ => "expected opening `(`".to_owned(),
        };
        match &self.node.kind {
            Kind::Tuple(_, items) if self.newtype => Ok(items),
            Kind::Tuple(None, items) => Ok(items),
            Kind::Tuple(Some(found), items) => match name {
                Some(n) if n == &**found || n.is_empty() => Ok(items),
                Some(n) => Err(self.other_name(n, found)),
                None => Err(self.wrong(&expected())),
            },
            // ron reads `field` as a value and then finds no comma.
            Kind::Struct(_, fields) => {
                let at = fields.first().map_or(start(self.node), |f| (f.name_span.end as usize, 1));
                Err(DeError::syntax("expected comma").or_at(at))
            }
            _ => Err(self.wrong(&expected())),
        }
    }
}

/// A `$` reference where nothing replaced it (a section composition reads as it is written,
/// or a file that is not a graph): the character ron would stop at.
pub(super) fn unresolved(node: &Node) -> Result<(), DeError> {
    match node.kind {
        Kind::Ref(_) => Err(DeError::syntax("unexpected char '$'").or_at(start(node))),
        _ => Ok(()),
    }
}

pub(super) fn number_error(e: number::NumberError, node: &Node) -> DeError {
    let syntax = e.0.starts_with("invalid digit") || e.0.starts_with("unexpected");
    let e = if syntax { DeError::syntax(e.0) } else { DeError::wrong(e.0) };
    e.or_at(start(node))
}

macro_rules! integers {
    ($($method:ident $visit:ident $ty:ty, $bits:expr, $signed:expr;)*) => {$(
        fn $method<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
            let value = self.integer($bits, $signed)? as $ty;
            v.$visit(value).map_err(|e: DeError| e.or_at(start(self.node)))
        }
    )*};
}

impl<'de> de::Deserializer<'de> for De<'de> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        super::de_any::any(self, v)
    }

    fn deserialize_bool<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        match d.node.kind {
            Kind::Bool(b) => v.visit_bool(b),
            _ => Err(d.wrong("expected boolean")),
        }
    }

    integers! {
        deserialize_i8 visit_i8 i8, 8, true;
        deserialize_i16 visit_i16 i16, 16, true;
        deserialize_i32 visit_i32 i32, 32, true;
        deserialize_i64 visit_i64 i64, 64, true;
        deserialize_u8 visit_u8 u8, 8, false;
        deserialize_u16 visit_u16 u16, 16, false;
        deserialize_u32 visit_u32 u32, 32, false;
        deserialize_u64 visit_u64 u64, 64, false;
    }

    fn deserialize_f32<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        v.visit_f32(self.float()?)
    }

    fn deserialize_f64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        v.visit_f64(self.float()?)
    }

    fn deserialize_char<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        match d.node.kind {
            Kind::Char(c) => v.visit_char(c),
            _ => Err(d.wrong("expected char")),
        }
    }

    fn deserialize_str<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        let r = match &d.node.kind {
            Kind::Str(s) => v.visit_borrowed_str(s),
            Kind::Text(pieces) => v.visit_string(literal(pieces)),
            _ => return Err(d.wrong("expected string")),
        };
        r.map_err(|e: DeError| e.or_at(start(d.node)))
    }

    fn deserialize_string<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        self.deserialize_str(v)
    }

    fn deserialize_bytes<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        match &d.node.kind {
            Kind::Bytes(b) => v.visit_borrowed_bytes(b),
            Kind::List(_) => {
                let bytes: Vec<u8> = de::Deserialize::deserialize(d)?;
                v.visit_byte_buf(bytes)
            }
            _ => Err(d.wrong("expected byte string")),
        }
    }

    fn deserialize_byte_buf<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        self.deserialize_bytes(v)
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        // Inside a newtype, `None` and `Some(...)` are the only value in its parentheses.
        let d = match (&self.node.kind, self.newtype) {
            (Kind::Tuple(_, items), true) if items.len() == 1 && is_option(&items[0]) => self.at(&items[0]),
            _ => self,
        };
        match &d.node.kind {
            Kind::Ident(n) if &**n == "None" && !d.newtype => v.visit_none(),
            Kind::Struct(Some(n), _) | Kind::Tuple(Some(n), _) if &**n == "Some" && !d.newtype => {
                v.visit_some(De { newtype: true, ..d })
            }
            // Without `Some(...)`, the value itself (implicit_some).
            _ => v.visit_some(d),
        }
    }

    fn deserialize_unit<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        match &self.node.kind {
            Kind::Tuple(_, items) if self.newtype && items.is_empty() => v.visit_unit(),
            Kind::Tuple(None, items) if items.is_empty() => v.visit_unit(),
            _ => Err(self.wrong("expected unit")),
        }
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(self, name: &'static str, v: V) -> Result<V::Value, DeError> {
        match &self.node.kind {
            Kind::Ident(found) if !self.newtype => {
                if &**found == name {
                    v.visit_unit()
                } else {
                    Err(self.other_name(name, found))
                }
            }
            _ => self.deserialize_unit(v),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(self, name: &'static str, v: V) -> Result<V::Value, DeError> {
        if self.newtype {
            return v.visit_newtype_struct(self);
        }
        let items = self.tuple_items(Some(name))?;
        match items {
            [only] => v.visit_newtype_struct(self.at(only)),
            _ => Err(self.wrong(&format!("expected opening `(` for struct `{name}`"))),
        }
    }

    fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        match &d.node.kind {
            Kind::List(items) => Items::visit(d, items, v),
            _ => Err(d.wrong("expected opening `[`")),
        }
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, _len: usize, v: V) -> Result<V::Value, DeError> {
        let items = self.tuple_items(None)?;
        Items::visit(self, items, v)
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        _len: usize,
        v: V,
    ) -> Result<V::Value, DeError> {
        let items = self.tuple_items(Some(name))?;
        Items::visit(self, items, v)
    }

    fn deserialize_map<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        match &d.node.kind {
            Kind::Map(entries) => Entries::visit(d, entries, v),
            _ => Err(d.wrong("expected opening `{`")),
        }
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        _fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, DeError> {
        let fields = self.struct_fields(name)?;
        // Inside a newtype variant the variant names the errors, as in ron.
        let outer = if self.newtype { "" } else { name };
        Fields::visit(self, fields, v).map_err(|e| e.in_outer(outer))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        _variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        Variant::visit(d, v).map_err(|e| e.in_outer(name))
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        let d = self.inner()?;
        match &d.node.kind {
            Kind::Ident(n) => {
                v.visit_borrowed_str(n).map_err(|e: DeError| e.or_at((d.node.span.start as usize, n.len())))
            }
            _ => Err(DeError::syntax("expected identifier").or_at(start(d.node))),
        }
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        v.visit_unit()
    }

    serde::forward_to_deserialize_any! { i128 u128 }
}

/// `None` or `Some(...)`.
fn is_option(node: &Node) -> bool {
    match &node.kind {
        Kind::Ident(n) => &**n == "None",
        Kind::Struct(Some(n), _) | Kind::Tuple(Some(n), _) => &**n == "Some",
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    use super::*;
    use crate::load::de_error::What;
    use crate::load::reader::read;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(rename = "Thing", deny_unknown_fields)]
    struct Thing {
        name: String,
        #[serde(default)]
        size: Option<Size>,
        #[serde(default)]
        kind: Option<Shape>,
        #[serde(default)]
        pair: (u8, f32),
        #[serde(default)]
        at: Option<At>,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    enum Size {
        Output,
        Scale(f32),
        Fixed(u32, u32),
        Box { w: u32 },
    }

    #[derive(Debug, Default, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct At {
        x: i32,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    enum Shape {
        Round(At),
    }

    fn de<T: DeserializeOwned>(text: &str) -> Result<T, DeError> {
        from_node(&read(text, false).unwrap().root, false)
    }

    #[test]
    fn reads_as_ron_with_its_two_extensions() {
        let t: Thing =
            de(r#"Thing(name: "a", size: Fixed(2, 3), kind: Round(x: -1), pair: (7, 1), at: (x: 2))"#).unwrap();
        assert_eq!(t.size, Some(Size::Fixed(2, 3)));
        // A newtype variant's struct is written inside the variant's own parentheses.
        assert_eq!(t.kind, Some(Shape::Round(At { x: -1 })));
        // `Some` is implied, and may be written.
        assert_eq!(t.at, Some(At { x: 2 }));
        let t: Thing = de(r#"(name: "b", size: Some(Scale(0.5)), at: Some(x: 4), kind: None)"#).unwrap();
        assert_eq!((t.size, t.at, t.kind), (Some(Size::Scale(0.5)), Some(At { x: 4 }), None));
        let t: Thing = de(r#"(name: "c", size: Box(w: 1))"#).unwrap();
        assert_eq!(t.size, Some(Size::Box { w: 1 }));
        let v: Vec<crate::compose::Value> = de(r#"[true, 2, "full"]"#).unwrap();
        assert_eq!(v.len(), 3);
        let p: crate::desc::ParamValue = de("(1, 0.5, 0)").unwrap();
        assert_eq!(p, crate::desc::ParamValue::Vector(vec![1.0, 0.5, 0.0]));
    }

    fn fails(text: &str) -> (String, (usize, usize)) {
        let e = de::<Thing>(text).unwrap_err();
        (e.to_string(), e.at.unwrap())
    }

    #[test]
    fn errors_are_rons_and_placed_at_their_nodes() {
        assert_eq!(fails(r#"Thing(name: "a", sise: Output)"#), ("unknown field `sise` in `Thing`".into(), (17, 4)));
        assert_eq!(fails(r#"Thing(size: Output)"#), ("missing field `name` in `Thing`".into(), (18, 1)));
        assert_eq!(fails(r#"(name: "a", name: "b")"#), ("field `name` appears twice in `Thing`".into(), (12, 4)));
        assert_eq!(fails(r#"(name: "a", size: Grow)"#), ("unknown variant `Grow` in `Size`".into(), (18, 4)));
        assert_eq!(fails(r#"(name: "a", kind: Round(y: 1))"#), ("unknown field `y` in `Round`".into(), (24, 1)));
        assert_eq!(fails(r#"(name: 1)"#), ("expected string".into(), (7, 1)));
        assert_eq!(fails(r#"(name: "a", pair: (1, true))"#), ("expected float".into(), (22, 1)));
        assert_eq!(fails(r#"(name: "a", pair: (300, 1))"#), ("integer is out of bounds".into(), (19, 1)));
        assert_eq!(fails(r#"(name: "a", pair: (1, 2, 3))"#), ("expected closing `)`".into(), (25, 1)));
        assert_eq!(fails(r#"Other(name: "a")"#), ("expected struct `Thing` but found `Other`".into(), (0, 5)));
        assert_eq!(fails(r#"(name: "a", size: Scale)"#), ("expected opening `(`".into(), (23, 1)));
        let e = de::<Thing>(r#"(name: "a", size: Fixed(1))"#).unwrap_err();
        assert!(matches!(e.what, What::WrongType(ref m) if m.contains("2 elements")), "{e}");
    }
}
