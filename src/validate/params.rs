//! A pass's `params` against the members of the shader's parameter struct, both ways.

use naga::ScalarKind;

use crate::desc::{GraphDesc, ParamValue, PassDesc};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::shader::Member;

/// Every member of `type_name` has a value of its shape, and every value names a member.
pub(super) fn check_params(
    parsed: &Parsed<GraphDesc>,
    i: usize,
    pass: &PassDesc,
    members: &[Member],
    type_name: &str,
    diags: &mut Diagnostics,
) {
    let params = pass.params();
    for m in members {
        let Some(value) = params.get(&m.name) else {
            let d = parsed.error(
                Code::ParamMismatch,
                &format!("passes[{i}].params"),
                format!("`{type_name}` has a member `{}` but pass `{}` gives it no value", m.name, pass.name()),
            );
            diags.push(match did_you_mean(&m.name, params.keys().map(String::as_str)) {
                Some(best) => d.with_help(format!("did you mean to name `{best}` `{}`?", m.name)),
                None => d,
            });
            continue;
        };
        let at = format!("passes[{i}].params.{}", m.name);
        let problem = match (m.shape, value) {
            (None, _) => Some("only scalars and vectors can be parameters".to_string()),
            (Some((ScalarKind::Uint | ScalarKind::Sint, 1)), ParamValue::Bool(_)) => None,
            (Some((ScalarKind::Float, 1)), ParamValue::Number(_)) => None,
            (Some((ScalarKind::Uint, 1)), ParamValue::Number(n))
                if n.fract() == 0.0 && *n >= 0.0 && *n <= u32::MAX as f64 =>
            {
                None
            }
            (Some((ScalarKind::Sint, 1)), ParamValue::Number(n)) if n.fract() == 0.0 && n.abs() <= i32::MAX as f64 => {
                None
            }
            (Some((ScalarKind::Float, n)), ParamValue::Vector(v)) if v.len() == n as usize => None,
            (Some((kind, n)), _) => Some(format!("the shader expects {}", shape_name(kind, n))),
        };
        if let Some(p) = problem {
            diags.push(parsed.error(
                Code::ParamMismatch,
                &at,
                format!("parameter `{}` does not fit `{type_name}.{}`: {p}", m.name, m.name),
            ));
        }
    }
    for name in params.keys() {
        if !members.iter().any(|m| &m.name == name) {
            let d = parsed.error(
                Code::ParamMismatch,
                &format!("passes[{i}].params.{name}@"),
                format!("parameter `{name}` is not a member of the shader's `{type_name}`"),
            );
            diags.push(match did_you_mean(name, members.iter().map(|m| m.name.as_str())) {
                Some(best) => d.with_help(format!("did you mean `{best}`?")),
                None => d,
            });
        }
    }
}

fn shape_name(kind: ScalarKind, n: u8) -> String {
    let s = match kind {
        ScalarKind::Float => "f32",
        ScalarKind::Uint => "u32",
        ScalarKind::Sint => "i32",
        _ => "a scalar",
    };
    if n == 1 {
        format!("a {s} (a number{})", if kind == ScalarKind::Float { "" } else { " or true/false" })
    } else {
        format!("a vec{n}<{s}> (a tuple of {n} numbers)")
    }
}
