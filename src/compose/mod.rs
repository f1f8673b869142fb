//! Composition: includes, templates and options, resolved at load into the plain
//! [`GraphDesc`] that validation, planning and the GPU code understand. Each generated item
//! remembers where it was written (the file, the template instance, the include chain), so
//! every later message points at the user's own text; a pass disabled by an option is kept
//! in [`Composition::disabled`] with the options that disabled it, never culled silently.
//!
//! The steps, in order: read the root and what it includes ([`units`]); parse the options
//! and take their values from the settings ([`options`]); in each file, replace `$name`,
//! `${name}` and `$(expression)` ([`subst`], [`expr`]) and parse what is left as a graph;
//! expand each template instance ([`templates`]); evaluate each pass's `enabled`.

mod conditional_inputs;
pub mod configs;
pub mod expr;
mod instance_collisions;
mod light_instances;
pub mod options;
mod part;
mod prefix;
mod skim;
pub mod subst;
pub mod templates;
mod units;

pub use options::{Kind, OptionDecl, OptionState, Settings, Value};

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;

use serde::Deserialize;

use crate::desc::{GraphDesc, PassDesc, PipelineDesc, SamplerDesc, TextureDesc, TextureKind};
use crate::diag::{Code, Diagnostic, Diagnostics, Source};
use crate::load::{ItemOrigin, MadeBy, NamedAt, Origins, Parsed, Unit};
use crate::names::did_you_mean;
use subst::{substitute, Reference, Substituted};
use templates::{ParamKind, TemplateDef};
use units::FileUnit;

/// What composition made of a graph file, beside the plain description.
#[derive(Clone, Debug, Default)]
pub struct Composition {
    /// Every declared option with its value in this configuration.
    pub options: Vec<OptionState>,
    /// Passes whose `enabled` is false in this configuration.
    pub disabled: Vec<DisabledPass>,
    /// Where each pass of the composed graph was written, by pass name.
    pub origins: BTreeMap<String, String>,
    /// Every graph file read: the root first, then what it includes.
    pub files: Vec<PathBuf>,
    /// The shader defines the options' values make.
    pub defines: Vec<String>,
    /// The template instances: (instance, template).
    pub instances: Vec<(String, String)>,
    /// For each of `instances`, the instance whose template holds it, if it is nested.
    pub instance_parents: Vec<Option<usize>>,
    /// The passes and textures instances made, by name: the index in `instances` of the
    /// innermost instance that made each.
    pub made_by: MadeByName,
}

/// What template instances made, by item name.
#[derive(Clone, Debug, Default)]
pub struct MadeByName {
    /// Pass names to instance indices.
    pub passes: BTreeMap<String, usize>,
    /// Texture names to instance indices.
    pub textures: BTreeMap<String, usize>,
}

/// A pass left out of this configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct DisabledPass {
    /// Its name.
    pub name: String,
    /// Where it was written.
    pub origin: String,
    /// Its `enabled` expression.
    pub enabled: String,
    /// The options the expression reads, with their values (`fresnel=false`).
    pub disabled_by: Vec<String>,
}

/// A composed graph: the plain description, located, and what composition made of it.
#[derive(Debug)]
pub struct Composed {
    /// The description, with origins for messages.
    pub parsed: Parsed<GraphDesc>,
    /// Options, disabled passes, origins.
    pub composition: Composition,
}

/// An included file's graph: like a graph file, with every field optional.
#[derive(Deserialize)]
#[serde(rename = "Graph", deny_unknown_fields)]
struct Fragment {
    #[serde(default)]
    scene: Option<String>,
    #[serde(default)]
    output: Option<String>,
    #[serde(default)]
    textures: Vec<TextureDesc>,
    #[serde(default)]
    samplers: Vec<SamplerDesc>,
    #[serde(default)]
    pipelines: Vec<PipelineDesc>,
    #[serde(default)]
    passes: Vec<PassDesc>,
}

/// A template's body, once its parameters are replaced.
#[derive(Deserialize)]
#[serde(rename = "Template", deny_unknown_fields)]
struct TemplateBody {
    #[serde(default)]
    textures: Vec<TextureDesc>,
    #[serde(default)]
    samplers: Vec<SamplerDesc>,
    #[serde(default)]
    pipelines: Vec<PipelineDesc>,
    #[serde(default)]
    passes: Vec<PassDesc>,
}

/// The items gathered so far, each with its origin.
#[derive(Default)]
struct Items {
    textures: Vec<(TextureDesc, ItemOrigin)>,
    samplers: Vec<(SamplerDesc, ItemOrigin)>,
    pipelines: Vec<(PipelineDesc, ItemOrigin)>,
    passes: Vec<(PassDesc, ItemOrigin)>,
}

impl Items {
    fn append(&mut self, other: Items) {
        self.textures.extend(other.textures);
        self.samplers.extend(other.samplers);
        self.pipelines.extend(other.pipelines);
        self.passes.extend(other.passes);
    }

    /// Every item's name.
    fn names(&self) -> impl Iterator<Item = &str> {
        let t = self.textures.iter().map(|(t, _)| t.name.as_str());
        let s = self.samplers.iter().map(|(s, _)| s.name.as_str());
        let p = self.pipelines.iter().map(|(p, _)| p.name());
        t.chain(s).chain(p).chain(self.passes.iter().map(|(p, _)| p.name()))
    }
}

/// The names a file declares itself (its textures, samplers, pipelines and passes), before
/// any prefix; empty where it cannot be read (its errors come when it is expanded).
fn own_names(u: &FileUnit, scope: &Scope<'_>) -> BTreeSet<String> {
    let text = part::cut(&u.unit, 0..u.unit.source.text.len(), &u.section_extents());
    let Ok(subst) = substitute(&text, &mut |r| scope.resolve(r)) else { return BTreeSet::new() };
    let source = Source::new(u.unit.source.path.clone(), subst.text);
    let Ok(f) = crate::load::parse_str::<Fragment>(source, "Graph").map(|p| p.value) else { return BTreeSet::new() };
    let mut out: BTreeSet<String> = f.textures.into_iter().map(|t| t.name).collect();
    out.extend(f.samplers.into_iter().map(|s| s.name));
    out.extend(f.pipelines.iter().map(|p| p.name().to_owned()));
    out.extend(f.passes.iter().map(|p| p.name().to_owned()));
    out
}

/// Two items of one kind with one name, one of them renamed by an include's prefix: located
/// at the later, with where the other is and what the name was written as; else one of them
/// made by a template instance: located where the instance's name was written.
fn collisions(units: &[FileUnit], items: &Items, instances: &Instances, diags: &mut Diagnostics) {
    let prefixed = |o: &ItemOrigin| units.iter().find(|u| Arc::ptr_eq(&u.unit, &o.unit)).filter(|u| u.auto_prefix);
    let mut check = |kind: &str, named: Vec<(&str, &ItemOrigin)>| {
        for (i, (name, o)) in named.iter().enumerate() {
            let Some((_, first)) = named[..i].iter().find(|(n, _)| n == name) else { continue };
            let (a, b) = (prefixed(first), prefixed(o));
            let Some(u) = b.or(a) else { continue };
            let mut d = o
                .unit
                .error(Code::PrefixCollision, &format!("{}.name", o.path), format!("two {kind} are named `{name}`"))
                .with_note(format!("the other is at {}", describe_origin(first)));
            let written = name.strip_prefix(u.prefix.as_str()).unwrap_or(name);
            d.help = Some(format!(
                "`{written}` in {} becomes `{name}` by the include's prefix `{}`: rename one of them",
                u.unit.source.path.display(),
                u.prefix
            ));
            d.notes.extend(o.notes.iter().cloned());
            diags.push(d);
        }
    };
    check("textures", items.textures.iter().map(|(t, o)| (t.name.as_str(), o)).collect());
    check("samplers", items.samplers.iter().map(|(s, o)| (s.name.as_str(), o)).collect());
    check("pipelines", items.pipelines.iter().map(|(p, o)| (p.name(), o)).collect());
    check("passes", items.passes.iter().map(|(p, o)| (p.name(), o)).collect());
    instance_collisions::check(items, instances, &|a, b| prefixed(a).or(prefixed(b)).is_some(), diags);
}

/// A parameter's value in one instance: in a value position, and inside a string.
struct Arg {
    name: String,
    kind: ParamKind,
    value: String,
    plain: String,
    /// Where a name it holds was written: the argument, or the outer one it passed through.
    at: Option<Arc<NamedAt>>,
}

/// What `$` references can name in one piece of text.
struct Scope<'a> {
    options: &'a [OptionState],
    args: &'a [Arg],
    prefix: &'a str,
}

impl Scope<'_> {
    fn option(&self, name: &str) -> Option<&OptionState> {
        self.options.iter().find(|o| o.decl.name == name)
    }

    fn kind(&self, name: &str) -> Option<Kind> {
        if let Some(a) = self.args.iter().find(|a| a.name == name) {
            return match a.kind {
                ParamKind::Bool => Some(Kind::Bool),
                ParamKind::Number => Some(Kind::Number { min: f64::MIN, max: f64::MAX }),
                _ => None,
            };
        }
        self.option(name).map(|o| o.decl.kind.clone())
    }

    fn value(&self, name: &str) -> Value {
        if let Some(a) = self.args.iter().find(|a| a.name == name) {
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

    fn resolve(&self, r: Reference<'_>) -> Result<String, (Code, String)> {
        // `${name}` is the plain text wherever it stands.
        let r = Reference { in_string: r.in_string || r.braced, ..r };
        if r.is_expr {
            let names = self.names();
            let (e, _) = expr::parse(r.text, &|n| self.kind(n), &names)
                .map_err(|e| (if e.unknown_name { Code::UnknownOption } else { Code::ExpressionSyntax }, e.message))?;
            let v = expr::eval(&e, &|n| self.value(n));
            return Ok(if r.in_string { v.to_string() } else { v.ron() });
        }
        if let Some(a) = self.args.iter().find(|a| a.name == r.text) {
            return Ok(if r.in_string { a.plain.clone() } else { a.value.clone() });
        }
        if r.text == "prefix" {
            return Ok(if r.in_string { self.prefix.to_owned() } else { format!("{:?}", self.prefix) });
        }
        if let Some(o) = self.option(r.text) {
            return Ok(if r.in_string { o.value.to_string() } else { o.value.ron() });
        }
        let names = self.names();
        let hint =
            did_you_mean(r.text, names.iter().copied()).map_or(String::new(), |n| format!("; did you mean `{n}`?"));
        Err((Code::UnknownOption, format!("`${}` names no option or template parameter{hint}", r.text)))
    }

    fn substitute(&self, unit: &Unit, text: &str) -> Result<Substituted, Diagnostics> {
        self.substitute_noting(unit, text).map(|(s, _)| s)
    }

    /// As `substitute`, with the place of the name the text takes from a template parameter:
    /// a parameter other than `name` first (`"$reflection"`), else `name` (`"${name}_depth"`).
    fn substitute_noting(&self, unit: &Unit, text: &str) -> Result<(Substituted, Option<Arc<NamedAt>>), Diagnostics> {
        let mut read = Vec::new();
        let s = substitute(text, &mut |r| {
            if !r.is_expr {
                read.push(r.text.to_owned());
            }
            self.resolve(r)
        })
        .map_err(|errors| {
            Diagnostics(errors.into_iter().map(|e| part::error_at(unit, e.code, e.at, e.message)).collect())
        })?;
        let arg = |n: &String| self.args.iter().find(|a| &a.name == n && a.at.is_some());
        let from = read.iter().filter(|n| *n != "name").find_map(arg).or_else(|| read.iter().find_map(arg));
        Ok((s, from.and_then(|a| a.at.clone())))
    }
}

/// Composes the graph file `source` for `settings`: every include read, every template
/// instance expanded, every `$` reference replaced and every pass's `enabled` evaluated.
pub fn compose(source: Source, settings: &Settings) -> Result<Composed, Diagnostics> {
    let root = unit(source);
    let mut diags = Diagnostics::default();
    let units = units::collect(root.clone(), &mut diags);
    let options = declared_options(&units, &mut diags);
    let options = match set_options(&root, options, settings) {
        Ok(o) => o,
        Err(e) => {
            diags.extend(e);
            return Err(diags);
        }
    };

    let mut items = Items::default();
    let mut head: Option<GraphDesc> = None;
    let mut templates: Vec<TemplateDef> = Vec::new();
    for (ui, u) in units.iter().enumerate() {
        for mut t in templates::templates_of(u, ui, &mut diags) {
            if u.auto_prefix {
                t.name = format!("{}{}", u.prefix, t.name);
            }
            if let Some(first) = templates.iter().find(|f| f.name == t.name) {
                diags.push(
                    u.unit
                        .error(
                            Code::DuplicateName,
                            &format!("templates[{}].name", t.index),
                            format!("template `{}` is declared twice", t.name),
                        )
                        .with_note(format!(
                            "first declared at {}",
                            units[first.unit].unit.place(&format!("templates[{}].name", first.index))
                        )),
                );
                continue;
            }
            templates.push(t);
        }
    }
    let own: Vec<BTreeSet<String>> = units
        .iter()
        .map(|u| {
            let scope = Scope { options: &options, args: &[], prefix: &u.prefix };
            if u.auto_prefix && !u.templates_only {
                own_names(u, &scope)
            } else {
                BTreeSet::new()
            }
        })
        .collect();
    let mut instances = Instances::default();
    let expander = Expander { units: &units, templates: &templates, options: &options, root: &root, own: &own };
    for (ui, u) in units.iter().enumerate() {
        if u.templates_only {
            continue;
        }
        let scope = Scope { options: &options, args: &[], prefix: &u.prefix };
        // Instances first, so that the file's references to what they make are known; their
        // items still follow the file's own.
        let mut made = Items::default();
        for mut inst in templates::instances_of(u, ui, &mut diags) {
            if u.auto_prefix {
                inst.name = format!("{}{}", u.prefix, inst.name);
            }
            if let Err(e) = expander.instantiate(&inst, &scope, &[], &mut made, &mut instances) {
                diags.extend(e);
            }
        }
        let mut names = own[ui].clone();
        if u.auto_prefix {
            names.extend(made.names().filter_map(|n| n.strip_prefix(u.prefix.as_str())).map(str::to_owned));
        }
        match expand_file(u, ui == 0, &scope, &names, &root, &mut items) {
            Ok(Some(desc)) => head = Some(desc),
            Ok(None) => {}
            Err(e) => diags.extend(e),
        }
        items.append(made);
    }
    collisions(&units, &items, &instances, &mut diags);
    let disabled = apply_enabled(&mut items, &options, &mut diags);
    let Some(mut desc) = head else {
        return Err(diags);
    };
    if diags.has_errors() {
        return Err(diags);
    }

    let declared = items.passes.len();
    light_instances::expand(&mut items.passes, &items.textures);
    let option_names: Vec<&str> = options.iter().map(|o| o.decl.name.as_str()).collect();
    let scope = Scope { options: &options, args: &[], prefix: "" };
    let kept_inputs = conditional_inputs::resolve(&mut items.passes, &scope, &option_names, &mut diags);
    if diags.has_errors() {
        return Err(diags);
    }
    let mut origins = Origins::default();
    // Instances shift the passes' indices, dropped inputs their inputs': messages find their
    // text through origins.
    let mut trivial = items.passes.len() == declared && kept_inputs.iter().all(Option::is_none);
    for (i, kept) in kept_inputs.iter().enumerate() {
        let Some(kept) = kept else { continue };
        let origin = &items.passes[i].1;
        for (now, &(written, inside)) in kept.iter().enumerate() {
            let path = format!("{}.inputs[{written}]{}", origin.path, if inside { ".input" } else { "" });
            let o = ItemOrigin { path, ..origin.clone() };
            origins.items.insert(format!("passes[{i}].inputs[{now}]"), o);
        }
    }
    let mut record = |kind: &str, i: usize, o: ItemOrigin| {
        let key = format!("{kind}[{i}]");
        trivial &= Arc::ptr_eq(&o.unit, &root) && o.path == key && o.notes.is_empty();
        origins.items.insert(key, o);
    };
    let mut pass_origins = BTreeMap::new();
    let mut made_by = MadeByName::default();
    for (t, o) in &items.textures {
        if let Some(m) = &o.made_by {
            made_by.textures.insert(t.name.clone(), m.instance);
        }
    }
    for (p, o) in &items.passes {
        if let Some(m) = &o.made_by {
            made_by.passes.insert(p.name().to_owned(), m.instance);
        }
    }
    desc.textures = items.textures.into_iter().enumerate().map(|(i, (t, o))| (record("textures", i, o), t).1).collect();
    desc.samplers = items.samplers.into_iter().enumerate().map(|(i, (s, o))| (record("samplers", i, o), s).1).collect();
    desc.pipelines =
        items.pipelines.into_iter().enumerate().map(|(i, (p, o))| (record("pipelines", i, o), p).1).collect();
    desc.passes = items
        .passes
        .into_iter()
        .enumerate()
        .map(|(i, (p, o))| {
            pass_origins.insert(p.name().to_owned(), describe_origin(&o));
            record("passes", i, o);
            p
        })
        .collect();
    let mut parsed = Parsed::with_scan_text(desc, root.source.clone(), root.scan_text());
    // References change the text: spans of the written text would be read wrongly.
    trivial &= !root.source.text.contains('$');
    if !trivial {
        parsed.origins = Some(Arc::new(origins));
    }
    let defines = options.iter().filter_map(|o| o.decl.define_for(&o.value)).collect();
    let composition = Composition {
        options,
        disabled,
        origins: pass_origins,
        files: units.iter().map(|u| u.unit.source.path.clone()).collect(),
        defines,
        instances: instances.list,
        instance_parents: instances.parents,
        made_by,
    };
    Ok(Composed { parsed, composition })
}

/// A file's unit, its expressions masked for the span scanner.
fn unit(source: Source) -> Arc<Unit> {
    let scan = subst::mask(&source.text);
    Unit::new(source, scan)
}

/// `file:line:col` of an item, with its instance and include notes.
fn describe_origin(o: &ItemOrigin) -> String {
    let mut s = o.unit.place(&o.path);
    for n in &o.notes {
        s.push_str("; ");
        s.push_str(n);
    }
    s
}

/// Every option the files declare, each checked: unique names, defaults of their own type.
fn declared_options(units: &[FileUnit], diags: &mut Diagnostics) -> Vec<(OptionDecl, usize, usize)> {
    let mut out: Vec<(OptionDecl, usize, usize)> = Vec::new();
    for (ui, u) in units.iter().enumerate() {
        let Some(f) = u.section("options").filter(|_| !u.templates_only) else { continue };
        let text = part::cut(&u.unit, f.value.clone(), &[]);
        let decls: Vec<OptionDecl> = match part::parse(&u.unit, text, None, "list of options") {
            Ok(d) => d,
            Err(e) => {
                diags.extend(e);
                continue;
            }
        };
        for (i, d) in decls.into_iter().enumerate() {
            if out.iter().any(|(o, _, _)| o.name == d.name) {
                diags.push(u.unit.error(
                    Code::DuplicateName,
                    &format!("options[{i}].name"),
                    format!("option `{}` is declared twice", d.name),
                ));
                continue;
            }
            // Kept even when wrong, so that its uses are not reported as naming nothing.
            if let Err(e) = d.kind.check(&d.default) {
                diags.push(u.unit.error(
                    Code::OptionValue,
                    &format!("options[{i}].default"),
                    format!("the default of option `{}`: {e}", d.name),
                ));
            }
            out.push((d, ui, i));
        }
    }
    out
}

/// The options' values: the settings' where given, else the defaults. A setting naming no
/// option, or of the wrong type, is an error about the graph file.
fn set_options(
    root: &Unit,
    decls: Vec<(OptionDecl, usize, usize)>,
    settings: &Settings,
) -> Result<Vec<OptionState>, Diagnostics> {
    let plain: Vec<OptionDecl> = decls.iter().map(|d| d.0.clone()).collect();
    let mut errors: Vec<Diagnostic> = options::unknown_settings(&plain, settings)
        .into_iter()
        .map(|m| Diagnostic::file(Code::UnknownOption, &root.source.path, m))
        .collect();
    let mut out = Vec::new();
    for decl in plain {
        let value = match settings.values.get(&decl.name) {
            Some(text) => match decl.kind.parse(text) {
                Ok(v) => v,
                Err(e) => {
                    errors.push(Diagnostic::file(
                        Code::OptionValue,
                        &root.source.path,
                        format!("option `{}` ({}) set to `{text}`: {e}", decl.name, decl.kind.describe()),
                    ));
                    continue;
                }
            },
            None => decl.default.clone(),
        };
        out.push(OptionState { decl, value });
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(Diagnostics(errors))
    }
}

/// Parses one file's own items (everything but its composition sections) into `items`;
/// returns the root's description.
fn expand_file(
    u: &FileUnit,
    is_root: bool,
    scope: &Scope<'_>,
    names: &BTreeSet<String>,
    root: &Arc<Unit>,
    items: &mut Items,
) -> Result<Option<GraphDesc>, Diagnostics> {
    let text = part::cut(&u.unit, 0..u.unit.source.text.len(), &u.section_extents());
    let mut subst = scope.substitute(&u.unit, &text)?;
    if u.auto_prefix {
        subst = prefix::apply(&subst.text, names, &u.prefix).after(subst);
    }
    let origin = |path: String| ItemOrigin { unit: u.unit.clone(), path, notes: u.notes.clone(), made_by: None };
    let changed = subst.changed();
    let text = subst.text.clone();
    let sub = changed.then_some(&subst);
    if is_root {
        let mut g: GraphDesc = part::parse(&u.unit, text, sub, "Graph")?;
        push_all(
            items,
            std::mem::take(&mut g.textures),
            std::mem::take(&mut g.samplers),
            std::mem::take(&mut g.pipelines),
            std::mem::take(&mut g.passes),
            "",
            &origin,
        );
        return Ok(Some(g));
    }
    let f: Fragment = part::parse(&u.unit, text, sub, "Graph")?;
    let _ = (f.scene, f.output);
    let (mut textures, mut pipelines) = (f.textures, f.pipelines);
    rebase_paths(&u.unit.source.path, &root.source.path, &mut textures, &mut pipelines);
    push_all(items, textures, f.samplers, pipelines, f.passes, "", &origin);
    Ok(None)
}

fn push_all(
    items: &mut Items,
    textures: Vec<TextureDesc>,
    samplers: Vec<SamplerDesc>,
    pipelines: Vec<PipelineDesc>,
    passes: Vec<PassDesc>,
    at: &str,
    origin: &dyn Fn(String) -> ItemOrigin,
) {
    items.textures.extend(textures.into_iter().enumerate().map(|(i, t)| (t, origin(format!("{at}textures[{i}]")))));
    items.samplers.extend(samplers.into_iter().enumerate().map(|(i, s)| (s, origin(format!("{at}samplers[{i}]")))));
    items.pipelines.extend(pipelines.into_iter().enumerate().map(|(i, p)| (p, origin(format!("{at}pipelines[{i}]")))));
    items.passes.extend(passes.into_iter().enumerate().map(|(i, p)| (p, origin(format!("{at}passes[{i}]")))));
}

/// Paths written in an included file, rewritten as the root would write them.
fn rebase_paths(
    from: &std::path::Path,
    root: &std::path::Path,
    textures: &mut [TextureDesc],
    pipelines: &mut [PipelineDesc],
) {
    if from == root {
        return;
    }
    for t in textures {
        if let TextureKind::Image(file) = &mut t.kind {
            *file = units::rebase(from, root, file);
        }
    }
    for p in pipelines {
        let shader = match p {
            PipelineDesc::Render(r) => &mut r.shader,
            PipelineDesc::Compute(c) => &mut c.shader,
        };
        *shader = units::rebase(from, root, shader);
    }
}

/// How deep instances may nest in templates: deeper is surely a mistake, and a bound keeps
/// a long chain of distinct templates from growing without end.
const MAX_NESTING: usize = 8;

/// One instance on the way from the file to the instance being expanded.
struct Step {
    template: String,
    /// "in `pond_reflection`, an instance of template `...` at file:line:col".
    note: String,
    /// Its index in the list of instances.
    instance: usize,
}

/// The instances expanded so far, in order.
#[derive(Default)]
struct Instances {
    /// (instance, template).
    list: Vec<(String, String)>,
    /// The instance each is nested in.
    parents: Vec<Option<usize>>,
}

/// What expanding instances reads: the files, their templates, the options.
struct Expander<'a> {
    units: &'a [FileUnit],
    templates: &'a [TemplateDef],
    options: &'a [OptionState],
    root: &'a Arc<Unit>,
    /// Each file's own names, where its include prefixes them.
    own: &'a [BTreeSet<String>],
}

impl Expander<'_> {
    /// Expands one instance into `items`, and the instances its template holds after it.
    /// `outer` resolves `$` references in the instance's name and arguments (the options at
    /// the top of a file, the enclosing instance's parameters inside a template); `chain` is
    /// the instances it is nested in, outermost first.
    fn instantiate(
        &self,
        inst: &templates::InstanceDef,
        outer: &Scope<'_>,
        chain: &[Step],
        items: &mut Items,
        instances: &mut Instances,
    ) -> Result<(), Diagnostics> {
        let here = &self.units[inst.unit];
        let path = |field: &str| format!("{}instances[{}].{field}", inst.at, inst.index);
        let with_chain = |mut d: Diagnostic| {
            d.notes.extend(chain.iter().rev().map(|s| s.note.clone()));
            d
        };
        // In a prefixed file, a template of the same file is named with the prefix.
        let prefixed = format!("{}{}", here.prefix, inst.template);
        let local = here.auto_prefix && self.templates.iter().any(|t| t.unit == inst.unit && t.name == prefixed);
        let wanted = if local { &prefixed } else { &inst.template };
        let Some(def) = self.templates.iter().find(|t| &t.name == wanted) else {
            let templates = self.templates;
            let mut d = here.unit.error(
                Code::UnknownTemplate,
                &path("template"),
                format!("unknown template `{}`", inst.template),
            );
            d.help = Some(match did_you_mean(&inst.template, templates.iter().map(|t| t.name.as_str())) {
                Some(n) => format!("did you mean `{n}`?"),
                None if templates.is_empty() => "no file of this graph declares a template".into(),
                None => format!(
                    "the templates are {}",
                    templates.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(", ")
                ),
            });
            return Err(Diagnostics(vec![with_chain(d)]));
        };
        if chain.iter().any(|s| s.template == def.name) {
            let mut names: Vec<&str> = chain.iter().map(|s| s.template.as_str()).collect();
            names.push(&def.name);
            let from = names.iter().position(|n| *n == def.name).unwrap_or(0);
            let d = here
                .unit
                .error(
                    Code::TemplateCycle,
                    &path("template"),
                    format!("template `{}` instantiates itself: {}", def.name, names[from..].join(" -> ")),
                )
                .with_help("a template may hold instances of other templates only");
            return Err(Diagnostics(vec![with_chain(d)]));
        }
        if chain.len() >= MAX_NESTING {
            let d = here.unit.error(
                Code::TemplateDepth,
                &path("template"),
                format!("instances nest more than {MAX_NESTING} templates deep"),
            );
            return Err(Diagnostics(vec![with_chain(d)]));
        }
        let written = || Arc::new(NamedAt { unit: here.unit.clone(), at: inst.name_at.clone() });
        let (name, named_at) = if chain.is_empty() {
            (inst.name.clone(), written())
        } else {
            // Inside a template the name is usually derived: `"${name}_reflection"`, or a
            // parameter's (`"$reflection"`); it is then named where that was written.
            let text = part::cut(&here.unit, inst.name_at.clone(), &[]);
            let (s, from) = outer
                .substitute_noting(&here.unit, &text)
                .map_err(|e| Diagnostics(e.0.into_iter().map(with_chain).collect()))?;
            let name = ron::from_str::<String>(s.text.trim()).unwrap_or_else(|_| inst.name.clone());
            (name, from.unwrap_or_else(written))
        };
        let mut errors = Vec::new();
        let mut args = vec![Arg {
            name: "name".into(),
            kind: ParamKind::Name,
            value: format!("{name:?}"),
            plain: name.clone(),
            at: Some(named_at.clone()),
        }];
        for (key, key_at, value_at) in &inst.args {
            let Some(param) = def.params.iter().find(|p| &p.name == key && p.name != "name") else {
                let names: Vec<&str> = def.params.iter().skip(1).map(|p| p.name.as_str()).collect();
                let hint = match did_you_mean(key, names.iter().copied()) {
                    Some(n) => format!("did you mean `{n}`?"),
                    None => format!("its parameters are {}", names.join(", ")),
                };
                errors.push(
                    part::error_at(
                        &here.unit,
                        Code::UnknownParameter,
                        key_at.clone(),
                        format!("template `{}` has no parameter `{key}`", def.name),
                    )
                    .with_help(hint),
                );
                continue;
            };
            // Typed arguments pass through: `$plane` in a value position is `"pond"` here.
            let text = part::cut(&here.unit, value_at.clone(), &[]);
            let (raw, from) = match outer.substitute_noting(&here.unit, &text) {
                Ok((s, from)) => (s.text.trim().to_owned(), from),
                Err(e) => {
                    errors.extend(e.0);
                    continue;
                }
            };
            let at = from.or_else(|| Some(Arc::new(NamedAt { unit: here.unit.clone(), at: value_at.clone() })));
            match param.kind.check(&raw) {
                Ok((_, plain)) if param.kind == ParamKind::Name && self.own[inst.unit].contains(&plain) => {
                    // A name of the prefixed file's own: the prefixed item.
                    let plain = format!("{}{plain}", here.prefix);
                    args.push(Arg { name: key.clone(), kind: param.kind, value: format!("{plain:?}"), plain, at })
                }
                Ok((value, plain)) => args.push(Arg { name: key.clone(), kind: param.kind, value, plain, at }),
                Err(e) => errors.push(part::error_at(
                    &here.unit,
                    Code::ParameterType,
                    value_at.clone(),
                    format!("parameter `{key}` of template `{}`: {e}", def.name),
                )),
            }
        }
        let home = &self.units[def.unit];
        for p in def.params.iter().skip(1) {
            if args.iter().any(|a| a.name == p.name) || inst.args.iter().any(|(k, _, _)| *k == p.name) {
                continue;
            }
            match (&p.default, &p.default_at) {
                // A default that uses `$name` or the options: read in this instance.
                (Some(d), Some(d_at)) if d.contains('$') => {
                    let scope = Scope { options: self.options, args: &args[..1], prefix: &home.prefix };
                    let text = part::cut(&home.unit, d_at.clone(), &[]);
                    let in_default = |d: Diagnostic| {
                        d.with_note(format!(
                            "in the default of parameter `{}`, for `{name}`, an instance of template `{}` at {}",
                            p.name,
                            def.name,
                            here.unit.place(&path("name"))
                        ))
                    };
                    match scope.substitute_noting(&home.unit, &text) {
                        Ok((s, from)) => match p.kind.check(s.text.trim()) {
                            Ok((value, plain)) => {
                                args.push(Arg { name: p.name.clone(), kind: p.kind, value, plain, at: from })
                            }
                            Err(e) => errors.push(in_default(part::error_at(
                                &home.unit,
                                Code::ParameterType,
                                d_at.clone(),
                                format!("the default of parameter `{}`: {e}", p.name),
                            ))),
                        },
                        Err(e) => errors.extend(e.0.into_iter().map(in_default)),
                    }
                }
                (Some(d), _) => match p.kind.check(d) {
                    Ok((value, plain)) => args.push(Arg { name: p.name.clone(), kind: p.kind, value, plain, at: None }),
                    Err(e) => errors.push(here.unit.error(Code::ParameterType, &path("template"), e)),
                },
                (None, _) => errors.push(here.unit.error(
                    Code::UnknownParameter,
                    &path("name"),
                    format!("instance `{name}` does not give parameter `{}` of template `{}`", p.name, def.name),
                )),
            }
        }
        if !errors.is_empty() {
            return Err(Diagnostics(errors.into_iter().map(with_chain).collect()));
        }
        let scope = Scope { options: self.options, args: &args, prefix: &home.prefix };
        let text = part::cut(&home.unit, def.item.clone(), &def.head);
        let note = format!("in `{name}`, an instance of template `{}` at {}", def.name, here.unit.place(&path("name")));
        let in_body =
            |e: Diagnostics| Diagnostics(e.0.into_iter().map(|d| with_chain(d.with_note(note.clone()))).collect());
        let mut subst = scope.substitute(&home.unit, &text).map_err(in_body)?;
        if home.auto_prefix {
            subst = prefix::apply(&subst.text, &self.own[def.unit], &home.prefix).after(subst);
        }
        let body: TemplateBody =
            part::parse(&home.unit, subst.text.clone(), Some(&subst), "Template").map_err(in_body)?;
        let mut notes = vec![note.clone()];
        notes.extend(chain.iter().rev().map(|s| s.note.clone()));
        notes.extend(home.notes.iter().cloned());
        let me = instances.list.len();
        instances.list.push((name, def.name.clone()));
        instances.parents.push(chain.last().map(|s| s.instance));
        let made_by = MadeBy { instance: me, named_at };
        let origin = |p: String| ItemOrigin {
            unit: home.unit.clone(),
            path: p,
            notes: notes.clone(),
            made_by: Some(made_by.clone()),
        };
        let (mut textures, mut pipelines) = (body.textures, body.pipelines);
        rebase_paths(&home.unit.source.path, &self.root.source.path, &mut textures, &mut pipelines);
        push_all(
            items,
            textures,
            body.samplers,
            pipelines,
            body.passes,
            &format!("templates[{}].", def.index),
            &origin,
        );
        let mut inner = chain
            .iter()
            .map(|s| Step { template: s.template.clone(), note: s.note.clone(), instance: s.instance })
            .collect::<Vec<_>>();
        inner.push(Step { template: def.name.clone(), note, instance: me });
        let mut errors = Diagnostics::default();
        for nested in &def.instances {
            if let Err(e) = self.instantiate(nested, &scope, &inner, items, instances) {
                errors.extend(e);
            }
        }
        if errors.0.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }
}

/// Removes the passes whose `enabled` is false, and says which options did it.
fn apply_enabled(items: &mut Items, options: &[OptionState], diags: &mut Diagnostics) -> Vec<DisabledPass> {
    let scope = Scope { options, args: &[], prefix: "" };
    let names: Vec<&str> = options.iter().map(|o| o.decl.name.as_str()).collect();
    let mut disabled = Vec::new();
    items.passes.retain(|(pass, origin)| {
        let Some(text) = pass.enabled() else { return true };
        let at = format!("{}.enabled", origin.path);
        let locate = |code: Code, r: std::ops::Range<usize>, message: String| {
            let mut d = origin.unit.error(code, &at, message);
            // Inside the string: one past its opening quote.
            if let Some(span) = origin
                .unit
                .spans()
                .find(&at)
                .filter(|s| origin.unit.source.text.get(s.offset..s.offset + 1) == Some("\""))
            {
                let loc = origin.unit.source.locate(span.offset + 1 + r.start, (r.end - r.start).max(1));
                d.location = loc;
            }
            d.notes.extend(origin.notes.iter().cloned());
            d
        };
        match expr::parse(text, &|n| scope.kind(n), &names) {
            Ok((e, "a boolean")) => {
                if expr::eval(&e, &|n| scope.value(n)).truthy() {
                    return true;
                }
                let mut read = Vec::new();
                expr::names(&e, &mut read);
                disabled.push(DisabledPass {
                    name: pass.name().to_owned(),
                    origin: describe_origin(origin),
                    enabled: text.to_owned(),
                    disabled_by: read.iter().map(|n| format!("{n}={}", scope.value(n))).collect(),
                });
                false
            }
            Ok((_, ty)) => {
                diags.push(locate(
                    Code::ExpressionSyntax,
                    0..text.len(),
                    format!("`enabled` must be true or false; this is {ty}"),
                ));
                true
            }
            Err(e) => {
                let code = if e.unknown_name { Code::UnknownOption } else { Code::ExpressionSyntax };
                diags.push(locate(code, e.at, format!("in `enabled` of pass `{}`: {}", pass.name(), e.message)));
                true
            }
        }
    });
    disabled
}
