//! Whether what a pass reads of a transient texture was written this frame, part by part (a
//! mip level of a layer): a whole cube read where one face was drawn, or a chain read where
//! only its first levels were, would otherwise sample whatever the memory held before (with
//! memory reuse, another texture's contents). Persistent, history and image textures hold
//! contents from before the frame. A part no pass writes at all is the scheduler's error
//! (E0301); this finds the parts left out between those written.

use crate::desc::{Dimension, GraphDesc, PassDesc, TextureKind, ViewUse};
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::load::Parsed;
use crate::plan::{Sub, WriteMode};

use super::Graph;

/// Reports every read (and load) of a part of a transient texture that no write reaches.
/// `mips` gives a texture's level count where it is known; reads that reach the end of a
/// chain of unknown length wait for an output size (see `at_size`). `only` picks textures.
pub(super) fn check<T>(
    parsed: &Parsed<T>,
    graph: &Graph,
    desc: &GraphDesc,
    mips: &dyn Fn(usize) -> Option<u32>,
    only: &dyn Fn(usize) -> bool,
    diags: &mut Diagnostics,
) {
    let n = desc.textures.len();
    let mut writes: Vec<Vec<Sub>> = vec![Vec::new(); n];
    for (w, _) in graph.pass_nodes.iter().flat_map(|p| &p.writes) {
        if w.texture < n {
            writes[w.texture].push(w.sub);
        }
    }
    let checked = |t: usize| desc.textures[t].kind == TextureKind::Transient && only(t);
    for (p, pass) in desc.passes.iter().enumerate() {
        for (t, sub, at) in reads(graph, desc, p, pass) {
            if !checked(t) || !writes[t].iter().any(|w| w.overlaps(&sub)) {
                continue;
            }
            let Some(cell) = first_gap(sub, &writes[t], mips(t), desc.textures[t].array_layers()) else { continue };
            diags.push(gap(parsed, desc, p, t, cell, &at));
        }
    }
}

/// What pass `p` reads: each sampled input, copy source and loaded attachment, with the
/// path it was written at; mip generation reads level 0 of every layer.
fn reads(graph: &Graph, desc: &GraphDesc, p: usize, pass: &PassDesc) -> Vec<(usize, Sub, String)> {
    let mut out = Vec::new();
    let node = &graph.pass_nodes[p];
    let loaded =
        |t: usize, sub: Sub| node.writes.iter().any(|(w, m)| *m == WriteMode::Load && w.texture == t && w.sub == sub);
    for u in pass.view_uses() {
        let Some(&t) = graph.textures.get(u.texture) else { continue };
        let Ok(v) = u.view.resolve(&desc.textures[t], u.usage) else { continue };
        let sub = Sub::new(v.mips, v.layers);
        let read = match u.usage {
            ViewUse::Sampled => true,
            ViewUse::Copy => u.at == crate::desc::ViewAt::From,
            ViewUse::Attachment | ViewUse::Storage => loaded(t, sub),
        };
        if read {
            out.push((t, sub, format!("passes[{p}].{}.texture", u.at)));
        }
    }
    if let PassDesc::GenerateMips(m) = pass {
        if let Some(&t) = graph.textures.get(m.texture.as_str()) {
            out.push((t, Sub::new((0, 1), (0, desc.textures[t].array_layers())), format!("passes[{p}].texture")));
        }
    }
    out
}

/// The first (level, layer) of `sub` that no write holds; `None` when all are held, or when
/// `sub` reaches the end of a chain whose length is not known.
fn first_gap(sub: Sub, writes: &[Sub], mips: Option<u32>, layers: u32) -> Option<(u32, u32)> {
    let (m0, mc) = (u32::from(sub.mips.0), u32::from(sub.mips.1));
    let m_end = if mc == u32::from(u16::MAX) { mips? } else { m0 + mc };
    let (l0, lc) = (u32::from(sub.layers.0), u32::from(sub.layers.1));
    let l_end = if lc == u32::from(u16::MAX) { layers } else { l0 + lc };
    (m0..m_end)
        .flat_map(|m| (l0..l_end).map(move |l| (m, l)))
        .find(|&(m, l)| !writes.iter().any(|w| w.contains(&Sub::new((m, 1), (l, 1)))))
}

fn gap<T>(parsed: &Parsed<T>, desc: &GraphDesc, p: usize, t: usize, (mip, layer): (u32, u32), at: &str) -> Diagnostic {
    let tex = &desc.textures[t];
    const FACES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];
    let layer = match tex.dimension {
        Dimension::Cube => format!("face {} (layer {layer})", FACES[layer as usize % 6]),
        Dimension::CubeArray => format!("face {} of cube {} (layer {layer})", FACES[layer as usize % 6], layer / 6),
        _ => format!("layer {layer}"),
    };
    let part = match (tex.known_mips() != Some(1), tex.array_layers() > 1) {
        (true, true) => format!("mip level {mip} of {layer}"),
        (true, false) => format!("mip level {mip}"),
        (false, true) => layer,
        (false, false) => "all".into(),
    };
    parsed
        .error(
            Code::PartNotWritten,
            at,
            format!(
                "pass `{}` reads {part} of texture `{}`, which no pass writes this frame",
                desc.passes[p].name(),
                tex.name
            ),
        )
        .with_note("a part no pass writes holds what the memory held before: with memory reuse, another texture's contents")
        .with_help("write that part in an earlier pass, read only the parts written (`view: (...)`), or make the texture `Persistent`")
}
