//! Passes that run on change (`run: OnChange`): they skip the frames in which what they make
//! is up to date, so what they write must keep its contents between the frames they run in
//! (persistent textures and buffers), and what they read must change only when they are told
//! (images, and persistent resources written by passes that also run on change).

use crate::desc::{BufferKind, GraphDesc, Input, Run, TextureKind};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    let on_change = |p: usize| g.passes[p].run() == Run::OnChange;
    for (i, pass) in g.passes.iter().enumerate() {
        if !on_change(i) {
            continue;
        }
        let mut problems: Vec<String> = Vec::new();
        let node = &graph.pass_nodes[i];
        for (w, _) in &node.writes {
            let t = &g.textures[w.texture];
            if t.kind != TextureKind::Persistent {
                problems.push(format!("writes `{}`, which is not persistent: it would not keep what the pass made for the frames it skips", t.name));
            }
        }
        for r in &node.reads {
            let t = &g.textures[r.texture];
            match t.kind {
                TextureKind::Image(_) => {}
                TextureKind::Persistent => {
                    let every_frame = graph
                        .pass_nodes
                        .iter()
                        .enumerate()
                        .find(|(p, n)| !on_change(*p) && n.writes.iter().any(|(w, _)| w.texture == r.texture));
                    if let Some((p, _)) = every_frame {
                        problems.push(format!(
                            "reads `{}`, which pass `{}` writes every frame: the pass would not follow it",
                            t.name,
                            g.passes[p].name()
                        ));
                    }
                }
                _ => problems
                    .push(format!("reads `{}`, which is not persistent or an image: it changes every frame", t.name)),
            }
        }
        let uses = &graph.buffer_uses[i];
        for &b in uses.writes.iter().chain(&uses.reads) {
            let desc = &g.buffers[b];
            if desc.kind != BufferKind::Persistent {
                problems.push(format!("uses buffer `{}`, which is not persistent", desc.name));
            }
        }
        if pass.inputs().iter().any(|i| matches!(i, Input::Previous { .. } | Input::PreviousBuffer { .. })) {
            problems.push("reads last frame's copy of a history resource, which changes every frame".into());
        }
        for p in problems {
            diags.push(
                parsed
                    .error(Code::OnChangeMisuse, &format!("passes[{i}].run"), format!("pass `{}` runs on change but {p}", pass.name()))
                    .with_help("a pass that runs on change writes persistent textures and buffers, and reads images and what other such passes write"),
            );
        }
    }
}
