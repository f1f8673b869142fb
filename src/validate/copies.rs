//! Copy passes: formats that can be copied into each other, regions inside both ends, ends a
//! copy can take. Sizes known without an output size (`Fixed` ones) are checked here; the
//! others when the renderer is built at an output size, with the same words.

use crate::desc::{mip_extent, CopyPassDesc, Dimension, GraphDesc, PassDesc, SizeDesc, TextureDesc, ViewUse};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, pass) in g.passes.iter().enumerate() {
        // Copies with a buffer end: see `buffer_copies.rs`.
        let PassDesc::Copy(c) = pass else { continue };
        let (Some(from), Some(to)) = (c.from.texture(), c.to.texture()) else { continue };
        let at = |f: &str| format!("passes[{i}].{f}");
        let (Some(&s), Some(&d)) = (graph.textures.get(from), graph.textures.get(to)) else {
            continue; // reported as unknown names
        };
        let (src, dst) = (&g.textures[s], &g.textures[d]);
        let mut misuse = false;
        for (t, tex, field) in [(s, src, "from.texture"), (d, dst, "to.texture")] {
            if let Some(why) = end_problem(graph, t, tex) {
                diags.push(parsed.error(Code::CopyMisuse, &at(field), why));
                misuse = true;
            }
        }
        if !compatible(src, dst) {
            diags.push(parsed.error(
                Code::CopyFormat,
                &at("to.texture"),
                format!(
                    "`{}` is {:?} and `{}` is {:?}: a copy keeps the bytes, so both must have one format (or differ only in sRGB-ness)",
                    src.name, src.format, dst.name, dst.format
                ),
            ));
            misuse = true;
        }
        if misuse {
            continue;
        }
        let (Ok(from), Ok(to)) = (c.from.view().resolve(src, ViewUse::Copy), c.to.view().resolve(dst, ViewUse::Copy))
        else {
            continue; // views are reported where the scheduler resolves them
        };
        if from.layers.1 != to.layers.1 {
            diags.push(parsed.error(
                Code::CopySize,
                &at("to.view"),
                format!(
                    "the copy reads {} layer(s) of `{}` and writes {} of `{}`; name as many at both ends (`view: (layers: (first, last))`)",
                    from.layers.1, src.name, to.layers.1, dst.name
                ),
            ));
            continue;
        }
        if let (Some(a), Some(b)) = (fixed_extent(src, from.mips.0), fixed_extent(dst, to.mips.0)) {
            if let Err(e) = c.region(a, b, src.format.is_depth()) {
                diags.push(parsed.error(Code::CopySize, &at(e.field), described(c, e.message)));
            }
        }
    }
}

/// Why texture `t` cannot be a copy's end: multisampled, 3D, or the output.
pub(super) fn end_problem(graph: &Graph, t: usize, tex: &TextureDesc) -> Option<String> {
    if tex.samples != 1 {
        Some(format!(
            "`{}` has {} samples; resolve it into a single-sampled texture and copy that",
            tex.name, tex.samples
        ))
    } else if tex.dimension == Dimension::D3 {
        Some(format!("`{}` is 3D; copies take 2D textures, arrays and cubes", tex.name))
    } else if t == graph.output {
        Some(format!("`{}` is the output, which an application may replace with its own view (which cannot be copied); copy into another texture and draw that into the output", tex.name))
    } else {
        None
    }
}

/// Whether a copy can go from one format to the other: the same bytes per texel, meaning the
/// same format up to sRGB-ness.
pub fn compatible(a: &TextureDesc, b: &TextureDesc) -> bool {
    a.format.to_wgpu().remove_srgb_suffix() == b.format.to_wgpu().remove_srgb_suffix()
}

/// A texture's extent at a mip level where it is known without an output size.
pub(super) fn fixed_extent(t: &TextureDesc, mip: u32) -> Option<(u32, u32)> {
    match (t.size, &t.kind) {
        // An image's size is its file's.
        (_, crate::desc::TextureKind::Image(_)) => None,
        (SizeDesc::Fixed(w, h), _) => Some(mip_extent((w, h), mip)),
        _ => None,
    }
}

/// A region error, saying which copy it is about.
pub fn described(c: &CopyPassDesc, message: String) -> String {
    format!("copy `{}` from `{}` to `{}`: {message}", c.name, c.from.name(), c.to.name())
}
