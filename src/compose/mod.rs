//! Composition: includes, templates and options, resolved at load into the plain
//! [`GraphDesc`] that validation, planning and the GPU code understand. Each file is read
//! once into its tree; `$` references are replaced, template instances expanded and an
//! include's prefix put on names on the tree, so every value keeps where it was written,
//! and each item notes the file, the template instance and the include chain it came from:
//! every later message points at the user's own text. A pass disabled by an option is kept
//! in [`Composition::disabled`] with the options that disabled it, never culled silently.
//!
//! The steps, in order: read the root and what it includes ([`units`]); parse the options
//! and take their values from the settings ([`options`]); expand each template instance
//! (`expand.rs`); in each file, replace `$name`, `${name}` and `$(expression)` (`subst.rs`,
//! [`expr`]) and read what is left as a graph; evaluate each pass's `enabled`.

mod collisions;
mod conditional_inputs;
pub mod configs;
mod enabled;
mod expand;
pub mod expr;
mod instance_collisions;
mod items;
mod light_instances;
pub mod options;
mod prefix;
mod scope;
mod subst;
mod templates;
mod units;

pub use options::{Kind, OptionDecl, OptionState, Settings, Value};

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;

use crate::desc::GraphDesc;
use crate::diag::{Code, Diagnostic, Diagnostics, Source};
use crate::load::tree::{Kind as NodeKind, Node};
use crate::load::{parse_node, parse_skipping, read_diagnostic, ItemOrigin, Parsed, Unit};
use expand::{Expander, Instances};
use items::{rebase_paths, Fragment, Items, Made, LISTS};
use scope::Scope;
use templates::TemplateDef;
use units::{FileUnit, SECTIONS};

/// How deep instances may nest in templates: deeper is surely a mistake, and a bound keeps
/// a long chain of distinct templates from growing without end.
const MAX_NESTING: usize = 8;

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

/// Composes the graph file `source` for `settings`: every include read, every template
/// instance expanded, every `$` reference replaced and every pass's `enabled` evaluated.
pub fn compose(source: Source, settings: &Settings) -> Result<Composed, Diagnostics> {
    let root = Unit::read(source, true);
    if let Err(e) = &root.read {
        return Err(Diagnostics(vec![read_diagnostic(&root, e, "Graph")]));
    }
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
    let templates = declared_templates(&units, &mut diags);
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
    let expander = Expander { units: &units, templates: &templates, options: &options, root: &root, own: &own };
    let (mut items, head, instances) = expand_units(&expander, &mut diags);
    collisions::check(&units, &items, &instances, &mut diags);
    let disabled = enabled::apply(&mut items, &options, &mut diags);
    let Some((desc, root_fields)) = head else {
        return Err(diags);
    };
    if diags.has_errors() {
        return Err(diags);
    }
    let expanded = light_instances::expand(&mut items.passes, &items.textures);
    let option_names: Vec<&str> = options.iter().map(|o| o.decl.name.as_str()).collect();
    let scope = Scope { options: &options, args: &[], prefix: "" };
    let changed = conditional_inputs::resolve(&mut items, &scope, &option_names, &mut diags);
    if diags.has_errors() {
        return Err(diags);
    }
    let rewritten = expanded || changed || root_fields.is_some();
    let parsed = finish(desc, items, &root, &units, root_fields, rewritten);
    let composition = Composition {
        defines: options.iter().filter_map(|o| o.decl.define_for(&o.value)).collect(),
        options,
        disabled,
        origins: parsed.1,
        files: units.iter().map(|u| u.unit.source.path.clone()).collect(),
        instances: instances.list,
        instance_parents: instances.parents,
        made_by: parsed.2,
    };
    Ok(Composed { parsed: parsed.0, composition })
}

/// Every template the files declare, named with their file's prefix; a name declared twice
/// is an error.
fn declared_templates(units: &[FileUnit], diags: &mut Diagnostics) -> Vec<TemplateDef> {
    let mut out: Vec<TemplateDef> = Vec::new();
    for (ui, u) in units.iter().enumerate() {
        for mut t in templates::templates_of(u, ui, diags) {
            if u.auto_prefix {
                t.name = format!("{}{}", u.prefix, t.name);
            }
            if let Some(first) = out.iter().find(|f| f.name == t.name) {
                let at = format!("templates[{}].name", t.index);
                let first_at = units[first.unit].unit.place(&format!("templates[{}].name", first.index));
                diags.push(
                    u.unit
                        .error(Code::DuplicateName, &at, format!("template `{}` is declared twice", t.name))
                        .with_note(format!("first declared at {first_at}")),
                );
                continue;
            }
            out.push(t);
        }
    }
    out
}

/// Every file's instances and own items, in order; the root's description and, where
/// composition rewrote it, the node its own fields were read from.
fn expand_units(x: &Expander<'_>, diags: &mut Diagnostics) -> (Items, Option<(GraphDesc, Option<Node>)>, Instances) {
    let mut items = Items::default();
    let mut head = None;
    let mut instances = Instances::default();
    for (ui, u) in x.units.iter().enumerate() {
        if u.templates_only {
            continue;
        }
        let scope = Scope { options: x.options, args: &[], prefix: &u.prefix };
        // Instances first, so that the file's references to what they make are known; their
        // items still follow the file's own.
        let mut made = Items::default();
        for mut inst in templates::instances_of(u, ui, diags) {
            if u.auto_prefix {
                inst.name = format!("{}{}", u.prefix, inst.name);
            }
            if let Err(e) = x.instantiate(&inst, &scope, &[], &mut made, &mut instances) {
                diags.extend(e);
            }
        }
        let mut names = x.own[ui].clone();
        if u.auto_prefix {
            names.extend(made.names().filter_map(|n| n.strip_prefix(u.prefix.as_str())).map(str::to_owned));
        }
        match expand_file(u, ui == 0, &scope, &names, x.root, &mut items) {
            Ok(Some(desc)) => head = Some(desc),
            Ok(None) => {}
            Err(e) => diags.extend(e),
        }
        items.append(made);
    }
    (items, head, instances)
}

/// The names a file declares itself (its textures, samplers, pipelines and passes), before
/// any prefix; a name that cannot be read is left out (its errors come when it is expanded).
fn own_names(u: &FileUnit, scope: &Scope<'_>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let Some(tree) = u.unit.root() else { return out };
    for list in LISTS {
        let Some(NodeKind::List(nodes)) = tree.field(list).map(|n| &n.kind) else { continue };
        for name in nodes.iter().filter_map(|n| n.field("name")) {
            if let Some(s) = scope.substitute(&u.unit, name, &[]).ok().as_ref().and_then(Node::as_str) {
                out.insert(s.to_owned());
            }
        }
    }
    out
}

/// Every option the files declare, each checked: unique names, defaults of their own type.
fn declared_options(units: &[FileUnit], diags: &mut Diagnostics) -> Vec<(OptionDecl, usize, usize)> {
    let mut out: Vec<(OptionDecl, usize, usize)> = Vec::new();
    for (ui, u) in units.iter().enumerate() {
        let Some(node) = u.section("options").filter(|_| !u.templates_only) else { continue };
        let decls: Vec<OptionDecl> = match parse_node(&u.unit, node) {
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

/// Reads one file's own items (everything but its composition sections) into `items`;
/// returns the root's description, with the node its fields were read from where
/// composition rewrote the file (references, a prefix).
fn expand_file(
    u: &FileUnit,
    is_root: bool,
    scope: &Scope<'_>,
    names: &BTreeSet<String>,
    root: &Arc<Unit>,
    items: &mut Items,
) -> Result<Option<(GraphDesc, Option<Node>)>, Diagnostics> {
    let Some(tree) = u.unit.root() else { return Ok(None) };
    let rewrite = u.auto_prefix || u.unit.read.as_ref().is_ok_and(|r| r.refs);
    let node = if rewrite {
        let mut node = scope.substitute(&u.unit, tree, &SECTIONS)?;
        if u.auto_prefix {
            prefix::apply(&mut node, names, &u.prefix);
        }
        Some(node)
    } else {
        None
    };
    let origin = Arc::new(ItemOrigin { unit: u.unit.clone(), notes: u.notes.clone(), made_by: None });
    if is_root {
        let mut g: GraphDesc = match &node {
            Some(n) => parse_node(&u.unit, n),
            None => parse_skipping(&u.unit, tree, &SECTIONS),
        }?;
        let made = Made {
            textures: std::mem::take(&mut g.textures),
            samplers: std::mem::take(&mut g.samplers),
            pipelines: std::mem::take(&mut g.pipelines),
            passes: std::mem::take(&mut g.passes),
            node,
        };
        let fields = items.add(made, &origin);
        return Ok(Some((g, fields)));
    }
    let f: Fragment = match &node {
        Some(n) => parse_node(&u.unit, n),
        None => parse_skipping(&u.unit, tree, &SECTIONS),
    }?;
    let _ = (f.scene, f.output);
    let mut made = Made { textures: f.textures, samplers: f.samplers, pipelines: f.pipelines, passes: f.passes, node };
    rebase_paths(&u.unit.source.path, &root.source.path, &mut made);
    items.add(made, &origin);
    Ok(None)
}

/// The composed description, located: through the tree of what composition made where it
/// changed anything, else through the root file's own tree; with each pass's origin and
/// what instances made.
fn finish(
    mut desc: GraphDesc,
    items: Items,
    root: &Arc<Unit>,
    units: &[FileUnit],
    root_fields: Option<Node>,
    rewritten: bool,
) -> (Parsed<GraphDesc>, BTreeMap<String, String>, MadeByName) {
    let mut made_by = MadeByName::default();
    for t in &items.textures {
        if let Some(m) = &t.origin.made_by {
            made_by.textures.insert(t.desc.name.clone(), m.instance);
        }
    }
    for p in &items.passes {
        if let Some(m) = &p.origin.made_by {
            made_by.passes.insert(p.desc.name().to_owned(), m.instance);
        }
    }
    // Built at once (sorted, then filled): a thousand inserts one by one cost twice as much.
    let origins: BTreeMap<String, String> =
        items.passes.iter().map(|p| (p.desc.name().to_owned(), p.describe("passes"))).collect();
    let as_written = !rewritten && items.as_written(root);
    let tree = (!as_written).then(|| items::composed_tree(root, root_fields.as_ref(), &items));
    desc.textures = items.textures.into_iter().map(|i| i.desc).collect();
    desc.samplers = items.samplers.into_iter().map(|i| i.desc).collect();
    desc.pipelines = items.pipelines.into_iter().map(|i| i.desc).collect();
    desc.passes = items.passes.into_iter().map(|i| i.desc).collect();
    let parsed = match tree {
        None => Parsed::from_unit(desc, root.clone()),
        Some(tree) => {
            let any = units.iter().any(|u| u.unit.read.as_ref().is_ok_and(|r| r.duplicate_keys));
            let keys = if any { crate::load::lookup::duplicate_keys(&tree) } else { Vec::new() };
            Parsed::composed(desc, root.clone(), tree, keys)
        }
    };
    (parsed, origins, made_by)
}
