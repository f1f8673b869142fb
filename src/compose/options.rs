//! Graph options: declared with a type and a default, set by name from the command line, the
//! project file or the API.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;

use crate::names::did_you_mean;

/// What values an option takes.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Kind")]
pub enum Kind {
    /// `true` or `false`.
    Bool,
    /// One of these words.
    Choice(Vec<String>),
    /// A number from `min` to `max`, both included.
    Number {
        /// The least value.
        min: f64,
        /// The greatest value.
        max: f64,
    },
}

impl Kind {
    /// The kind in words, for messages and `plan`.
    pub fn describe(&self) -> String {
        match self {
            Kind::Bool => "bool".into(),
            Kind::Choice(v) => format!("one of {}", v.join(", ")),
            Kind::Number { min, max } => format!("number from {min} to {max}"),
        }
    }

    /// Parses a value written as text (`--set name=value`).
    pub fn parse(&self, text: &str) -> Result<Value, String> {
        let text = text.trim();
        match self {
            Kind::Bool => match text {
                "true" | "on" | "yes" | "1" => Ok(Value::Bool(true)),
                "false" | "off" | "no" | "0" => Ok(Value::Bool(false)),
                _ => Err(format!("`{text}` is not true or false")),
            },
            Kind::Choice(_) => self.check(&Value::Text(text.trim_matches('"').to_owned())),
            Kind::Number { .. } => text
                .parse::<f64>()
                .map_err(|_| format!("`{text}` is not a number"))
                .and_then(|n| self.check(&Value::Number(n))),
        }
    }

    /// The value, if it is one of this kind's.
    pub fn check(&self, value: &Value) -> Result<Value, String> {
        match (self, value) {
            (Kind::Bool, Value::Bool(_)) => Ok(value.clone()),
            (Kind::Choice(values), Value::Text(t)) => {
                if values.contains(t) {
                    Ok(value.clone())
                } else {
                    let hint = did_you_mean(t, values.iter().map(String::as_str))
                        .map_or(String::new(), |v| format!("; did you mean `{v}`?"));
                    Err(format!("`{t}` is not one of {}{hint}", values.join(", ")))
                }
            }
            (Kind::Number { min, max }, Value::Number(n)) => {
                if *n >= *min && *n <= *max {
                    Ok(value.clone())
                } else {
                    Err(format!("{n} is outside {min} to {max}"))
                }
            }
            _ => Err(format!("{value} is not a {}", self.describe())),
        }
    }

    /// The values every configuration check tries: both booleans, every choice, and a
    /// number's least, default and greatest values.
    pub fn domain(&self, default: &Value) -> Vec<Value> {
        match self {
            Kind::Bool => vec![Value::Bool(false), Value::Bool(true)],
            Kind::Choice(v) => v.iter().cloned().map(Value::Text).collect(),
            Kind::Number { min, max } => {
                let mut v = vec![Value::Number(*min)];
                for x in [default.number(), *max] {
                    if !v.contains(&Value::Number(x)) {
                        v.push(Value::Number(x));
                    }
                }
                v
            }
        }
    }
}

/// An option's value.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// A switch.
    Bool(bool),
    /// A number.
    Number(f64),
    /// A choice.
    Text(String),
}

impl Value {
    /// As a condition.
    pub fn truthy(&self) -> bool {
        match self {
            Value::Bool(b) => *b,
            Value::Number(n) => *n != 0.0,
            Value::Text(t) => !t.is_empty(),
        }
    }

    /// As a number.
    pub fn number(&self) -> f64 {
        match self {
            Value::Bool(b) => f64::from(u8::from(*b)),
            Value::Number(n) => *n,
            Value::Text(_) => 0.0,
        }
    }

    /// The value as RON text: a choice quoted, as in a value position of a file.
    pub fn ron(&self) -> String {
        match self {
            Value::Text(t) => format!("{t:?}"),
            other => other.to_string(),
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Number(n) if n.fract() == 0.0 && n.abs() < 1e15 => write!(f, "{}", *n as i64),
            Value::Number(n) => write!(f, "{n}"),
            Value::Text(t) => f.write_str(t),
        }
    }
}

/// An option as a graph file declares it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "Option", deny_unknown_fields)]
pub struct OptionDecl {
    /// Its name, unique in the graph and the files it includes.
    pub name: String,
    /// Its values.
    #[serde(rename = "type")]
    pub kind: Kind,
    /// Its value when nothing sets it.
    pub default: Value,
    /// What it does, shown by `plan`.
    #[serde(default)]
    pub doc: String,
    /// A shader define: for a bool, this name is defined when it is true; for a choice,
    /// `NAME_VALUE` (upper case) for its value.
    #[serde(default)]
    pub define: Option<String>,
}

impl OptionDecl {
    /// The shader define this value makes, if any.
    pub fn define_for(&self, value: &Value) -> Option<String> {
        let name = self.define.as_ref()?;
        match value {
            Value::Bool(true) => Some(name.clone()),
            Value::Text(t) => Some(format!("{name}_{}", t.to_uppercase())),
            _ => None,
        }
    }
}

/// Option values set by name, as text: from `--set`, the project file or the API.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Settings {
    /// Values by option name.
    pub values: BTreeMap<String, String>,
    /// The names whose values apply only to graphs that declare them: a project file's serve
    /// every graph the project runs, and a viewer's choice should not break a later edit that
    /// removes the option. Other names are errors where no option has them.
    pub where_declared: std::collections::BTreeSet<String>,
}

impl Settings {
    /// No option set: every option takes its default.
    pub fn none() -> Settings {
        Settings::default()
    }

    /// Sets `name` to a value written as text.
    pub fn set(mut self, name: &str, value: impl ToString) -> Settings {
        self.values.insert(name.to_owned(), value.to_string());
        self.where_declared.remove(name);
        self
    }

    /// Sets `name` for graphs that declare it; others ignore it.
    pub fn set_where_declared(mut self, name: &str, value: impl ToString) -> Settings {
        self.values.insert(name.to_owned(), value.to_string());
        self.where_declared.insert(name.to_owned());
        self
    }

    /// Parses `name=value`.
    pub fn parse_assignment(&mut self, text: &str) -> Result<(), String> {
        let (name, value) = text.split_once('=').ok_or_else(|| format!("`{text}` is not NAME=VALUE"))?;
        *self = std::mem::take(self).set(name.trim(), value.trim());
        Ok(())
    }

    /// `self` with `over`'s values taking precedence.
    pub fn overridden_by(&self, over: &Settings) -> Settings {
        over.values.iter().fold(self.clone(), |s, (k, v)| {
            if over.where_declared.contains(k) {
                s.set_where_declared(k, v)
            } else {
                s.set(k, v)
            }
        })
    }

    /// Whether `name` applies only where a graph declares it.
    pub fn where_declared(&self, name: &str) -> bool {
        self.where_declared.contains(name)
    }
}

/// A declared option with its value in one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct OptionState {
    /// The declaration.
    pub decl: OptionDecl,
    /// Its value in this configuration.
    pub value: Value,
}

/// A configuration: a value for every declared option, in declaration order.
pub fn describe(options: &[OptionState]) -> String {
    if options.is_empty() {
        return "the graph's only configuration".into();
    }
    options.iter().map(|o| format!("{}={}", o.decl.name, o.value)).collect::<Vec<_>>().join(", ")
}

/// The unknown names of `settings`, each with a "did you mean".
pub fn unknown_settings(decls: &[OptionDecl], settings: &Settings) -> Vec<String> {
    settings
        .values
        .keys()
        .filter(|k| !settings.where_declared(k) && !decls.iter().any(|d| &d.name == *k))
        .map(|k| {
            let names: Vec<&str> = decls.iter().map(|d| d.name.as_str()).collect();
            match did_you_mean(k, names.iter().copied()) {
                Some(n) => format!("unknown option `{k}`; did you mean `{n}`?"),
                None if names.is_empty() => format!("unknown option `{k}`: the graph declares no options"),
                None => format!("unknown option `{k}`; the options are {}", names.join(", ")),
            }
        })
        .collect()
}
