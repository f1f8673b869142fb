//! The expression language of `enabled` and `$( )`: option names, `true`/`false`, numbers,
//! 'text', `!`, `&&`, `||`, `==`, `!=`, `<`, `<=`, `>`, `>=`, `+`, `-`, `*`, `/` (numbers
//! only; `-x` too), `c ? a : b`, parentheses.
//!
//! Names are resolved and types checked when parsing, so a mistake is reported at its place
//! before any configuration is built. A bare word compared with a choice option is one of
//! its values (`technique == report`).

use std::ops::Range;

use super::options::{Kind, Value};
use crate::names::did_you_mean;

/// A parse or type error: where in the expression text, and what.
#[derive(Clone, Debug, PartialEq)]
pub struct ExprError {
    /// Byte range in the expression text.
    pub at: Range<usize>,
    /// What is wrong.
    pub message: String,
    /// Whether it names nothing (E0805) rather than being malformed (E0806).
    pub unknown_name: bool,
}

/// A parsed, type-checked expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant.
    Lit(Value),
    /// An option's value.
    Name(String),
    /// `!e`.
    Not(Box<Expr>),
    /// `a op b`.
    Bin(Op, Box<Expr>, Box<Expr>),
    /// `c ? a : b`.
    Cond(Box<Expr>, Box<Expr>, Box<Expr>),
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// `&&`
    And,
    /// `||`
    Or,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Word(String),
    Num(f64),
    Text(String),
    Sym(&'static str),
}

fn lex(text: &str) -> Result<Vec<(Tok, Range<usize>)>, ExprError> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((Tok::Word(text[start..i].to_owned()), start..i));
        } else if c.is_ascii_digit() {
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            let n =
                text[start..i].parse().map_err(|_| err(start..i, format!("`{}` is not a number", &text[start..i])))?;
            out.push((Tok::Num(n), start..i));
        } else if c == b'\'' {
            i += 1;
            while i < b.len() && b[i] != b'\'' {
                i += 1;
            }
            if i >= b.len() {
                return Err(err(start..b.len(), "text without its closing `'`".into()));
            }
            i += 1;
            out.push((Tok::Text(text[start + 1..i - 1].to_owned()), start..i));
        } else {
            let two = text.get(i..i + 2).unwrap_or("");
            let sym = ["&&", "||", "==", "!=", "<=", ">="].into_iter().find(|s| *s == two);
            let one = ["!", "<", ">", "(", ")", "?", ":", "+", "-", "*", "/"];
            let sym = sym.or_else(|| one.into_iter().find(|s| s.as_bytes()[0] == c));
            let Some(sym) = sym else {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err(err(i..i + ch.len_utf8(), format!("unexpected `{ch}`")));
            };
            i += sym.len();
            out.push((Tok::Sym(sym), start..i));
        }
    }
    Ok(out)
}

fn err(at: Range<usize>, message: String) -> ExprError {
    ExprError { at, message, unknown_name: false }
}

/// The type of a checked sub-expression.
#[derive(Clone, Debug, PartialEq)]
enum Ty {
    Bool,
    Num,
    /// A choice option's values, or any text for a literal.
    Text(Option<Vec<String>>),
}

fn ty_name(t: &Ty) -> &'static str {
    match t {
        Ty::Bool => "a boolean",
        Ty::Num => "a number",
        Ty::Text(_) => "a choice",
    }
}

struct Parser<'a> {
    toks: Vec<(Tok, Range<usize>)>,
    pos: usize,
    end: usize,
    lookup: &'a dyn Fn(&str) -> Option<Kind>,
    names: &'a [&'a str],
}

/// Parses and checks `text`; `lookup` gives an option's kind by name, `names` every option
/// name for "did you mean".
/// Returns the expression and its type in words ("a boolean", "a number", "a choice").
pub fn parse(
    text: &str,
    lookup: &dyn Fn(&str) -> Option<Kind>,
    names: &[&str],
) -> Result<(Expr, &'static str), ExprError> {
    let toks = lex(text)?;
    if toks.is_empty() {
        return Err(err(0..text.len().max(1), "an empty expression".into()));
    }
    let mut p = Parser { toks, pos: 0, end: text.len(), lookup, names };
    let (e, ty, _) = p.cond()?;
    if let Some((t, at)) = p.toks.get(p.pos) {
        return Err(err(at.clone(), format!("unexpected {} after the expression", tok_text(t))));
    }
    Ok((e, ty_name(&ty)))
}

fn tok_text(t: &Tok) -> String {
    match t {
        Tok::Word(w) => format!("`{w}`"),
        Tok::Num(n) => format!("`{n}`"),
        Tok::Text(s) => format!("'{s}'"),
        Tok::Sym(s) => format!("`{s}`"),
    }
}

type Checked = (Expr, Ty, Range<usize>);

impl Parser<'_> {
    fn peek_sym(&self, s: &str) -> bool {
        matches!(self.toks.get(self.pos), Some((Tok::Sym(t), _)) if *t == s)
    }

    fn here(&self) -> Range<usize> {
        self.toks.get(self.pos).map_or(self.end..self.end + 1, |t| t.1.clone())
    }

    fn expect(&mut self, s: &str) -> Result<(), ExprError> {
        if self.peek_sym(s) {
            self.pos += 1;
            Ok(())
        } else {
            Err(err(self.here(), format!("expected `{s}`")))
        }
    }

    fn cond(&mut self) -> Result<Checked, ExprError> {
        let c = self.or()?;
        if !self.peek_sym("?") {
            return Ok(c);
        }
        self.pos += 1;
        want(&c, &Ty::Bool, "the condition of `? :`")?;
        let a = self.cond()?;
        self.expect(":")?;
        let b = self.cond()?;
        if std::mem::discriminant(&a.1) != std::mem::discriminant(&b.1) {
            return Err(err(
                b.2.clone(),
                format!("the two branches of `? :` differ: {} and {}", ty_name(&a.1), ty_name(&b.1)),
            ));
        }
        let at = c.2.start..b.2.end;
        Ok((Expr::Cond(Box::new(c.0), Box::new(a.0), Box::new(b.0)), a.1, at))
    }

    fn or(&mut self) -> Result<Checked, ExprError> {
        self.chain("||", Op::Or, Self::and)
    }

    fn and(&mut self) -> Result<Checked, ExprError> {
        self.chain("&&", Op::And, Self::compare)
    }

    fn chain(
        &mut self,
        sym: &str,
        op: Op,
        next: fn(&mut Self) -> Result<Checked, ExprError>,
    ) -> Result<Checked, ExprError> {
        let mut left = next(self)?;
        while self.peek_sym(sym) {
            self.pos += 1;
            let right = next(self)?;
            want(&left, &Ty::Bool, &format!("`{sym}`"))?;
            want(&right, &Ty::Bool, &format!("`{sym}`"))?;
            let at = left.2.start..right.2.end;
            left = (Expr::Bin(op, Box::new(left.0), Box::new(right.0)), Ty::Bool, at);
        }
        Ok(left)
    }

    fn compare(&mut self) -> Result<Checked, ExprError> {
        let ops = [("==", Op::Eq), ("!=", Op::Ne), ("<=", Op::Le), (">=", Op::Ge), ("<", Op::Lt), (">", Op::Gt)];
        let left = self.sum(None)?;
        let Some(&(sym, op)) = ops.iter().find(|(s, _)| self.peek_sym(s)) else { return Ok(left) };
        self.pos += 1;
        let right = self.sum(Some(&left.1))?;
        // A bare word on the left of a choice option: read it again as a value.
        let left = match (&left.0, &right.1) {
            (Expr::Lit(Value::Text(w)), Ty::Text(Some(values))) => {
                check_choice(w, values, &left.2)?;
                left
            }
            _ => left,
        };
        let ordered = matches!(op, Op::Lt | Op::Le | Op::Gt | Op::Ge);
        if ordered {
            want(&left, &Ty::Num, &format!("`{sym}`"))?;
            want(&right, &Ty::Num, &format!("`{sym}`"))?;
        } else if std::mem::discriminant(&left.1) != std::mem::discriminant(&right.1) {
            return Err(err(
                left.2.start..right.2.end,
                format!("`{sym}` compares {} with {}", ty_name(&left.1), ty_name(&right.1)),
            ));
        }
        let at = left.2.start..right.2.end;
        Ok((Expr::Bin(op, Box::new(left.0), Box::new(right.0)), Ty::Bool, at))
    }

    /// `a + b`, `a - b`, above `a * b` and `a / b`: numbers only. `other` is as for
    /// [`Parser::unary`].
    fn sum(&mut self, other: Option<&Ty>) -> Result<Checked, ExprError> {
        self.arithmetic(&[("+", Op::Add), ("-", Op::Sub)], other, Self::product)
    }

    fn product(&mut self, other: Option<&Ty>) -> Result<Checked, ExprError> {
        self.arithmetic(&[("*", Op::Mul), ("/", Op::Div)], other, Self::unary)
    }

    fn arithmetic(
        &mut self,
        ops: &[(&'static str, Op)],
        other: Option<&Ty>,
        next: fn(&mut Self, Option<&Ty>) -> Result<Checked, ExprError>,
    ) -> Result<Checked, ExprError> {
        let mut left = next(self, other)?;
        while let Some(&(sym, op)) = ops.iter().find(|(s, _)| self.peek_sym(s)) {
            self.pos += 1;
            let right = next(self, None)?;
            want(&left, &Ty::Num, &format!("`{sym}`"))?;
            want(&right, &Ty::Num, &format!("`{sym}`"))?;
            let at = left.2.start..right.2.end;
            left = (Expr::Bin(op, Box::new(left.0), Box::new(right.0)), Ty::Num, at);
        }
        Ok(left)
    }

    /// `other`: the type of the left side of a comparison, so that a bare word on the right
    /// of a choice option is one of its values.
    fn unary(&mut self, other: Option<&Ty>) -> Result<Checked, ExprError> {
        if self.peek_sym("-") {
            let start = self.here().start;
            self.pos += 1;
            let e = self.unary(None)?;
            want(&e, &Ty::Num, "`-`")?;
            let at = start..e.2.end;
            let zero = Box::new(Expr::Lit(Value::Number(0.0)));
            return Ok((Expr::Bin(Op::Sub, zero, Box::new(e.0)), Ty::Num, at));
        }
        if self.peek_sym("!") {
            let start = self.here().start;
            self.pos += 1;
            let e = self.unary(None)?;
            want(&e, &Ty::Bool, "`!`")?;
            let at = start..e.2.end;
            return Ok((Expr::Not(Box::new(e.0)), Ty::Bool, at));
        }
        let Some((tok, at)) = self.toks.get(self.pos).cloned() else {
            return Err(err(self.here(), "the expression ends too early".into()));
        };
        self.pos += 1;
        match tok {
            Tok::Sym("(") => {
                let e = self.cond()?;
                self.expect(")")?;
                Ok(e)
            }
            Tok::Num(n) => Ok((Expr::Lit(Value::Number(n)), Ty::Num, at)),
            Tok::Text(s) => Ok((Expr::Lit(Value::Text(s)), Ty::Text(None), at)),
            Tok::Word(w) if w == "true" || w == "false" => Ok((Expr::Lit(Value::Bool(w == "true")), Ty::Bool, at)),
            Tok::Word(w) => match (self.lookup)(&w) {
                Some(Kind::Bool) => Ok((Expr::Name(w), Ty::Bool, at)),
                Some(Kind::Number { .. }) => Ok((Expr::Name(w), Ty::Num, at)),
                Some(Kind::Choice(values)) => Ok((Expr::Name(w), Ty::Text(Some(values)), at)),
                None => match other {
                    Some(Ty::Text(Some(values))) => {
                        check_choice(&w, values, &at)?;
                        Ok((Expr::Lit(Value::Text(w)), Ty::Text(None), at))
                    }
                    // Perhaps the value of a choice option on the right: checked there.
                    _ if self.peek_sym("==") || self.peek_sym("!=") => {
                        Ok((Expr::Lit(Value::Text(w)), Ty::Text(None), at))
                    }
                    _ => {
                        let hint = did_you_mean(&w, self.names.iter().copied())
                            .map(|n| format!("; did you mean `{n}`?"))
                            .unwrap_or_else(|| {
                                if self.names.is_empty() {
                                    "; the graph declares no options".into()
                                } else {
                                    format!("; the options are {}", self.names.join(", "))
                                }
                            });
                        Err(ExprError { at, message: format!("`{w}` names no option{hint}"), unknown_name: true })
                    }
                },
            },
            other => Err(err(at, format!("unexpected {}", tok_text(&other)))),
        }
    }
}

fn check_choice(word: &str, values: &[String], at: &Range<usize>) -> Result<(), ExprError> {
    if values.iter().any(|v| v == word) {
        return Ok(());
    }
    let hint = did_you_mean(word, values.iter().map(String::as_str))
        .map_or(String::new(), |v| format!("; did you mean `{v}`?"));
    Err(ExprError {
        at: at.clone(),
        message: format!("`{word}` is not a value of this option (its values: {}){hint}", values.join(", ")),
        unknown_name: true,
    })
}

fn want(e: &Checked, ty: &Ty, what: &str) -> Result<(), ExprError> {
    if std::mem::discriminant(&e.1) == std::mem::discriminant(ty) {
        Ok(())
    } else {
        Err(err(e.2.clone(), format!("{what} needs {}, this is {}", ty_name(ty), ty_name(&e.1))))
    }
}

/// Evaluates a checked expression; `value` gives each option's current value.
pub fn eval(e: &Expr, value: &dyn Fn(&str) -> Value) -> Value {
    match e {
        Expr::Lit(v) => v.clone(),
        Expr::Name(n) => value(n),
        Expr::Not(a) => Value::Bool(!eval(a, value).truthy()),
        Expr::Bin(Op::And, a, b) => Value::Bool(eval(a, value).truthy() && eval(b, value).truthy()),
        Expr::Bin(Op::Or, a, b) => Value::Bool(eval(a, value).truthy() || eval(b, value).truthy()),
        Expr::Bin(op @ (Op::Add | Op::Sub | Op::Mul | Op::Div), a, b) => {
            let (x, y) = (eval(a, value).number(), eval(b, value).number());
            Value::Number(match op {
                Op::Add => x + y,
                Op::Sub => x - y,
                Op::Mul => x * y,
                _ => x / y,
            })
        }
        Expr::Bin(op, a, b) => {
            let (a, b) = (eval(a, value), eval(b, value));
            Value::Bool(match op {
                Op::Eq => a == b,
                Op::Ne => a != b,
                _ => {
                    let (x, y) = (a.number(), b.number());
                    match op {
                        Op::Lt => x < y,
                        Op::Le => x <= y,
                        Op::Gt => x > y,
                        _ => x >= y,
                    }
                }
            })
        }
        Expr::Cond(c, a, b) => {
            if eval(c, value).truthy() {
                eval(a, value)
            } else {
                eval(b, value)
            }
        }
    }
}

/// Every option an expression reads.
pub fn names(e: &Expr, out: &mut Vec<String>) {
    match e {
        Expr::Lit(_) => {}
        Expr::Name(n) => {
            if !out.contains(n) {
                out.push(n.clone());
            }
        }
        Expr::Not(a) => names(a, out),
        Expr::Bin(_, a, b) => {
            names(a, out);
            names(b, out);
        }
        Expr::Cond(c, a, b) => {
            names(c, out);
            names(a, out);
            names(b, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(n: &str) -> Option<Kind> {
        match n {
            "fresnel" => Some(Kind::Bool),
            "scale" => Some(Kind::Number { min: 0.0, max: 1.0 }),
            "technique" => Some(Kind::Choice(vec!["full".into(), "report".into()])),
            _ => None,
        }
    }
    const NAMES: &[&str] = &["fresnel", "scale", "technique"];

    fn run(text: &str) -> Result<Value, ExprError> {
        let (e, _) = parse(text, &kinds, NAMES)?;
        Ok(eval(&e, &|n| match n {
            "fresnel" => Value::Bool(true),
            "scale" => Value::Number(0.5),
            _ => Value::Text("report".into()),
        }))
    }

    #[test]
    fn evaluates_with_precedence() {
        assert_eq!(run("fresnel && technique == full"), Ok(Value::Bool(false)));
        assert_eq!(run("!fresnel || report == technique"), Ok(Value::Bool(true)));
        assert_eq!(run("technique != 'full' && scale < 0.75"), Ok(Value::Bool(true)));
        assert_eq!(run("fresnel ? scale : 1"), Ok(Value::Number(0.5)));
        assert_eq!(run("(false || fresnel) && !(scale >= 1)"), Ok(Value::Bool(true)));
    }

    #[test]
    fn arithmetic_binds_tighter_than_comparison_and_products_than_sums() {
        assert_eq!(run("scale * 4 + 1"), Ok(Value::Number(3.0)));
        assert_eq!(run("1 + scale * 4"), Ok(Value::Number(3.0)));
        assert_eq!(run("(1 + scale) * 4"), Ok(Value::Number(6.0)));
        assert_eq!(run("8 / 2 / 2 - 1"), Ok(Value::Number(1.0)));
        assert_eq!(run("-scale + 1"), Ok(Value::Number(0.5)));
        assert_eq!(run("2-1"), Ok(Value::Number(1.0)));
        assert_eq!(run("scale * 2 == 1 && fresnel"), Ok(Value::Bool(true)));
        assert_eq!(run("fresnel ? scale + 1 : 0"), Ok(Value::Number(1.5)));
        let e = run("fresnel + 1").unwrap_err();
        assert!(e.message.contains("`+` needs a number, this is a boolean"), "{}", e.message);
        assert_eq!(e.at, 0..7);
        assert!(run("1 +").unwrap_err().message.contains("too early"));
    }

    #[test]
    fn errors_are_located() {
        let e = run("fresnel && frenel").unwrap_err();
        assert_eq!((e.at, e.unknown_name), (11..17, true));
        assert!(e.message.contains("did you mean `fresnel`"), "{}", e.message);
        let e = run("technique == fll").unwrap_err();
        assert_eq!(e.at, 13..16);
        assert!(run("fresnel &&").unwrap_err().message.contains("too early"));
        assert_eq!(run("fresnel & x").unwrap_err().at, 8..9);
        assert!(run("scale && fresnel").unwrap_err().message.contains("needs a boolean"));
        assert!(run("fresnel == scale").unwrap_err().message.contains("compares"));
    }
}
