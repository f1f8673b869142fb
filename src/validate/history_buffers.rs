//! History buffers: two copies swapped every frame, as history textures are. `PreviousBuffer`
//! reads the other copy, so it must name a history buffer, and some pass must write the
//! buffer every frame, or last frame's copy would never be filled.

use crate::desc::{BufferKind, GraphDesc, Input};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, pass) in g.passes.iter().enumerate() {
        for (j, input) in pass.inputs().iter().enumerate() {
            let Input::PreviousBuffer { buffer, .. } = input else { continue };
            let Some(&b) = graph.buffers.get(buffer) else { continue };
            if g.buffers[b].kind != BufferKind::History {
                diags.push(
                    parsed
                        .error(
                            Code::BufferHistory,
                            &format!("passes[{i}].inputs[{j}].buffer"),
                            format!(
                                "pass `{}` reads last frame's `{buffer}`, which is not a history buffer",
                                pass.name()
                            ),
                        )
                        .with_help("declare it `kind: History`, which keeps two copies"),
                );
            }
        }
    }
    for (b, desc) in g.buffers.iter().enumerate() {
        let written = graph.buffer_uses.iter().any(|u| u.writes.contains(&b));
        if desc.kind == BufferKind::History && !written {
            diags.push(
                parsed
                    .error(
                        Code::BufferHistory,
                        &format!("buffers[{b}].kind"),
                        format!(
                            "history buffer `{}` is written by no pass, so last frame's copy would never be filled",
                            desc.name
                        ),
                    )
                    .with_help("write it through `StorageBufferReadWrite` or a copy, or make it `Persistent`"),
            );
        }
    }
}
