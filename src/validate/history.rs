//! History textures: two copies swapped every frame. `Previous` reads the other copy, so it
//! must name a history texture; the texture must be written every frame, must not be the
//! output (which an application may replace with its own view), and is one 2D image, cleared
//! to its declared value where there is no previous frame (so it can be drawn into).

use crate::desc::{Dimension, GraphDesc, Input, Mips};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, pass) in g.passes.iter().enumerate() {
        for (j, input) in pass.inputs().iter().enumerate() {
            let Input::Previous { texture, .. } = input else { continue };
            let Some(&t) = graph.textures.get(texture) else { continue };
            if !g.textures[t].kind.is_history() {
                diags.push(
                    parsed
                        .error(
                            Code::HistoryMisuse,
                            &format!("passes[{i}].inputs[{j}].texture"),
                            format!(
                                "pass `{}` reads last frame's `{texture}`, which is not a history texture",
                                pass.name()
                            ),
                        )
                        .with_help("declare it `kind: History(clear: (r, g, b, a))`, which keeps two copies"),
                );
            }
        }
    }
    for (i, t) in g.textures.iter().enumerate() {
        if !t.kind.is_history() {
            continue;
        }
        let at = |f: &str| format!("textures[{i}].{f}");
        let mut problems: Vec<(String, String)> = Vec::new();
        if graph.output == i {
            problems.push(("kind".into(), "is the output, which an application may replace with its own view; write the history and copy it to the output in a pass".into()));
        }
        if t.samples != 1 {
            problems.push(("samples".into(), format!("has {} samples; history textures have 1", t.samples)));
        }
        if t.dimension != Dimension::D2 || t.mips != Mips::Levels(1) {
            problems
                .push(("dimension".into(), "is not one 2D image of one mip level, which history textures are".into()));
        }
        if !t.format.guaranteed().allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT) {
            problems.push((
                "format".into(),
                format!("is {:?}, which cannot be cleared as an attachment on every device", t.format),
            ));
        }
        let written = graph.pass_nodes.iter().any(|p| p.writes.iter().any(|w| w.0.texture == i));
        if !written {
            problems.push(("kind".into(), "is written by no pass, so last frame's copy would never be filled".into()));
        }
        for (field, p) in problems {
            diags.push(parsed.error(Code::HistoryMisuse, &at(&field), format!("history texture `{}` {p}", t.name)));
        }
    }
}
