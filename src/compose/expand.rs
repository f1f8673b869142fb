//! Template instances expanded into items: the template found (and cycles and depth
//! caught), the instance's name and arguments read in the scope around it, the template's
//! body substituted on the tree and read, and the instances the template holds expanded
//! after it, in its scope. Every made item remembers its instance and where that
//! instance's name was written.

use std::collections::BTreeSet;
use std::sync::Arc;

use super::items::{rebase_paths, Items, Made, TemplateBody};
use super::options::OptionState;
use super::scope::{Arg, Scope};
use super::templates::{self, InstanceDef, ParamKind, TemplateDef, HEAD};
use super::units::FileUnit;
use super::{prefix, MAX_NESTING};
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::load::{ItemOrigin, MadeBy, NamedAt, Unit};
use crate::names::did_you_mean;

/// One instance on the way from the file to the instance being expanded.
pub(super) struct Step {
    pub template: String,
    /// "in `pond_reflection`, an instance of template `...` at file:line:col".
    pub note: String,
    /// Its index in the list of instances.
    pub instance: usize,
}

/// The instances expanded so far, in order.
#[derive(Default)]
pub(super) struct Instances {
    /// (instance, template).
    pub list: Vec<(String, String)>,
    /// The instance each is nested in.
    pub parents: Vec<Option<usize>>,
}

/// What expanding instances reads: the files, their templates, the options.
pub(super) struct Expander<'a> {
    pub units: &'a [FileUnit],
    pub templates: &'a [TemplateDef],
    pub options: &'a [OptionState],
    pub root: &'a Arc<Unit>,
    /// Each file's own names, where its include prefixes them.
    pub own: &'a [BTreeSet<String>],
}

/// An instance on its way: where it is, the chain it is in.
struct At<'a> {
    inst: &'a InstanceDef,
    here: &'a FileUnit,
    chain: &'a [Step],
}

impl At<'_> {
    fn path(&self, field: &str) -> String {
        format!("{}instances[{}].{field}", self.inst.at, self.inst.index)
    }

    fn with_chain(&self, mut d: Diagnostic) -> Diagnostic {
        d.notes.extend(self.chain.iter().rev().map(|s| s.note.clone()));
        d
    }

    fn fail(&self, d: Diagnostic) -> Diagnostics {
        Diagnostics(vec![self.with_chain(d)])
    }

    fn all(&self, e: Diagnostics) -> Diagnostics {
        Diagnostics(e.0.into_iter().map(|d| self.with_chain(d)).collect())
    }
}

impl Expander<'_> {
    /// Expands one instance into `items`, and the instances its template holds after it.
    /// `outer` resolves `$` references in the instance's name and arguments (the options at
    /// the top of a file, the enclosing instance's parameters inside a template); `chain` is
    /// the instances it is nested in, outermost first.
    pub fn instantiate(
        &self,
        inst: &InstanceDef,
        outer: &Scope<'_>,
        chain: &[Step],
        items: &mut Items,
        instances: &mut Instances,
    ) -> Result<(), Diagnostics> {
        let at = At { inst, here: &self.units[inst.unit], chain };
        let def = self.template(&at)?;
        let (name, named_at) = self.name(&at, outer)?;
        let args = self.arguments(&at, def, outer, &name, named_at.clone())?;
        let home = &self.units[def.unit];
        let scope = Scope { options: self.options, args: &args, prefix: &home.prefix };
        let place = at.here.unit.place(&at.path("name"));
        let note = format!("in `{name}`, an instance of template `{}` at {place}", def.name);
        let made = self.body(&at, def, &scope, &note)?;
        let mut notes = vec![note.clone()];
        notes.extend(chain.iter().rev().map(|s| s.note.clone()));
        notes.extend(home.notes.iter().cloned());
        let me = instances.list.len();
        instances.list.push((name, def.name.clone()));
        instances.parents.push(chain.last().map(|s| s.instance));
        let made_by = Some(MadeBy { instance: me, named_at });
        items.add(made, &Arc::new(ItemOrigin { unit: home.unit.clone(), notes, made_by }));
        let mut inner: Vec<Step> = chain
            .iter()
            .map(|s| Step { template: s.template.clone(), note: s.note.clone(), instance: s.instance })
            .collect();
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

    /// The template an instance names: in a prefixed file, a template of the same file is
    /// named with the prefix. A template that instantiates itself, or instances nested too
    /// deep, are errors.
    fn template(&self, at: &At<'_>) -> Result<&TemplateDef, Diagnostics> {
        let (inst, here) = (at.inst, at.here);
        let prefixed = format!("{}{}", here.prefix, inst.template);
        let local = here.auto_prefix && self.templates.iter().any(|t| t.unit == inst.unit && t.name == prefixed);
        let wanted = if local { &prefixed } else { &inst.template };
        let Some(def) = self.templates.iter().find(|t| &t.name == wanted) else {
            let templates = self.templates;
            let message = format!("unknown template `{}`", inst.template);
            let mut d = here.unit.error(Code::UnknownTemplate, &at.path("template"), message);
            d.help = Some(match did_you_mean(&inst.template, templates.iter().map(|t| t.name.as_str())) {
                Some(n) => format!("did you mean `{n}`?"),
                None if templates.is_empty() => "no file of this graph declares a template".into(),
                None => format!(
                    "the templates are {}",
                    templates.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(", ")
                ),
            });
            return Err(at.fail(d));
        };
        if at.chain.iter().any(|s| s.template == def.name) {
            let mut names: Vec<&str> = at.chain.iter().map(|s| s.template.as_str()).collect();
            names.push(&def.name);
            let from = names.iter().position(|n| *n == def.name).unwrap_or(0);
            let message = format!("template `{}` instantiates itself: {}", def.name, names[from..].join(" -> "));
            let d = here.unit.error(Code::TemplateCycle, &at.path("template"), message);
            return Err(at.fail(d.with_help("a template may hold instances of other templates only")));
        }
        if at.chain.len() >= MAX_NESTING {
            let message = format!("instances nest more than {MAX_NESTING} templates deep");
            return Err(at.fail(here.unit.error(Code::TemplateDepth, &at.path("template"), message)));
        }
        Ok(def)
    }

    /// The instance's name and where it was decided. Inside a template the name is usually
    /// derived (`"${name}_reflection"`) or a parameter's (`"$reflection"`), and is then named
    /// where that was written.
    fn name(&self, at: &At<'_>, outer: &Scope<'_>) -> Result<(String, Arc<NamedAt>), Diagnostics> {
        let (inst, here) = (at.inst, at.here);
        let written = || Arc::new(NamedAt { unit: here.unit.clone(), at: inst.name_node.span });
        if at.chain.is_empty() {
            return Ok((inst.name.clone(), written()));
        }
        let (node, from) = outer.substitute_noting(&here.unit, &inst.name_node, &[]).map_err(|e| at.all(e))?;
        let name = node.as_str().map_or_else(|| inst.name.clone(), str::to_owned);
        Ok((name, from.unwrap_or_else(written)))
    }

    /// The instance's arguments, `name` first, each checked against its parameter's type;
    /// the defaults of the parameters it does not give.
    fn arguments(
        &self,
        at: &At<'_>,
        def: &TemplateDef,
        outer: &Scope<'_>,
        name: &str,
        named_at: Arc<NamedAt>,
    ) -> Result<Vec<Arg>, Diagnostics> {
        let value = crate::load::tree::Node::new(named_at.at, crate::load::tree::Kind::Str(name.into()));
        let first =
            Arg { name: "name".into(), kind: ParamKind::Name, value, plain: name.to_owned(), at: Some(named_at) };
        let mut args = vec![first];
        let mut errors = Vec::new();
        for (key, key_at, value) in &at.inst.args {
            match self.argument(at, def, outer, key, *key_at, value) {
                Ok(arg) => args.push(arg),
                Err(e) => errors.extend(e.0),
            }
        }
        self.defaults(at, def, name, &mut args, &mut errors);
        if errors.is_empty() {
            Ok(args)
        } else {
            Err(at.all(Diagnostics(errors)))
        }
    }

    /// One argument: its parameter found, its value read in `outer` and checked.
    fn argument(
        &self,
        at: &At<'_>,
        def: &TemplateDef,
        outer: &Scope<'_>,
        key: &str,
        key_at: crate::load::tree::Span,
        value: &crate::load::tree::Node,
    ) -> Result<Arg, Diagnostics> {
        let (inst, here) = (at.inst, at.here);
        let Some(param) = def.params.iter().find(|p| p.name == key && p.name != "name") else {
            let names: Vec<&str> = def.params.iter().skip(1).map(|p| p.name.as_str()).collect();
            let hint = match did_you_mean(key, names.iter().copied()) {
                Some(n) => format!("did you mean `{n}`?"),
                None => format!("its parameters are {}", names.join(", ")),
            };
            let message = format!("template `{}` has no parameter `{key}`", def.name);
            return Err(Diagnostics(vec![here
                .unit
                .error_over(Code::UnknownParameter, key_at, message)
                .with_help(hint)]));
        };
        // Typed arguments pass through: `$plane` in a value position is `"pond"` here.
        let (node, from) = outer.substitute_noting(&here.unit, value, &[])?;
        let at_value = from.or_else(|| Some(Arc::new(NamedAt { unit: here.unit.clone(), at: value.span })));
        match param.kind.check(&node) {
            Ok((_, plain)) if param.kind == ParamKind::Name && self.own[inst.unit].contains(&plain) => {
                // A name of the prefixed file's own: the prefixed item.
                let plain = format!("{}{plain}", here.prefix);
                let value =
                    crate::load::tree::Node::new(node.span, crate::load::tree::Kind::Str(plain.as_str().into()));
                Ok(Arg { name: key.to_owned(), kind: param.kind, value, plain, at: at_value })
            }
            Ok((value, plain)) => Ok(Arg { name: key.to_owned(), kind: param.kind, value, plain, at: at_value }),
            Err(e) => {
                let message = format!("parameter `{key}` of template `{}`: {e}", def.name);
                Err(Diagnostics(vec![here.unit.error_over(Code::ParameterType, value.span, message)]))
            }
        }
    }

    /// The defaults of the parameters the instance does not give. A default that uses
    /// `$name` or the options is read in this instance.
    fn defaults(&self, at: &At<'_>, def: &TemplateDef, name: &str, args: &mut Vec<Arg>, errors: &mut Vec<Diagnostic>) {
        let home = &self.units[def.unit];
        for p in def.params.iter().skip(1) {
            if args.iter().any(|a| a.name == p.name) || at.inst.args.iter().any(|(k, _, _)| *k == p.name) {
                continue;
            }
            let Some(default) = &p.default else {
                let message =
                    format!("instance `{name}` does not give parameter `{}` of template `{}`", p.name, def.name);
                errors.push(at.here.unit.error(Code::UnknownParameter, &at.path("name"), message));
                continue;
            };
            if !default.has_refs() {
                match p.kind.check(default) {
                    Ok((value, plain)) => args.push(Arg { name: p.name.clone(), kind: p.kind, value, plain, at: None }),
                    Err(e) => errors.push(at.here.unit.error(Code::ParameterType, &at.path("template"), e)),
                }
                continue;
            }
            let scope = Scope { options: self.options, args: &args[..1], prefix: &home.prefix };
            let place = at.here.unit.place(&at.path("name"));
            let in_default = |d: Diagnostic| {
                d.with_note(format!(
                    "in the default of parameter `{}`, for `{name}`, an instance of template `{}` at {place}",
                    p.name, def.name
                ))
            };
            match scope.substitute_noting(&home.unit, default, &[]) {
                Ok((node, from)) => match p.kind.check(&node) {
                    Ok((value, plain)) => args.push(Arg { name: p.name.clone(), kind: p.kind, value, plain, at: from }),
                    Err(e) => {
                        let message = format!("the default of parameter `{}`: {e}", p.name);
                        errors.push(in_default(home.unit.error_over(Code::ParameterType, default.span, message)));
                    }
                },
                Err(e) => errors.extend(e.0.into_iter().map(in_default)),
            }
        }
    }

    /// The template's body with this instance's arguments, read as items.
    fn body(&self, at: &At<'_>, def: &TemplateDef, scope: &Scope<'_>, note: &str) -> Result<Made, Diagnostics> {
        let home = &self.units[def.unit];
        let in_body = |e: Diagnostics| at.all(Diagnostics(e.0.into_iter().map(|d| d.with_note(note)).collect()));
        let Some(template) = templates::template_node(home, def.index) else { return Ok(empty()) };
        let mut node = scope.substitute(&home.unit, template, &HEAD).map_err(in_body)?;
        if home.auto_prefix {
            prefix::apply(&mut node, &self.own[def.unit], &home.prefix);
        }
        let body: TemplateBody = crate::load::parse_node(&home.unit, &node).map_err(in_body)?;
        let mut made = Made {
            textures: body.textures,
            samplers: body.samplers,
            pipelines: body.pipelines,
            passes: body.passes,
            node: Some(node),
        };
        rebase_paths(&home.unit.source.path, &self.root.source.path, &mut made);
        Ok(made)
    }
}

fn empty() -> Made {
    Made { textures: Vec::new(), samplers: Vec::new(), pipelines: Vec::new(), passes: Vec::new(), node: None }
}
