//! Templates and their instances, read from a file's tree: a template is a set of textures,
//! samplers, pipelines and passes written once with typed parameters (`$plane`,
//! `${name}_depth`); an instance gives the parameters values and is expanded into plain
//! items (`expand.rs`).

use super::units::FileUnit;
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::load::lookup::key_text;
use crate::load::print::to_ron;
use crate::load::tree::{Field, Kind, Node, Span};
use crate::load::Unit;
use crate::names::did_you_mean;

/// What a template parameter holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// Any name (a texture, a pass, a tag).
    Name,
    /// A scene plane's name.
    Plane,
    /// A number.
    Number,
    /// `true` or `false`.
    Bool,
    /// A texture size: `Output`, `Scale(f)`, `Fixed(w, h)`.
    Size,
    /// A texture format.
    Format,
    /// A tuple of 2 to 4 numbers.
    Color,
}

const KINDS: [(&str, ParamKind); 7] = [
    ("Name", ParamKind::Name),
    ("Plane", ParamKind::Plane),
    ("Number", ParamKind::Number),
    ("Bool", ParamKind::Bool),
    ("Size", ParamKind::Size),
    ("Format", ParamKind::Format),
    ("Color", ParamKind::Color),
];

impl ParamKind {
    fn describe(self) -> &'static str {
        match self {
            ParamKind::Name => "a name (a string)",
            ParamKind::Plane => "a plane's name (a string)",
            ParamKind::Number => "a number",
            ParamKind::Bool => "true or false",
            ParamKind::Size => "a size (`Output`, `Scale(f)` or `Fixed(w, h)`)",
            ParamKind::Format => "a texture format (`Rgba8UnormSrgb`, ...)",
            ParamKind::Color => "a tuple of 2 to 4 numbers",
        }
    }

    /// Checks an argument: `Ok((in a value position, inside a string))`.
    pub fn check(self, value: &Node) -> Result<(Node, String), String> {
        use crate::load::tree::Kind as K;
        let raw = to_ron(value);
        let fail = || format!("`{raw}` is not {}", self.describe());
        let read = |ok: bool| if ok { Ok(raw.clone()) } else { Err(fail()) };
        let de = |v: &Node| crate::load::parse_value::<crate::desc::ParamValue>(v);
        let plain = match (self, &value.kind) {
            (ParamKind::Name | ParamKind::Plane, K::Str(s)) => s.to_string(),
            (ParamKind::Bool, K::Bool(b)) => b.to_string(),
            (ParamKind::Number, _) => crate::load::parse_value::<f64>(value).map_err(|_| fail())?.to_string(),
            (ParamKind::Size, _) => read(crate::load::parse_value::<crate::desc::SizeDesc>(value).is_ok())?,
            (ParamKind::Format, _) => read(crate::load::parse_value::<crate::desc::Format>(value).is_ok())?,
            (ParamKind::Color, _) => {
                read(matches!(de(value), Ok(crate::desc::ParamValue::Vector(v)) if (2..=4).contains(&v.len())))?
            }
            _ => return Err(fail()),
        };
        Ok((value.clone(), plain))
    }
}

/// A template parameter.
#[derive(Clone, Debug)]
pub struct ParamDecl {
    /// Its name, as `$name` in the body.
    pub name: String,
    /// Its type.
    pub kind: ParamKind,
    /// Its default, as written, if it has one. It may use `$name` and the options
    /// (`"${name}_reflection"`): it is then checked with each instance.
    pub default: Option<Node>,
}

/// A template as a file declares it.
#[derive(Clone, Debug)]
pub struct TemplateDef {
    /// Its name.
    pub name: String,
    /// The file it is in (an index into the units).
    pub unit: usize,
    /// Its index in that file's `templates`.
    pub index: usize,
    /// Its parameters (`name`, the instance's name, is always there).
    pub params: Vec<ParamDecl>,
    /// The instances of other templates it holds, expanded with each of its own instances.
    pub instances: Vec<InstanceDef>,
}

/// The fields of a template that are not its body.
pub const HEAD: [&str; 3] = ["name", "params", "instances"];

/// An instance as a file declares it.
#[derive(Clone, Debug)]
pub struct InstanceDef {
    /// Its name, `$name` in the template.
    pub name: String,
    /// The template's name.
    pub template: String,
    /// The file it is in.
    pub unit: usize,
    /// Its index in its `instances` list.
    pub index: usize,
    /// Where its list is: `""` at the top of the file, `templates[i].` inside a template.
    pub at: String,
    /// Its name's value, as written (inside a template it may hold `${name}`).
    pub name_node: Node,
    /// `(parameter, where its key was written, its value)`.
    pub args: Vec<(String, Span, Node)>,
}

/// A string field's text (a string with references is taken as written), or an error.
fn string_field(u: &FileUnit, f: &Field, diags: &mut Diagnostics) -> Option<String> {
    match &f.value.kind {
        Kind::Str(s) => Some(s.to_string()),
        Kind::Text(_) => Some(crate::load::parse_value::<String>(&f.value).unwrap_or_default()),
        _ => {
            diags.push(u.unit.error_over(Code::WrongType, f.value.span, format!("`{}` must be a string", f.name)));
            None
        }
    }
}

fn unknown_field(unit: &Unit, f: &Field, known: &[&str], what: &str) -> Diagnostic {
    let d = unit.error_over(Code::UnknownField, f.name_span, format!("unknown field `{}` in {what}", f.name));
    match did_you_mean(&f.name, known.iter().copied()) {
        Some(k) => d.with_help(format!("did you mean `{k}`?")),
        None => d.with_help(format!("expected one of: {}", known.join(", "))),
    }
}

/// The items of a list, or an error saying what the section is.
fn list<'a>(unit: &Unit, value: &'a Node, section: &str, diags: &mut Diagnostics) -> &'a [Node] {
    match &value.kind {
        Kind::List(items) => items,
        _ => {
            diags.push(unit.error_over(Code::WrongType, value.span, format!("`{section}` is a list")));
            &[]
        }
    }
}

/// A struct's fields: `(a: 1)`, `Name(a: 1)`, `()`; `None` for anything else.
fn fields_of(node: &Node) -> Option<&[Field]> {
    match &node.kind {
        Kind::Struct(_, fields) => Some(fields),
        Kind::Tuple(_, _) => Some(&[]),
        _ => None,
    }
}

/// The templates a file declares.
pub fn templates_of(u: &FileUnit, unit: usize, diags: &mut Diagnostics) -> Vec<TemplateDef> {
    let Some(section) = u.section("templates") else { return Vec::new() };
    let mut out = Vec::new();
    for (index, item) in list(&u.unit, section, "templates", diags).iter().enumerate() {
        let Some(fields) = fields_of(item) else {
            let message = "a template is `(name: ..., params: [...], passes: [...])`";
            diags.push(u.unit.error_over(Code::WrongType, item.span, message));
            continue;
        };
        let mut name = None;
        let mut params = vec![ParamDecl { name: "name".into(), kind: ParamKind::Name, default: None }];
        let mut nested = Vec::new();
        for f in fields {
            match &*f.name {
                "name" => name = string_field(u, f, diags),
                "params" => params.extend(params_of(u, &f.value, diags)),
                "instances" => {
                    let items = list(&u.unit, &f.value, "instances", diags);
                    nested = instances_in(u, unit, items, &format!("templates[{index}]."), diags);
                }
                "textures" | "samplers" | "pipelines" | "passes" => {}
                _ => diags.push(unknown_field(
                    &u.unit,
                    f,
                    &["name", "params", "instances", "textures", "samplers", "pipelines", "passes"],
                    "a template",
                )),
            }
        }
        let Some(name) = name else {
            diags.push(u.unit.error_at(Code::MissingField, item.span.start as usize, 1, "a template needs a `name`"));
            continue;
        };
        out.push(TemplateDef { name, unit, index, params, instances: nested });
    }
    out
}

fn params_of(u: &FileUnit, value: &Node, diags: &mut Diagnostics) -> Vec<ParamDecl> {
    let Kind::List(items) = &value.kind else {
        let message = "`params` is a list of `(name: \"...\", type: ...)`";
        diags.push(u.unit.error_over(Code::WrongType, value.span, message));
        return Vec::new();
    };
    let mut out = Vec::new();
    for item in items {
        let Some(fields) = fields_of(item) else { continue };
        let (mut name, mut kind, mut default) = (None, None, None);
        for f in fields {
            match &*f.name {
                "name" => name = string_field(u, f, diags),
                "type" => kind = param_kind(&u.unit, &f.value, diags),
                "default" => default = Some(f.value.clone()),
                _ => diags.push(unknown_field(&u.unit, f, &["name", "type", "default"], "a template parameter")),
            }
        }
        let (Some(name), Some(kind)) = (name, kind) else {
            let message = "a template parameter needs a `name` and a `type`";
            diags.push(u.unit.error_over(Code::MissingField, item.span, message));
            continue;
        };
        if let Some(d) = default.as_ref().filter(|d| !d.has_refs()) {
            if let Err(e) = kind.check(d) {
                let message = format!("the default of parameter `{name}`: {e}");
                diags.push(u.unit.error_over(Code::ParameterType, d.span, message));
                continue;
            }
        }
        out.push(ParamDecl { name, kind, default });
    }
    out
}

fn param_kind(unit: &Unit, value: &Node, diags: &mut Diagnostics) -> Option<ParamKind> {
    let text = to_ron(value);
    if let Some((_, k)) = KINDS.iter().find(|(k, _)| *k == text) {
        return Some(*k);
    }
    let names: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
    let d = unit.error_over(Code::UnknownVariant, value.span, format!("unknown parameter type `{text}`"));
    diags.push(match did_you_mean(&text, names.iter().copied()) {
        Some(k) => d.with_help(format!("did you mean `{k}`?")),
        None => d.with_help(format!("expected one of: {}", names.join(", "))),
    });
    None
}

/// The instances a file declares at its top.
pub fn instances_of(u: &FileUnit, unit: usize, diags: &mut Diagnostics) -> Vec<InstanceDef> {
    let Some(section) = u.section("instances") else { return Vec::new() };
    let items = list(&u.unit, section, "instances", diags);
    instances_in(u, unit, items, "", diags)
}

/// The instances of one `instances` list, `at` saying where the list is.
fn instances_in(u: &FileUnit, unit: usize, items: &[Node], at: &str, diags: &mut Diagnostics) -> Vec<InstanceDef> {
    let mut out = Vec::new();
    for (index, item) in items.iter().enumerate() {
        let Some(fields) = fields_of(item) else {
            let message = "an instance is `(template: \"...\", name: \"...\", args: {...})`";
            diags.push(u.unit.error_over(Code::WrongType, item.span, message));
            continue;
        };
        let (mut name, mut template, mut args) = (None, None, Vec::new());
        let mut name_node = Node::new(Span { end: item.span.start + 1, ..item.span }, Kind::Tuple(None, Vec::new()));
        for f in fields {
            match &*f.name {
                "name" => {
                    name = string_field(u, f, diags);
                    name_node = f.value.clone();
                }
                "template" => template = string_field(u, f, diags),
                "args" => match &f.value.kind {
                    Kind::Map(entries) => {
                        args = entries
                            .iter()
                            .map(|e| {
                                let key = key_text(&e.key).map_or_else(|| to_ron(&e.key), str::to_owned);
                                (key, e.key.span, e.value.clone())
                            })
                            .collect()
                    }
                    _ => diags.push(u.unit.error_over(
                        Code::WrongType,
                        f.value.span,
                        "`args` is a map: `{\"plane\": \"pond\"}`",
                    )),
                },
                _ => diags.push(unknown_field(&u.unit, f, &["template", "name", "args"], "an instance")),
            }
        }
        let (Some(name), Some(template)) = (name, template) else {
            let message = "an instance needs a `template` and a `name`";
            diags.push(u.unit.error_at(Code::MissingField, item.span.start as usize, 1, message));
            continue;
        };
        out.push(InstanceDef { name, template, unit, index, at: at.to_owned(), name_node, args });
    }
    out
}

/// The node of template `index` of a file, if the file has it.
pub fn template_node(u: &FileUnit, index: usize) -> Option<&Node> {
    match &u.section("templates")?.kind {
        Kind::List(items) => items.get(index),
        _ => None,
    }
}
