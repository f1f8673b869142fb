//! Numbers as ron reads them, from the text the reader kept: the type that reads a number
//! decides how (`1` is an integer for a `u32` and a float for an `f32`; an `f32` parses the
//! text as an `f32`, never through an `f64`), with ron's forms (signs, `0x`/`0o`/`0b`,
//! `_` between digits, `u8`...`i64` and `f32`/`f64` suffixes, `inf`, `NaN`) and ron's
//! messages for what is not one.

use std::str::FromStr;

/// Why a number's text is not a value of the type asked for, in ron's words.
#[derive(Clone, Debug, PartialEq)]
pub struct NumberError(pub String);

fn err<T>(message: impl Into<String>) -> Result<T, NumberError> {
    Err(NumberError(message.into()))
}

const SUFFIXES: [(&str, u32, bool); 8] = [
    ("i8", 8, true),
    ("i16", 16, true),
    ("i32", 32, true),
    ("i64", 64, true),
    ("u8", 8, false),
    ("u16", 16, false),
    ("u32", 32, false),
    ("u64", 64, false),
];

fn integer_name(bits: u32, signed: bool) -> String {
    format!("an {bits}-bit {}signed integer", if signed { "" } else { "un" })
}

/// An integer of `bits` bits, signed or not, as an `i128` (which holds every one).
pub fn integer(text: &str, bits: u32, signed: bool) -> Result<i128, NumberError> {
    let (negative, unsigned) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let (base, body) = match unsigned.get(..2) {
        Some("0b") => (2, &unsigned[2..]),
        Some("0o") => (8, &unsigned[2..]),
        Some("0x") => (16, &unsigned[2..]),
        _ => (10, unsigned),
    };
    let digits_len = body.bytes().take_while(|b| b.is_ascii_hexdigit() || *b == b'_').count();
    let (digits, rest) = body.split_at(digits_len);
    let (bits, signed) = match rest {
        "" => (bits, signed),
        _ => match SUFFIXES.iter().find(|s| s.0 == rest) {
            Some(&(_, b, s)) if (b, s) == (bits, signed) => (b, s),
            Some(_) => return err(format!("expected {} but found {text} instead", integer_name(bits, signed))),
            None => return err("expected integer"),
        },
    };
    if digits.is_empty() {
        return err("expected integer");
    }
    if digits.starts_with('_') {
        return err("unexpected leading underscore in a number");
    }
    let (min, max) =
        if signed { (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1) } else { (0, (1i128 << bits) - 1) };
    let mut value: i128 = 0;
    for c in digits.chars().filter(|&c| c != '_') {
        value *= i128::from(base);
        if value > max || value < min {
            return err("integer is out of bounds");
        }
        let digit = c.to_digit(16).unwrap_or(99);
        if digit >= base {
            return err(format!("invalid digit {c:?} for base {base} integers"));
        }
        value += if negative { -i128::from(digit) } else { i128::from(digit) };
        if value > max || value < min {
            return err("integer is out of bounds");
        }
    }
    Ok(value)
}

/// A float type ron reads.
pub trait Float: FromStr + Copy {
    /// 32 or 64.
    const BITS: u32;
    /// From an `f64` constant (infinities and NaN).
    fn from_f64(v: f64) -> Self;
}

impl Float for f32 {
    const BITS: u32 = 32;
    fn from_f64(v: f64) -> Self {
        v as f32
    }
}

impl Float for f64 {
    const BITS: u32 = 64;
    fn from_f64(v: f64) -> Self {
        v
    }
}

/// A float: digits, `.`, an exponent, `_` after a digit, an `f32`/`f64` suffix of the
/// type's own width, `inf` and `NaN` with a sign.
pub fn float<T: Float>(text: &str) -> Result<T, NumberError> {
    let (body, suffix) = split_suffix(text);
    if let Some(bits) = suffix {
        if bits != T::BITS {
            return err(format!("expected a {}-bit floating point number but found {text} instead", T::BITS));
        }
    }
    match body {
        "inf" | "+inf" => return Ok(T::from_f64(f64::INFINITY)),
        "-inf" => return Ok(T::from_f64(f64::NEG_INFINITY)),
        "NaN" | "+NaN" => return Ok(T::from_f64(f64::NAN)),
        "-NaN" => return Ok(T::from_f64(-f64::NAN)),
        _ => {}
    }
    let mut clean = String::with_capacity(body.len());
    let mut underscore_ok = false;
    for c in body.chars() {
        match c {
            '_' if underscore_ok => continue,
            '_' => return err("unexpected underscore in float"),
            '0'..='9' | 'e' | 'E' => underscore_ok = true,
            '.' => underscore_ok = false,
            '+' | '-' => {}
            _ => return err("expected float"),
        }
        clean.push(c);
    }
    if clean.is_empty() || clean.contains("..") {
        return err("expected float");
    }
    clean.parse().or_else(|_| err("expected float"))
}

/// The text without an `f32`/`f64` suffix, and the suffix's width.
fn split_suffix(text: &str) -> (&str, Option<u32>) {
    for (suffix, bits) in [("f32", 32), ("f64", 64)] {
        if let Some(body) = text.strip_suffix(suffix) {
            // `0x1f32` is a hexadecimal integer's text, not a suffixed float.
            if !body.is_empty() && !body.contains(['x', 'b', 'o']) {
                return (body, Some(bits));
            }
        }
    }
    (text, None)
}

/// A number of unknown type (an untagged enum asks), as ron guesses it: a float where the
/// float characters reach further than an integer's, else an integer, else a float.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Any {
    /// A non-negative integer.
    Unsigned(u64),
    /// A negative integer.
    Signed(i64),
    /// A float.
    Float(f64),
}

/// Reads a number of unknown type.
pub fn any(text: &str) -> Result<Any, NumberError> {
    let unsigned = text.strip_prefix(['+', '-']).unwrap_or(text);
    let float_len = unsigned.bytes().take_while(|b| b.is_ascii_digit() || b"eE.+-_".contains(b)).count();
    let int_len = unsigned.bytes().take_while(|b| b.is_ascii_hexdigit() || *b == b'_').count();
    if float_len > int_len || matches!(unsigned, "inf" | "NaN") {
        return float::<f64>(text).map(Any::Float);
    }
    let as_integer = if text.starts_with('-') {
        integer(text, 64, true).map(|v| Any::Signed(v as i64))
    } else {
        integer(text, 64, false).map(|v| Any::Unsigned(v as u64))
    };
    as_integer.or_else(|e| float::<f64>(text).map(Any::Float).map_err(|_| e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_in_rons_forms() {
        assert_eq!(integer("1_000", 32, false), Ok(1000));
        assert_eq!(integer("0x1F", 32, false), Ok(31));
        assert_eq!(integer("-0b101", 8, true), Ok(-5));
        assert_eq!(integer("+7u8", 8, false), Ok(7));
        assert_eq!(integer("-128", 8, true), Ok(-128));
        assert_eq!(integer("256", 8, false), err("integer is out of bounds"));
        assert_eq!(integer("-1", 32, false), err("integer is out of bounds"));
        assert_eq!(integer("1e5", 32, false), err("invalid digit 'e' for base 10 integers"));
        assert_eq!(integer("1.5", 32, false), err("expected integer"));
        assert_eq!(integer("7u8", 32, false), err("expected an 32-bit unsigned integer but found 7u8 instead"));
    }

    #[test]
    fn floats_in_rons_forms() {
        assert_eq!(float::<f64>("1"), Ok(1.0));
        assert_eq!(float::<f64>("-2.5e-3"), Ok(-0.0025));
        assert_eq!(float::<f64>("1_000.5"), Ok(1000.5));
        assert_eq!(float::<f32>(".5"), Ok(0.5));
        assert_eq!(float::<f32>("0.1"), Ok(0.1f32));
        assert_eq!(float::<f32>("2f32"), Ok(2.0));
        assert!(float::<f64>("-inf").unwrap().is_infinite());
        assert!(float::<f32>("NaN").unwrap().is_nan());
        assert_eq!(float::<f64>("_1"), err("unexpected underscore in float"));
        assert_eq!(float::<f64>("0x10"), err("expected float"));
        assert_eq!(float::<f32>("1f64"), err("expected a 32-bit floating point number but found 1f64 instead"));
    }

    #[test]
    fn numbers_of_unknown_type() {
        assert_eq!(any("3"), Ok(Any::Unsigned(3)));
        assert_eq!(any("-3"), Ok(Any::Signed(-3)));
        assert_eq!(any("0.25"), Ok(Any::Float(0.25)));
        assert_eq!(any("1e3"), Ok(Any::Float(1000.0)));
        assert_eq!(any("99999999999999999999"), Ok(Any::Float(1e20)));
    }
}
