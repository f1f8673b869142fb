//! What `$` references can name in one piece of a graph: the options, an instance's
//! parameters (`$name` among them), and `$prefix`; and a tree's references replaced in
//! that scope ([`Scope::substitute`]).

use std::sync::Arc;

use super::expr;
use super::options::{Kind, OptionState, Value};
use super::subst::{substitute, Put};
use super::templates::ParamKind;
use crate::diag::{Code, Diagnostics};
use crate::load::tree::{self, Node, RefForm, Reference};
use crate::load::{NamedAt, Unit};
use crate::names::did_you_mean;

/// A parameter's value in one instance.
pub(super) struct Arg {
    /// The parameter.
    pub name: String,
    /// Its type.
    pub kind: ParamKind,
    /// The value, for a value position.
    pub value: Node,
    /// The value as plain text, for inside a string.
    pub plain: String,
    /// Where a name it holds was written: the argument, or the outer one it passed through.
    pub at: Option<Arc<NamedAt>>,
}

/// What `$` references can name in one piece of a graph.
pub(super) struct Scope<'a> {
    /// The options, with their values.
    pub options: &'a [OptionState],
    /// An instance's parameters (the first is `name`), or none.
    pub args: &'a [Arg],
    /// What `$prefix` stands for.
    pub prefix: &'a str,
}

/// An option's value as a node.
fn value_node(v: &Value) -> Node {
    let kind = match v {
        Value::Bool(b) => tree::Kind::Bool(*b),
        Value::Number(_) => tree::Kind::Number(v.to_string().into()),
        Value::Text(t) => tree::Kind::Str(t.as_str().into()),
    };
    Node::new(tree::Span::default(), kind)
}

impl Scope<'_> {
    fn option(&self, name: &str) -> Option<&OptionState> {
        self.options.iter().find(|o| o.decl.name == name)
    }

    fn arg(&self, name: &str) -> Option<&Arg> {
        self.args.iter().find(|a| a.name == name)
    }

    /// The type of a name in expressions.
    pub fn kind(&self, name: &str) -> Option<Kind> {
        if let Some(a) = self.arg(name) {
            return match a.kind {
                ParamKind::Bool => Some(Kind::Bool),
                ParamKind::Number => Some(Kind::Number { min: f64::MIN, max: f64::MAX }),
                _ => None,
            };
        }
        self.option(name).map(|o| o.decl.kind.clone())
    }

    /// The value of a name in expressions.
    pub fn value(&self, name: &str) -> Value {
        if let Some(a) = self.arg(name) {
            return match a.kind {
                ParamKind::Bool => Value::Bool(a.plain == "true"),
                _ => Value::Number(a.plain.parse().unwrap_or(0.0)),
            };
        }
        self.option(name).map_or(Value::Bool(false), |o| o.value.clone())
    }

    fn names(&self) -> Vec<&str> {
        let mut n: Vec<&str> = self.args.iter().map(|a| a.name.as_str()).collect();
        n.extend(self.options.iter().map(|o| o.decl.name.as_str()));
        n.push("prefix");
        n
    }

    /// What a reference stands for, in a value position or inside a string, and what it
    /// named.
    pub fn resolve(&self, r: &Reference, in_string: bool) -> Result<(Put, String), (Code, String)> {
        // `${name}` is the plain text wherever it stands.
        let in_string = in_string || r.form == RefForm::Braced;
        let put = |text: String, value: Node| if in_string { Put::Text(text) } else { Put::Value(value) };
        if r.form == RefForm::Expr {
            let names = self.names();
            let (e, _) = expr::parse(&r.text, &|n| self.kind(n), &names)
                .map_err(|e| (if e.unknown_name { Code::UnknownOption } else { Code::ExpressionSyntax }, e.message))?;
            let v = expr::eval(&e, &|n| self.value(n));
            return Ok((put(v.to_string(), value_node(&v)), format!("the expression `{}`", r.text)));
        }
        if let Some(a) = self.arg(&r.text) {
            let instance = self.args.first().map_or("", |n| n.plain.as_str());
            return Ok((put(a.plain.clone(), a.value.clone()), format!("parameter `{}` of `{instance}`", a.name)));
        }
        if &*r.text == "prefix" {
            let value = Node::new(tree::Span::default(), tree::Kind::Str(self.prefix.into()));
            return Ok((put(self.prefix.to_owned(), value), "the include's prefix".into()));
        }
        if let Some(o) = self.option(&r.text) {
            return Ok((put(o.value.to_string(), value_node(&o.value)), format!("option `{}`", o.decl.name)));
        }
        let names = self.names();
        let hint =
            did_you_mean(&r.text, names.iter().copied()).map_or(String::new(), |n| format!("; did you mean `{n}`?"));
        Err((Code::UnknownOption, format!("`${}` names no option or template parameter{hint}", r.text)))
    }

    /// `node` with its references replaced (the fields of its struct named in `skip` left
    /// out); errors are placed in `unit`, where `node` was written.
    pub fn substitute(&self, unit: &Unit, node: &Node, skip: &[&str]) -> Result<Node, Diagnostics> {
        self.substitute_noting(unit, node, skip).map(|(n, _)| n)
    }

    /// As `substitute`, with the place of the name the value takes from a template
    /// parameter: a parameter other than `name` first (`"$reflection"`), else `name`
    /// (`"${name}_depth"`).
    pub fn substitute_noting(
        &self,
        unit: &Unit,
        node: &Node,
        skip: &[&str],
    ) -> Result<(Node, Option<Arc<NamedAt>>), Diagnostics> {
        let mut read = Vec::new();
        let mut errors = Vec::new();
        let out = substitute(
            node,
            skip,
            &mut |r, in_string| {
                if r.form != RefForm::Expr {
                    read.push(r.text.to_string());
                }
                self.resolve(r, in_string)
            },
            &mut errors,
        );
        if !errors.is_empty() {
            return Err(Diagnostics(errors.into_iter().map(|e| unit.error_over(e.code, e.span, e.message)).collect()));
        }
        let arg = |n: &String| self.args.iter().find(|a| &a.name == n && a.at.is_some());
        let from = read.iter().filter(|n| *n != "name").find_map(arg).or_else(|| read.iter().find_map(arg));
        Ok((out, from.and_then(|a| a.at.clone())))
    }
}
