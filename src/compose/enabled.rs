//! Each pass's `enabled` expression evaluated: a pass whose expression is false is left out
//! of this configuration and kept in the list of disabled passes, with the options that
//! disabled it; a malformed expression is an error at its place inside the string.

use super::items::Items;
use super::options::OptionState;
use super::scope::Scope;
use super::{expr, DisabledPass};
use crate::diag::{Code, Diagnostic, Diagnostics};

/// Removes the passes whose `enabled` is false, and says which options did it.
pub(super) fn apply(items: &mut Items, options: &[OptionState], diags: &mut Diagnostics) -> Vec<DisabledPass> {
    let scope = Scope { options, args: &[], prefix: "" };
    let names: Vec<&str> = options.iter().map(|o| o.decl.name.as_str()).collect();
    let mut disabled = Vec::new();
    items.passes.retain(|item| {
        let Some(text) = item.desc.enabled() else { return true };
        let locate = |code: Code, r: std::ops::Range<usize>, message: String| -> Diagnostic {
            let unit = &item.origin.unit;
            let node = item.node("passes").and_then(|n| n.field("enabled"));
            let mut d = match node {
                Some(n) => unit.error_on(code, n, message),
                None => unit.error_at(code, 0, 1, message),
            };
            // Inside the string: one past its opening quote.
            if let Some(n) = node.filter(|n| unit.source.text.get(n.span.range()).is_some_and(|t| t.starts_with('"'))) {
                d.location = unit.locate(n.span.start as usize + 1 + r.start, (r.end - r.start).max(1));
            }
            d.notes.extend(item.origin.notes.iter().cloned());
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
                    name: item.desc.name().to_owned(),
                    origin: item.describe("passes"),
                    enabled: text.to_owned(),
                    disabled_by: read.iter().map(|n| format!("{n}={}", scope.value(n))).collect(),
                });
                false
            }
            Ok((_, ty)) => {
                let message = format!("`enabled` must be true or false; this is {ty}");
                diags.push(locate(Code::ExpressionSyntax, 0..text.len(), message));
                true
            }
            Err(e) => {
                let code = if e.unknown_name { Code::UnknownOption } else { Code::ExpressionSyntax };
                let message = format!("in `enabled` of pass `{}`: {}", item.desc.name(), e.message);
                diags.push(locate(code, e.at, message));
                true
            }
        }
    });
    disabled
}
