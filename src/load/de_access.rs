//! The ways serde walks into a node: a tuple's or list's values, a struct's fields, a map's
//! entries, an enum's variant. Each places the errors that come out of it: at the value
//! they are about, at a field's name (unknown, given twice), at the closing parenthesis
//! (a missing field, where ron reports it).

use serde::de::{self, DeserializeSeed, Visitor};

use super::de::{start, De};
use super::de_error::{DeError, What};
use super::tree::{Entry, Field, Kind, Node};

/// The values of a tuple or a list.
pub(super) struct Items<'a> {
    de: De<'a>,
    items: std::slice::Iter<'a, Node>,
}

impl<'a> Items<'a> {
    pub fn visit<V: Visitor<'a>>(d: De<'a>, items: &'a [Node], v: V) -> Result<V::Value, DeError> {
        let mut access = Items { de: d, items: items.iter() };
        let value = v.visit_seq(&mut access).map_err(|e| e.or_at(start(d.node)))?;
        // A tuple's type takes as many values as it has; ron then wants the parenthesis.
        match access.items.next() {
            Some(extra) => {
                let close = if matches!(d.node.kind, Kind::List(_)) { ']' } else { ')' };
                Err(DeError::syntax(format!("expected closing `{close}`")).or_at(start(extra)))
            }
            None => Ok(value),
        }
    }
}

impl<'de> de::SeqAccess<'de> for &mut Items<'de> {
    type Error = DeError;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, DeError> {
        match self.items.next() {
            Some(node) => seed.deserialize(self.de.at(node)).map(Some).map_err(|e| e.or_at(start(node))),
            None => Ok(None),
        }
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

/// The fields of a struct.
pub(super) struct Fields<'a> {
    de: De<'a>,
    fields: std::slice::Iter<'a, Field>,
    /// The value of the field whose name was read last.
    value: Option<&'a Node>,
    /// Where the last field name read was written: a field given twice is reported there.
    last_key: (usize, usize),
}

impl<'a> Fields<'a> {
    pub fn visit<V: Visitor<'a>>(d: De<'a>, fields: &'a [Field], v: V) -> Result<V::Value, DeError> {
        let mut access = Fields { de: d, fields: fields.iter(), value: None, last_key: start(d.node) };
        let result = v.visit_map(&mut access);
        result.map_err(|e| {
            let at = match e.what {
                What::MissingField { .. } => ((d.node.span.end as usize).saturating_sub(1), 1),
                What::DuplicateField { .. } => access.last_key,
                _ => start(d.node),
            };
            e.or_at(at)
        })
    }
}

impl<'de> de::MapAccess<'de> for Fields<'de> {
    type Error = DeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, DeError> {
        let skip = self.de.skip;
        let Some(field) = self.fields.by_ref().find(|f| !skip.contains(&&*f.name)) else { return Ok(None) };
        self.last_key = (field.name_span.start as usize, field.name.len());
        self.value = Some(&field.value);
        let key = de::value::BorrowedStrDeserializer::<DeError>::new(&field.name);
        seed.deserialize(key).map(Some).map_err(|e| e.or_at(self.last_key))
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        let Some(value) = self.value.take() else { return Err(DeError::syntax("expected colon").or_at(self.last_key)) };
        seed.deserialize(self.de.at(value)).map_err(|e| e.or_at(start(value)))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.fields.len())
    }
}

/// The entries of a map.
pub(super) struct Entries<'a> {
    de: De<'a>,
    entries: &'a [Entry],
    next: usize,
}

impl<'a> Entries<'a> {
    pub fn visit<V: Visitor<'a>>(d: De<'a>, entries: &'a [Entry], v: V) -> Result<V::Value, DeError> {
        v.visit_map(Entries { de: d, entries, next: 0 }).map_err(|e| e.or_at(start(d.node)))
    }
}

impl<'de> de::MapAccess<'de> for Entries<'de> {
    type Error = DeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, DeError> {
        let Some(entry) = self.entries.get(self.next) else { return Ok(None) };
        seed.deserialize(self.de.at(&entry.key)).map(Some).map_err(|e| e.or_at(start(&entry.key)))
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        let entry = &self.entries[self.next.min(self.entries.len() - 1)];
        self.next += 1;
        seed.deserialize(self.de.at(&entry.value)).map_err(|e| e.or_at(start(&entry.value)))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.entries.len() - self.next)
    }
}

/// An enum value: its variant's name, and the value the variant holds.
pub(super) struct Variant<'a> {
    de: De<'a>,
    name: &'a str,
}

impl<'a> Variant<'a> {
    pub fn visit<V: Visitor<'a>>(d: De<'a>, v: V) -> Result<V::Value, DeError> {
        let name = match &d.node.kind {
            Kind::Ident(n) | Kind::Struct(Some(n), _) | Kind::Tuple(Some(n), _) => n,
            _ => return Err(DeError::syntax("expected identifier").or_at(start(d.node))),
        };
        v.visit_enum(Variant { de: d, name })
    }

    /// The variant's value seen from inside its parentheses; a bare name has none.
    fn inside(&self) -> Result<De<'a>, DeError> {
        match self.de.node.kind {
            Kind::Ident(_) => Err(DeError::wrong("expected opening `(`").or_at((self.de.node.span.end as usize, 1))),
            _ => Ok(De { newtype: true, ..self.de }),
        }
    }
}

impl<'de> de::EnumAccess<'de> for Variant<'de> {
    type Error = DeError;
    type Variant = Self;

    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self), DeError> {
        let at = (self.de.node.span.start as usize, self.name.len());
        let key = de::value::BorrowedStrDeserializer::<DeError>::new(self.name);
        let value = seed.deserialize(key).map_err(|e| e.or_at(at))?;
        Ok((value, self))
    }
}

impl<'de> de::VariantAccess<'de> for Variant<'de> {
    type Error = DeError;

    fn unit_variant(self) -> Result<(), DeError> {
        match self.de.node.kind {
            Kind::Ident(_) => Ok(()),
            // ron takes the name and then finds parentheses where a comma should be.
            _ => Err(DeError::syntax("expected comma").or_at((self.de.node.span.start as usize + self.name.len(), 1))),
        }
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, DeError> {
        let inside = self.inside()?;
        seed.deserialize(inside).map_err(|e| e.or_at(start(inside.node)).in_outer(self.name))
    }

    fn tuple_variant<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, DeError> {
        let inside = self.inside()?;
        de::Deserializer::deserialize_tuple(inside, len, v)
    }

    fn struct_variant<V: Visitor<'de>>(self, fields: &'static [&'static str], v: V) -> Result<V::Value, DeError> {
        let inside = self.inside()?;
        de::Deserializer::deserialize_struct(inside, "", fields, v).map_err(|e| e.in_outer(self.name))
    }
}
