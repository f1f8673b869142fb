//! Conditional inputs: `When(enabled: "shadows", input: Texture(...))` in a pass's inputs is
//! replaced by its input where the expression is true and dropped where it is false, so that
//! an option can take a binding away together with the shader define that declares it.

use super::{expr, Scope};
use crate::desc::{Input, PassDesc};
use crate::diag::{Code, Diagnostics};
use crate::load::ItemOrigin;

/// Where each kept input was written, for a pass whose inputs changed: (its index as written,
/// whether it was written inside a `When`).
pub(super) type Kept = Vec<(usize, bool)>;

/// Resolves every conditional input; per pass, `Some` where its inputs changed.
pub(super) fn resolve(
    passes: &mut [(PassDesc, ItemOrigin)],
    scope: &Scope,
    names: &[&str],
    diags: &mut Diagnostics,
) -> Vec<Option<Kept>> {
    passes
        .iter_mut()
        .map(|(pass, origin)| {
            let inputs = match pass {
                PassDesc::Render(r) => &mut r.inputs,
                PassDesc::Compute(c) => &mut c.inputs,
                _ => return None,
            };
            if !inputs.iter().any(|i| matches!(i, Input::When { .. })) {
                return None;
            }
            let mut kept = Vec::new();
            let mut out = Vec::with_capacity(inputs.len());
            for (j, input) in std::mem::take(inputs).into_iter().enumerate() {
                let Input::When { enabled, input } = input else {
                    kept.push((j, false));
                    out.push(input);
                    continue;
                };
                let at = format!("{}.inputs[{j}].enabled", origin.path);
                let on = match expr::parse(&enabled, &|n| scope.kind(n), names) {
                    Ok((e, "a boolean")) => expr::eval(&e, &|n| scope.value(n)).truthy(),
                    Ok((_, ty)) => {
                        diags.push(origin.unit.error(
                            Code::ExpressionSyntax,
                            &at,
                            format!("`enabled` must be true or false; this is {ty}"),
                        ));
                        true
                    }
                    Err(e) => {
                        let code = if e.unknown_name { Code::UnknownOption } else { Code::ExpressionSyntax };
                        diags.push(origin.unit.error(code, &at, format!("in `enabled` of an input: {}", e.message)));
                        true
                    }
                };
                if on {
                    kept.push((j, true));
                    out.push(*input);
                }
            }
            *inputs = out;
            Some(kept)
        })
        .collect()
}
