//! Two items of one kind with one name, where composition made the name: one renamed by an
//! include's prefix is reported at the later, with where the other is and what the name
//! was written as; one made by a template instance, where the instance's name was written
//! ([`super::instance_collisions`]).

use std::sync::Arc;

use super::expand::Instances;
use super::instance_collisions;
use super::items::{describe, Items, Named};
use super::units::FileUnit;
use crate::diag::{Code, Diagnostics};
use crate::load::ItemOrigin;

/// Reports the names composition made twice. Where no file is prefixed and no instance
/// made anything, composition made no name and there is nothing to look at (validation
/// reports names written twice).
pub(super) fn check(units: &[FileUnit], items: &Items, instances: &Instances, diags: &mut Diagnostics) {
    if instances.list.is_empty() && !units.iter().any(|u| u.auto_prefix) {
        return;
    }
    let prefixed = |o: &ItemOrigin| units.iter().find(|u| Arc::ptr_eq(&u.unit, &o.unit)).filter(|u| u.auto_prefix);
    let lists = items.named();
    let firsts: Vec<Vec<Option<usize>>> = lists.iter().map(|named| earlier(named)).collect();
    for (named, firsts) in lists.iter().zip(&firsts) {
        for (item, first) in named.iter().zip(firsts) {
            let Some(first) = first.map(|f| &named[f]) else { continue };
            let Some(u) = prefixed(item.origin).or(prefixed(first.origin)) else { continue };
            diags.push(prefix_collision(item, first, u));
        }
    }
    let skip = |a: &ItemOrigin, b: &ItemOrigin| prefixed(a).or(prefixed(b)).is_some();
    instance_collisions::check(&lists, &firsts, instances, &skip, diags);
}

/// For each item, the first earlier item of its list with its name, if any.
pub(super) fn earlier(named: &[Named<'_>]) -> Vec<Option<usize>> {
    let mut first: rustc_hash::FxHashMap<&str, usize> = Default::default();
    let mut out = Vec::with_capacity(named.len());
    for (i, n) in named.iter().enumerate() {
        let f = *first.entry(n.name).or_insert(i);
        out.push((f != i).then_some(f));
    }
    out
}

fn prefix_collision(item: &Named<'_>, first: &Named<'_>, u: &FileUnit) -> crate::diag::Diagnostic {
    let (kind, name) = (item.list, item.name);
    let message = format!("two {kind} are named `{name}`");
    let at = item.node.map(|n| n.field("name").unwrap_or(n));
    let mut d = match at {
        Some(n) => item.origin.unit.error_on(Code::PrefixCollision, n, message),
        None => item.origin.unit.error_at(Code::PrefixCollision, 0, 1, message),
    }
    .with_note(format!("the other is at {}", describe(first.origin, first.node)));
    let written = name.strip_prefix(u.prefix.as_str()).unwrap_or(name);
    d.help = Some(format!(
        "`{written}` in {} becomes `{name}` by the include's prefix `{}`: rename one of them",
        u.unit.source.path.display(),
        u.prefix
    ));
    d.notes.extend(item.origin.notes.iter().cloned());
    d
}
