//! Names a template instance makes that another item of their kind already has. The
//! instance's name (or the `Name` argument it was derived from) decided them, so the error
//! stands there, where the user can rename, rather than at `"$name"` in the template.

use std::sync::Arc;

use super::expand::Instances;
use super::items::{describe, Named};
use crate::diag::{Code, Diagnostics};
use crate::load::{ItemOrigin, MadeBy};

/// One item whose name an earlier item of its kind already has.
struct Taken<'a> {
    kind: &'static str,
    name: &'a str,
    other: &'a Named<'a>,
    item: &'a Named<'a>,
}

/// The singular of a list's name, for messages.
fn kind_of(list: &str) -> &'static str {
    match list {
        "textures" => "texture",
        "samplers" => "sampler",
        "pipelines" => "pipeline",
        _ => "pass",
    }
}

/// Reports, once per place a name was written, the names made there that collide; `skip`
/// says which pairs another check reports (an include's prefix).
/// `firsts` has, for each item of `lists`, the first earlier item with its name.
pub(super) fn check(
    lists: &[Vec<Named<'_>>; 4],
    firsts: &[Vec<Option<usize>>],
    instances: &Instances,
    skip: &dyn Fn(&ItemOrigin, &ItemOrigin) -> bool,
    diags: &mut Diagnostics,
) {
    let mut taken: Vec<(&MadeBy, Vec<Taken<'_>>)> = Vec::new();
    for (named, firsts) in lists.iter().zip(firsts) {
        find(&mut taken, named, firsts, skip);
    }
    for (by, list) in taken {
        let (instance, template) = &instances.list[by.instance];
        let names: Vec<String> = list.iter().map(|t| format!("{} `{}`", t.kind, t.name)).collect();
        let message = format!(
            "instance `{instance}` of template `{template}` makes names other items already have: {}",
            names.join(", ")
        );
        let mut d = by
            .named_at
            .unit
            .error_over(Code::InstanceCollision, by.named_at.at, message)
            .with_help("give the instance a name that makes names of its own");
        let first = &list[0];
        // Whichever of the two the instance made, the other is where the name was first taken.
        let made_it = first.item.origin.made_by.as_ref().is_some_and(|m| m.instance == by.instance);
        let (other, mine) = if made_it { (first.other, first.item) } else { (first.item, first.other) };
        d.notes.push(format!("the other {} `{}` is at {}", first.kind, first.name, describe(other.origin, other.node)));
        d.notes.extend(mine.origin.notes.iter().cloned());
        diags.push(d);
    }
}

/// The items of one kind whose names an earlier item has, grouped by where their instance
/// was named.
fn find<'a>(
    taken: &mut Vec<(&'a MadeBy, Vec<Taken<'a>>)>,
    named: &'a [Named<'a>],
    firsts: &[Option<usize>],
    skip: &dyn Fn(&ItemOrigin, &ItemOrigin) -> bool,
) {
    for (item, first) in named.iter().zip(firsts) {
        let Some(other) = first.map(|f| &named[f]) else { continue };
        if skip(other.origin, item.origin) {
            continue;
        }
        // The later item's instance where it has one: its name is the one that came second.
        let Some(by) = item.origin.made_by.as_ref().or(other.origin.made_by.as_ref()) else { continue };
        let t = Taken { kind: kind_of(item.list), name: item.name, other, item };
        match taken.iter_mut().find(|(b, _)| Arc::ptr_eq(&b.named_at, &by.named_at)) {
            Some((_, list)) => list.push(t),
            None => taken.push((by, vec![t])),
        }
    }
}
