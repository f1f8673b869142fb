//! Names a template instance makes that another item of their kind already has. The
//! instance's name (or the `Name` argument it was derived from) decided them, so the error
//! stands there, where the user can rename, rather than at `"$name"` in the template.

use std::sync::Arc;

use super::{describe_origin, part, Instances, Items};
use crate::diag::{Code, Diagnostics};
use crate::load::{ItemOrigin, MadeBy};

/// One item whose name an earlier item of its kind already has.
struct Taken<'a> {
    kind: &'static str,
    name: &'a str,
    other: &'a ItemOrigin,
    origin: &'a ItemOrigin,
}

/// Reports, once per place a name was written, the names made there that collide; `skip`
/// says which pairs another check reports (an include's prefix).
pub(super) fn check(
    items: &Items,
    instances: &Instances,
    skip: &dyn Fn(&ItemOrigin, &ItemOrigin) -> bool,
    diags: &mut Diagnostics,
) {
    let mut taken: Vec<(&MadeBy, Vec<Taken<'_>>)> = Vec::new();
    let t = items.textures.iter().map(|(t, o)| (t.name.as_str(), o)).collect();
    find(&mut taken, "texture", t, skip);
    let s = items.samplers.iter().map(|(s, o)| (s.name.as_str(), o)).collect();
    find(&mut taken, "sampler", s, skip);
    find(&mut taken, "pipeline", items.pipelines.iter().map(|(p, o)| (p.name(), o)).collect(), skip);
    find(&mut taken, "pass", items.passes.iter().map(|(p, o)| (p.name(), o)).collect(), skip);
    for (by, list) in taken {
        let (instance, template) = &instances.list[by.instance];
        let names: Vec<String> = list.iter().map(|t| format!("{} `{}`", t.kind, t.name)).collect();
        let mut d = part::error_at(
            &by.named_at.unit,
            Code::InstanceCollision,
            by.named_at.at.clone(),
            format!(
                "instance `{instance}` of template `{template}` makes names other items already have: {}",
                names.join(", ")
            ),
        )
        .with_help("give the instance a name that makes names of its own");
        let first = &list[0];
        // Whichever of the two the instance made, the other is where the name was first taken.
        let other = if first.origin.made_by.as_ref().is_some_and(|m| m.instance == by.instance) {
            first.other
        } else {
            first.origin
        };
        d.notes.push(format!("the other {} `{}` is at {}", first.kind, first.name, describe_origin(other)));
        let mine = if std::ptr::eq(other, first.other) { first.origin } else { first.other };
        d.notes.extend(mine.notes.iter().cloned());
        diags.push(d);
    }
}

/// The items of one kind whose names an earlier item has, grouped by where their instance
/// was named.
fn find<'a>(
    taken: &mut Vec<(&'a MadeBy, Vec<Taken<'a>>)>,
    kind: &'static str,
    named: Vec<(&'a str, &'a ItemOrigin)>,
    skip: &dyn Fn(&ItemOrigin, &ItemOrigin) -> bool,
) {
    for (i, &(name, o)) in named.iter().enumerate() {
        let Some(&(_, other)) = named[..i].iter().find(|(n, _)| *n == name) else { continue };
        if skip(other, o) {
            continue;
        }
        // The later item's instance where it has one: its name is the one that came second.
        let Some(by) = o.made_by.as_ref().or(other.made_by.as_ref()) else { continue };
        let t = Taken { kind, name, other, origin: o };
        match taken.iter_mut().find(|(b, _)| Arc::ptr_eq(&b.named_at, &by.named_at)) {
            Some((_, list)) => list.push(t),
            None => taken.push((by, vec![t])),
        }
    }
}
