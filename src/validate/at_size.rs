//! The checks that need an output size: mip chains of `Output` and `Scale` textures (and of
//! images, whose size is their file's) are as long as that size makes them, so a level count
//! or a view's level that validation could not judge is judged here, located where it was
//! written. `validate --size`, `plan --size` and the renderer run it.

use crate::desc::{full_chain, Dispatch, Mips, PassDesc, SizeDesc, TextureDesc, ViewDesc};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

/// Every size-dependent error of `graph` at the output size `size`; `extent` gives a
/// texture's size there.
pub fn check(
    parsed: &Parsed<()>,
    graph: &Graph,
    size: (u32, u32),
    extent: &dyn Fn(usize) -> (u32, u32),
) -> Diagnostics {
    let mut diags = Diagnostics::default();
    let textures = &graph.desc.textures;
    let (w, h) = size;
    // Per texture, its level count at this size where the size decides it (else validation
    // has judged every view of it).
    let levels: Vec<Option<u32>> = textures
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let (tw, th) = extent(i);
            let chain = full_chain(t.max_edge((tw, th)));
            match (t.mips, fixed(t)) {
                (_, true) => None,
                (Mips::Full, false) => Some(chain),
                (Mips::Levels(n), false) if n > chain => {
                    diags.push(parsed.error(
                        Code::MipsBeyondChain,
                        &format!("textures[{i}].mips"),
                        format!(
                            "texture `{}` asks for {n} mip levels, but at {tw}x{th} (for an output of {w}x{h}) its full chain has {chain}",
                            t.name
                        ),
                    ));
                    None
                }
                (Mips::Levels(n), false) => Some(n),
            }
        })
        .collect();
    // What reaches the end of a chain whose length this size decides.
    let unknown = |t: usize| textures[t].known_mips().is_none();
    super::coverage::check(parsed, graph, &graph.desc, &|t| levels[t], &unknown, &mut diags);
    for (p, pass) in graph.desc.passes.iter().enumerate() {
        for u in pass.view_uses() {
            let Some(&t) = graph.textures.get(u.texture) else { continue };
            let Some(count) = levels[t] else { continue };
            let Ok(view) = u.view.resolve(&textures[t], u.usage) else { continue };
            let last = if view.mips.1 == u32::MAX { view.mips.0 } else { view.mips.0 + view.mips.1 - 1 };
            if last >= count {
                let at = format!("passes[{p}].{}.view.{}", u.at, field(u.view));
                diags.push(beyond(parsed, &at, &textures[t], extent(t), count, last, size));
            }
        }
        if let PassDesc::Compute(c) = pass {
            if let Dispatch::Cover { texture, mip, .. } = &c.dispatch {
                let Some(&t) = graph.textures.get(texture.as_str()) else { continue };
                if let Some(count) = levels[t].filter(|&n| *mip >= n) {
                    let at = format!("passes[{p}].dispatch.mip");
                    diags.push(beyond(parsed, &at, &textures[t], extent(t), count, *mip, size));
                }
            }
        }
    }
    diags
}

/// Whether a texture's level count is known without an output size.
fn fixed(t: &TextureDesc) -> bool {
    matches!(t.size, SizeDesc::Fixed(..)) && !matches!(t.kind, crate::desc::TextureKind::Image(_))
}

/// The view's field that names its levels.
fn field(v: &ViewDesc) -> &'static str {
    if v.mips.is_some() {
        "mips"
    } else {
        "mip"
    }
}

fn beyond(
    parsed: &Parsed<()>,
    at: &str,
    t: &TextureDesc,
    (tw, th): (u32, u32),
    count: u32,
    last: u32,
    (w, h): (u32, u32),
) -> crate::diag::Diagnostic {
    parsed.error(
        Code::ViewOutOfRange,
        at,
        format!(
            "`{}` has {count} mip level(s) at {tw}x{th} (for an output of {w}x{h}), 0 to {}; this reaches level {last}",
            t.name,
            count - 1
        ),
    )
}
