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

/// Reports the names composition made twice.
pub(super) fn check(units: &[FileUnit], items: &Items, instances: &Instances, diags: &mut Diagnostics) {
    let prefixed = |o: &ItemOrigin| units.iter().find(|u| Arc::ptr_eq(&u.unit, &o.unit)).filter(|u| u.auto_prefix);
    let lists = items.named();
    for named in &lists {
        for (i, item) in named.iter().enumerate() {
            let Some(first) = named[..i].iter().find(|n| n.name == item.name) else { continue };
            let Some(u) = prefixed(item.origin).or(prefixed(first.origin)) else { continue };
            diags.push(prefix_collision(item, first, u));
        }
    }
    instance_collisions::check(&lists, instances, &|a, b| prefixed(a).or(prefixed(b)).is_some(), diags);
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
