//! What deserializing a tree can fail with, in the words ron uses (so messages read as they
//! did when ron parsed the text), with the place of the value it is about.

use std::fmt;

/// A deserialization error: what, and where (byte offset and length) once known.
#[derive(Clone, Debug, PartialEq)]
pub struct DeError {
    /// What went wrong.
    pub what: What,
    /// Where: filled in by the innermost node the error passes through.
    pub at: Option<(usize, usize)>,
}

/// The kinds of error, each with what its message needs.
#[derive(Clone, Debug, PartialEq)]
pub enum What {
    /// A field the struct does not have.
    UnknownField {
        /// As written.
        found: String,
        /// The struct's fields.
        expected: &'static [&'static str],
        /// The struct or variant, once known.
        outer: Option<String>,
    },
    /// A field without a default left out.
    MissingField {
        /// Its name.
        field: &'static str,
        /// The struct or variant, once known.
        outer: Option<String>,
    },
    /// A field given twice.
    DuplicateField {
        /// Its name.
        field: &'static str,
        /// The struct or variant, once known.
        outer: Option<String>,
    },
    /// A variant the enum does not have.
    UnknownVariant {
        /// As written.
        found: String,
        /// The enum's variants.
        expected: &'static [&'static str],
        /// The enum, once known.
        outer: Option<String>,
    },
    /// A value of the wrong type or shape ("expected float").
    WrongType(String),
    /// What ron reports as a syntax error even where the tree was read ("expected comma"
    /// after a unit variant given parentheses, "expected identifier").
    Syntax(String),
}

impl DeError {
    /// An error of kind `what`, not yet placed.
    pub fn new(what: What) -> DeError {
        DeError { what, at: None }
    }

    /// A wrong-type error.
    pub fn wrong(message: impl Into<String>) -> DeError {
        DeError::new(What::WrongType(message.into()))
    }

    /// A syntax error.
    pub fn syntax(message: impl Into<String>) -> DeError {
        DeError::new(What::Syntax(message.into()))
    }

    /// Placed at `(offset, len)` unless placed already.
    pub fn or_at(mut self, at: (usize, usize)) -> DeError {
        self.at.get_or_insert(at);
        self
    }

    /// Named after the struct, variant or enum it was raised in, unless named already.
    pub fn in_outer(mut self, name: &str) -> DeError {
        if name.is_empty() {
            return self;
        }
        match &mut self.what {
            What::UnknownField { outer, .. }
            | What::MissingField { outer, .. }
            | What::DuplicateField { outer, .. }
            | What::UnknownVariant { outer, .. } => {
                outer.get_or_insert_with(|| name.to_owned());
            }
            _ => {}
        }
        self
    }
}

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let outer = |o: &Option<String>| o.as_ref().map(|o| format!(" in `{o}`")).unwrap_or_default();
        match &self.what {
            What::UnknownField { found, outer: o, .. } => write!(f, "unknown field `{found}`{}", outer(o)),
            What::MissingField { field, outer: o } => write!(f, "missing field `{field}`{}", outer(o)),
            What::DuplicateField { field, outer: o } => write!(f, "field `{field}` appears twice{}", outer(o)),
            What::UnknownVariant { found, outer: o, .. } => write!(f, "unknown variant `{found}`{}", outer(o)),
            What::WrongType(m) | What::Syntax(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for DeError {}

/// ron's messages start with a capital; ours do not.
fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(first) => first.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

/// An unexpected value in ron's words ("the boolean `true`", "a sequence").
struct Unexpected<'a>(serde::de::Unexpected<'a>);

impl fmt::Display for Unexpected<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use serde::de::Unexpected as U;
        match self.0 {
            U::Bool(b) => write!(f, "the boolean `{b}`"),
            U::Unsigned(i) => write!(f, "the unsigned integer `{i}`"),
            U::Signed(i) => write!(f, "the signed integer `{i}`"),
            U::Float(n) => write!(f, "the floating point number `{n}`"),
            U::Char(c) => write!(f, "the UTF-8 character `{c}`"),
            U::Str(s) => write!(f, "the string {s:?}"),
            U::Bytes(b) => write!(f, "the byte string b\"{}\"", b.escape_ascii()),
            U::Unit => f.write_str("a unit value"),
            U::Option => f.write_str("an optional value"),
            U::NewtypeStruct => f.write_str("a newtype struct"),
            U::Seq => f.write_str("a sequence"),
            U::Map => f.write_str("a map"),
            U::Enum => f.write_str("an enum"),
            U::UnitVariant => f.write_str("a unit variant"),
            U::NewtypeVariant => f.write_str("a newtype variant"),
            U::TupleVariant => f.write_str("a tuple variant"),
            U::StructVariant => f.write_str("a struct variant"),
            U::Other(other) => f.write_str(other),
        }
    }
}

impl serde::de::Error for DeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        DeError::wrong(lower_first(&msg.to_string()))
    }

    fn invalid_type(unexp: serde::de::Unexpected<'_>, exp: &dyn serde::de::Expected) -> Self {
        Self::invalid_value(unexp, exp)
    }

    fn invalid_value(unexp: serde::de::Unexpected<'_>, exp: &dyn serde::de::Expected) -> Self {
        DeError::wrong(lower_first(&format!("Expected {exp} but found {} instead", Unexpected(unexp))))
    }

    fn invalid_length(len: usize, exp: &dyn serde::de::Expected) -> Self {
        let found = match len {
            0 => "zero elements".to_owned(),
            1 => "one element".to_owned(),
            n => format!("{n} elements"),
        };
        DeError::wrong(lower_first(&format!("Expected {exp} but found {found} instead")))
    }

    fn unknown_variant(variant: &str, expected: &'static [&'static str]) -> Self {
        DeError::new(What::UnknownVariant { found: variant.to_owned(), expected, outer: None })
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        DeError::new(What::UnknownField { found: field.to_owned(), expected, outer: None })
    }

    fn missing_field(field: &'static str) -> Self {
        DeError::new(What::MissingField { field, outer: None })
    }

    fn duplicate_field(field: &'static str) -> Self {
        DeError::new(What::DuplicateField { field, outer: None })
    }
}
