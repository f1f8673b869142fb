//! Scheduling errors, located: each points at the pass or attachment concerned.

use crate::desc::{GraphDesc, Input, PassDesc};
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::load::Parsed;
use crate::plan::{schedule, Plan, PlanError};

use super::Graph;

pub(super) fn plan(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) -> Option<Plan> {
    let n = parsed.value.textures.len();
    // Buffers are resources after the textures (see `buffers::merged`).
    let (resources, passes) = super::buffers::merged(graph);
    match schedule(&resources, &passes, graph.output, &graph.name_order) {
        Ok(mut plan) => {
            plan.buffer_lifetimes = plan.lifetimes.split_off(n);
            plan.unread.retain(|&t| t < n);
            warn_unread(parsed, graph, &plan, diags);
            Some(plan)
        }
        Err(errors) => {
            for e in errors {
                diags.push(plan_error(parsed, graph, e));
            }
            None
        }
    }
}

/// A pass's name.
fn pname(g: &GraphDesc, p: usize) -> &str {
    g.passes[p].name()
}

/// A resource's name: a texture's, or a buffer's after the textures.
fn tname(g: &GraphDesc, t: usize) -> &str {
    let n = g.textures.len();
    if t < n {
        g.textures[t].name.as_str()
    } else {
        g.buffers[t - n].name.as_str()
    }
}

/// Warns of textures written but never read. A depth buffer that only serves its own
/// pass's depth test is not worth a warning, nor is a multisampled attachment whose samples
/// are resolved into another texture.
fn warn_unread(parsed: &Parsed<GraphDesc>, graph: &Graph, plan: &Plan, diags: &mut Diagnostics) {
    let g = &parsed.value;
    let resolved = |t: usize| {
        g.passes.iter().any(|p| match p {
            PassDesc::Render(r) => {
                r.color.iter().any(|c| c.resolve.is_some() && graph.textures.get(&c.texture) == Some(&t))
            }
            _ => false,
        })
    };
    for &t in plan.unread.iter().filter(|&&t| !g.textures[t].format.is_depth() && !resolved(t)) {
        diags.push(parsed.error(
            Code::UnreadTexture,
            &format!("textures[{t}].name"),
            format!("texture `{}` is written but never read", tname(g, t)),
        ));
    }
}

/// The diagnostic for one scheduling error, at the use that causes it.
fn plan_error(parsed: &Parsed<GraphDesc>, graph: &Graph, e: PlanError) -> Diagnostic {
    let g = &parsed.value;
    let n = g.textures.len();
    let pname = |p: usize| pname(g, p);
    let tname = |t: usize| tname(g, t);
    match e {
        PlanError::Cycle(path) => {
            let names: Vec<&str> = path.iter().map(|&p| pname(p)).collect();
            parsed
                .error(Code::Cycle, &format!("passes[{}].name", path[0]), format!("the passes depend on each other in a cycle: {}", names.join(" -> ")))
                .with_note("a pass runs after every pass that writes what it reads; break the cycle by reading another texture")
        }
        PlanError::ReadBeforeWrite { texture, pass } if texture >= n => parsed.error(
            Code::BufferReadBeforeWrite,
            &use_path(g, pass, texture),
            format!("pass `{}` reads buffer `{}`, but no pass writes it", pname(pass), tname(texture)),
        )
        .with_help("write it in an earlier pass (`StorageBufferReadWrite`), or give it contents with `init: File(..)`"),
        PlanError::ReadBeforeWrite { texture, pass } => parsed.error(
            Code::ReadBeforeWrite,
            &use_path(g, pass, texture),
            format!("pass `{}` reads texture `{}`, but no pass writes it", pname(pass), tname(texture)),
        ),
        PlanError::LoadWithoutClear { texture, pass } => parsed
            .error(
                Code::ReadBeforeWrite,
                &use_path(g, pass, texture),
                format!("pass `{}` loads transient texture `{}`, but no pass clears it first", pname(pass), tname(texture)),
            )
            .with_help("clear it here, or make it `Persistent` to keep last frame's contents"),
        PlanError::TwoClears { texture, passes: (a, b) } => parsed
            .error(
                Code::AmbiguousWriteOrder,
                &use_path(g, b, texture),
                format!("passes `{}` and `{}` both clear texture `{}`; which one comes first is ambiguous", pname(a), pname(b), tname(texture)),
            )
            .with_help("one pass clears a texture; later passes `Load` it"),
        PlanError::AmbiguousLoads { texture, passes: (a, b) } => parsed
            .error(
                Code::AmbiguousWriteOrder,
                &use_path(g, b, texture),
                format!("passes `{}` and `{}` both load texture `{}` and nothing orders them", pname(a), pname(b), tname(texture)),
            )
            .with_help(format!("add `after: [\"{}\"]` to pass `{}`", pname(a), pname(b))),
        PlanError::WritesImage { texture, pass } => parsed.error(
            Code::WrongUse,
            &use_path(g, pass, texture),
            format!("pass `{}` writes `{}`, an image loaded from a file; images are read-only", pname(pass), tname(texture)),
        ),
        PlanError::ReadsOwnWrite { texture, pass } => parsed
            .error(
                Code::SameSubresource,
                &use_path(g, pass, texture),
                format!("pass `{}` both reads and writes the same part of texture `{}`", pname(pass), tname(texture)),
            )
            .with_help("read one mip level or layer and write another (name them with `view: (mip: ..)` or `view: (layer: ..)`), or read a copy"),
        PlanError::OutputNotWritten => parsed.error(
            Code::OutputNotWritten,
            "output",
            format!("no pass writes the output texture `{}`", tname(graph.output)),
        ),
    }
}

/// The path of the place where a pass uses a texture (or a buffer, after the textures).
fn use_path(g: &GraphDesc, pass: usize, texture: usize) -> String {
    let p = &g.passes[pass];
    if let Some(b) = texture.checked_sub(g.textures.len()) {
        return super::buffers::use_path(g, pass, b);
    }
    let name = &g.textures[texture].name;
    if let PassDesc::Render(r) = p {
        if let Some(j) = r.color.iter().position(|c| &c.texture == name || c.resolve.as_ref() == Some(name)) {
            return format!("passes[{pass}].color[{j}].texture");
        }
        if r.depth.as_ref().is_some_and(|d| &d.texture == name) {
            return format!("passes[{pass}].depth.texture");
        }
    }
    if let PassDesc::GenerateMips(m) = p {
        if &m.texture == name {
            return format!("passes[{pass}].texture");
        }
    }
    if let PassDesc::Copy(c) = p {
        if c.to.texture() == Some(name) {
            return format!("passes[{pass}].to.texture");
        }
        if c.from.texture() == Some(name) {
            return format!("passes[{pass}].from.texture");
        }
    }
    let found = p.inputs().iter().position(|i| match i {
        Input::Texture { texture, .. } | Input::Storage { texture, .. } => texture == name,
        _ => false,
    });
    match found {
        Some(j) => format!("passes[{pass}].inputs[{j}].texture"),
        None => format!("passes[{pass}].name"),
    }
}
