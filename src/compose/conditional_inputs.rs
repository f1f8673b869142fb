//! Conditional inputs: `When(enabled: "shadows", input: Texture(...))` in a pass's inputs is
//! replaced by its input where the expression is true and dropped where it is false, so that
//! an option can take a binding away together with the shader define that declares it. The
//! pass's node changes with it, so that `passes[i].inputs[j]` is still the input's node.

use super::items::{Item, Items};
use super::{expr, Scope};
use crate::desc::{Input, PassDesc};
use crate::diag::{Code, Diagnostics};
use crate::load::tree::{Kind, Node};

/// Resolves every conditional input; returns whether any pass's inputs changed.
pub(super) fn resolve(items: &mut Items, scope: &Scope, names: &[&str], diags: &mut Diagnostics) -> bool {
    let mut changed = false;
    for item in &mut items.passes {
        let inputs = match &mut item.desc {
            PassDesc::Render(r) => &mut r.inputs,
            PassDesc::Compute(c) => &mut c.inputs,
            _ => continue,
        };
        if !inputs.iter().any(|i| matches!(i, Input::When { .. })) {
            continue;
        }
        let taken = std::mem::take(inputs);
        let nodes = input_nodes(item);
        let kept = keep(item, &nodes, taken, scope, names, diags);
        changed = true;
        let mut out = Vec::with_capacity(kept.len());
        let mut kept_nodes = Vec::with_capacity(kept.len());
        for (j, input, inside) in kept {
            let node = nodes.get(j).map(|n| if inside { n.field("input").unwrap_or(n).clone() } else { n.clone() });
            kept_nodes.extend(node);
            out.push(input);
        }
        match &mut item.desc {
            PassDesc::Render(r) => r.inputs = out,
            PassDesc::Compute(c) => c.inputs = out,
            _ => {}
        }
        if let Some(Kind::List(list)) = item.node_mut("passes").and_then(inputs_node).map(|n| &mut n.kind) {
            *list = kept_nodes;
        }
    }
    changed
}

/// The inputs kept: (index as written, the input, whether it was inside a `When`).
fn keep(
    item: &Item<PassDesc>,
    nodes: &[Node],
    inputs: Vec<Input>,
    scope: &Scope,
    names: &[&str],
    diags: &mut Diagnostics,
) -> Vec<(usize, Input, bool)> {
    let mut kept = Vec::new();
    for (j, input) in inputs.into_iter().enumerate() {
        let Input::When { enabled, input } = input else {
            kept.push((j, input, false));
            continue;
        };
        let unit = &item.origin.unit;
        let at = nodes.get(j).map(|n| n.field("enabled").unwrap_or(n));
        let error = |code: Code, message: String| match at {
            Some(n) => unit.error_on(code, n, message),
            None => unit.error_at(code, 0, 1, message),
        };
        let on = match expr::parse(&enabled, &|n| scope.kind(n), names) {
            Ok((e, "a boolean")) => expr::eval(&e, &|n| scope.value(n)).truthy(),
            Ok((_, ty)) => {
                diags.push(error(Code::ExpressionSyntax, format!("`enabled` must be true or false; this is {ty}")));
                true
            }
            Err(e) => {
                let code = if e.unknown_name { Code::UnknownOption } else { Code::ExpressionSyntax };
                diags.push(error(code, format!("in `enabled` of an input: {}", e.message)));
                true
            }
        };
        if on {
            kept.push((j, *input, true));
        }
    }
    kept
}

/// The nodes of a pass's inputs, as written.
fn input_nodes(item: &Item<PassDesc>) -> Vec<Node> {
    match item.node("passes").and_then(|n| n.field("inputs")).map(|n| &n.kind) {
        Some(Kind::List(items)) => items.clone(),
        _ => Vec::new(),
    }
}

fn inputs_node(pass: &mut Node) -> Option<&mut Node> {
    match &mut pass.kind {
        Kind::Struct(_, fields) => fields.iter_mut().find(|f| &*f.name == "inputs").map(|f| &mut f.value),
        _ => None,
    }
}
