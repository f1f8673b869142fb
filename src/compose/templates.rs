//! Templates and their instances: a template is a set of textures, samplers, pipelines and
//! passes written once with typed parameters (`$plane`, `${name}_depth`); an instance gives
//! the parameters values and is expanded into plain items.

use std::ops::Range;

use super::part;
use super::skim;
use super::units::FileUnit;
use crate::diag::{Code, Diagnostics};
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

    /// Checks an argument written as RON: `Ok((in a value position, inside a string))`.
    pub fn check(self, raw: &str) -> Result<(String, String), String> {
        let raw = raw.trim();
        let fail = |_| format!("`{raw}` is not {}", self.describe());
        let plain = match self {
            ParamKind::Name | ParamKind::Plane => ron::from_str::<String>(raw).map_err(fail)?,
            ParamKind::Number => ron::from_str::<f64>(raw).map_err(fail)?.to_string(),
            ParamKind::Bool => ron::from_str::<bool>(raw).map_err(fail)?.to_string(),
            ParamKind::Size => ron::from_str::<crate::desc::SizeDesc>(raw).map(|_| raw.to_owned()).map_err(fail)?,
            ParamKind::Format => ron::from_str::<crate::desc::Format>(raw).map(|_| raw.to_owned()).map_err(fail)?,
            ParamKind::Color => match ron::from_str::<crate::desc::ParamValue>(raw) {
                Ok(crate::desc::ParamValue::Vector(v)) if (2..=4).contains(&v.len()) => raw.to_owned(),
                _ => return Err(format!("`{raw}` is not {}", self.describe())),
            },
        };
        Ok((raw.to_owned(), plain))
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
    pub default: Option<String>,
    /// Where the default is written.
    pub default_at: Option<Range<usize>>,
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
    /// The template's text.
    pub item: Range<usize>,
    /// The `name`, `params` and `instances` fields, blanked before the body is parsed.
    pub head: Vec<Range<usize>>,
    /// The instances of other templates it holds, expanded with each of its own instances.
    pub instances: Vec<InstanceDef>,
}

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
    pub name_at: Range<usize>,
    /// `(parameter, its key's range, its value's range)`.
    pub args: Vec<(String, Range<usize>, Range<usize>)>,
}

fn string_field(u: &FileUnit, f: &skim::Field, diags: &mut Diagnostics) -> Option<String> {
    let raw = part::text(&u.unit, &f.value);
    match ron::from_str::<String>(raw.trim()) {
        Ok(s) => Some(s),
        Err(_) => {
            diags.push(part::error_at(
                &u.unit,
                Code::WrongType,
                f.value.clone(),
                format!("`{}` must be a string", f.name),
            ));
            None
        }
    }
}

fn unknown_field(u: &FileUnit, f: &skim::Field, known: &[&str], what: &str) -> crate::diag::Diagnostic {
    let d = part::error_at(
        &u.unit,
        Code::UnknownField,
        f.name_at..f.name_at + f.name.len(),
        format!("unknown field `{}` in {what}", f.name),
    );
    match did_you_mean(&f.name, known.iter().copied()) {
        Some(k) => d.with_help(format!("did you mean `{k}`?")),
        None => d.with_help(format!("expected one of: {}", known.join(", "))),
    }
}

fn items_of(u: &FileUnit, section: &str, diags: &mut Diagnostics) -> Vec<Range<usize>> {
    let Some(field) = u.section(section) else { return Vec::new() };
    list_of(u, field, section, diags)
}

fn list_of(u: &FileUnit, field: &skim::Field, section: &str, diags: &mut Diagnostics) -> Vec<Range<usize>> {
    let src = u.unit.source.text.as_bytes();
    match skim::group_open(src, &field.value) {
        Some(open) if src[open] == b'[' => skim::list_items(src, open),
        _ => {
            diags.push(part::error_at(&u.unit, Code::WrongType, field.value.clone(), format!("`{section}` is a list")));
            Vec::new()
        }
    }
}

/// The templates a file declares.
pub fn templates_of(u: &FileUnit, unit: usize, diags: &mut Diagnostics) -> Vec<TemplateDef> {
    let src = u.unit.source.text.as_bytes();
    let mut out = Vec::new();
    for (index, item) in items_of(u, "templates", diags).into_iter().enumerate() {
        let Some(open) = skim::group_open(src, &item).filter(|&o| src[o] == b'(') else {
            diags.push(part::error_at(
                &u.unit,
                Code::WrongType,
                item.clone(),
                "a template is `(name: ..., params: [...], passes: [...])`",
            ));
            continue;
        };
        let fields = skim::struct_fields(src, open);
        let mut name = None;
        let mut params =
            vec![ParamDecl { name: "name".into(), kind: ParamKind::Name, default: None, default_at: None }];
        let mut head = Vec::new();
        let mut nested = Vec::new();
        for f in &fields {
            match f.name.as_str() {
                "name" => {
                    name = string_field(u, f, diags);
                    head.push(skim::field_extent(src, f));
                }
                "params" => {
                    head.push(skim::field_extent(src, f));
                    params.extend(params_of(u, f, diags));
                }
                "instances" => {
                    head.push(skim::field_extent(src, f));
                    let list = list_of(u, f, "instances", diags);
                    nested = instances_in(u, unit, list, &format!("templates[{index}]."), diags);
                }
                "textures" | "samplers" | "pipelines" | "passes" => {}
                _ => diags.push(unknown_field(
                    u,
                    f,
                    &["name", "params", "instances", "textures", "samplers", "pipelines", "passes"],
                    "a template",
                )),
            }
        }
        let Some(name) = name else {
            diags.push(part::error_at(&u.unit, Code::MissingField, open..open + 1, "a template needs a `name`"));
            continue;
        };
        out.push(TemplateDef { name, unit, index, params, item, head, instances: nested });
    }
    out
}

fn params_of(u: &FileUnit, field: &skim::Field, diags: &mut Diagnostics) -> Vec<ParamDecl> {
    let src = u.unit.source.text.as_bytes();
    let Some(open) = skim::group_open(src, &field.value).filter(|&o| src[o] == b'[') else {
        diags.push(part::error_at(
            &u.unit,
            Code::WrongType,
            field.value.clone(),
            "`params` is a list of `(name: \"...\", type: ...)`",
        ));
        return Vec::new();
    };
    let mut out = Vec::new();
    for item in skim::list_items(src, open) {
        let Some(open) = skim::group_open(src, &item) else { continue };
        let (mut name, mut kind, mut default) = (None, None, None);
        for f in skim::struct_fields(src, open) {
            match f.name.as_str() {
                "name" => name = string_field(u, &f, diags),
                "type" => {
                    let text = part::text(&u.unit, &f.value);
                    match KINDS.iter().find(|(k, _)| *k == text.trim()) {
                        Some((_, k)) => kind = Some(*k),
                        None => {
                            let names: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
                            let d = part::error_at(
                                &u.unit,
                                Code::UnknownVariant,
                                f.value.clone(),
                                format!("unknown parameter type `{}`", text.trim()),
                            );
                            diags.push(match did_you_mean(text.trim(), names.iter().copied()) {
                                Some(k) => d.with_help(format!("did you mean `{k}`?")),
                                None => d.with_help(format!("expected one of: {}", names.join(", "))),
                            });
                        }
                    }
                }
                "default" => default = Some(f.value.clone()),
                _ => diags.push(unknown_field(u, &f, &["name", "type", "default"], "a template parameter")),
            }
        }
        let (Some(name), Some(kind)) = (name, kind) else {
            diags.push(part::error_at(
                &u.unit,
                Code::MissingField,
                item.clone(),
                "a template parameter needs a `name` and a `type`",
            ));
            continue;
        };
        if let Some(d) = default.as_ref().filter(|d| !part::text(&u.unit, d).contains('$')) {
            if let Err(e) = kind.check(&part::text(&u.unit, d)) {
                diags.push(part::error_at(
                    &u.unit,
                    Code::ParameterType,
                    d.clone(),
                    format!("the default of parameter `{name}`: {e}"),
                ));
                continue;
            }
        }
        let text = default.as_ref().map(|d| part::text(&u.unit, d));
        out.push(ParamDecl { name, kind, default: text, default_at: default });
    }
    out
}

/// The instances a file declares at its top.
pub fn instances_of(u: &FileUnit, unit: usize, diags: &mut Diagnostics) -> Vec<InstanceDef> {
    let items = items_of(u, "instances", diags);
    instances_in(u, unit, items, "", diags)
}

/// The instances of one `instances` list, `at` saying where the list is.
fn instances_in(
    u: &FileUnit,
    unit: usize,
    items: Vec<Range<usize>>,
    at: &str,
    diags: &mut Diagnostics,
) -> Vec<InstanceDef> {
    let src = u.unit.source.text.as_bytes();
    let mut out = Vec::new();
    for (index, item) in items.into_iter().enumerate() {
        let Some(open) = skim::group_open(src, &item).filter(|&o| src[o] == b'(') else {
            diags.push(part::error_at(
                &u.unit,
                Code::WrongType,
                item.clone(),
                "an instance is `(template: \"...\", name: \"...\", args: {...})`",
            ));
            continue;
        };
        let (mut name, mut template, mut args) = (None, None, Vec::new());
        let mut name_at = open..open + 1;
        for f in skim::struct_fields(src, open) {
            match f.name.as_str() {
                "name" => {
                    name = string_field(u, &f, diags);
                    name_at = f.value.clone();
                }
                "template" => template = string_field(u, &f, diags),
                "args" => match skim::group_open(src, &f.value).filter(|&o| src[o] == b'{') {
                    Some(open) => args = skim::map_entries(src, open),
                    None => diags.push(part::error_at(
                        &u.unit,
                        Code::WrongType,
                        f.value.clone(),
                        "`args` is a map: `{\"plane\": \"pond\"}`",
                    )),
                },
                _ => diags.push(unknown_field(u, &f, &["template", "name", "args"], "an instance")),
            }
        }
        let (Some(name), Some(template)) = (name, template) else {
            diags.push(part::error_at(
                &u.unit,
                Code::MissingField,
                open..open + 1,
                "an instance needs a `template` and a `name`",
            ));
            continue;
        };
        out.push(InstanceDef { name, template, unit, index, at: at.to_owned(), name_at, args });
    }
    out
}
