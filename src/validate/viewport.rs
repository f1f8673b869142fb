//! Render passes' viewports and scissors: not empty, and inside the target where its size is
//! known here (a fixed size). Targets that follow the output are clipped at each size.

use crate::desc::{mip_extent, GraphDesc, PassDesc, SizeDesc, ViewUse};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, pass) in g.passes.iter().enumerate() {
        let PassDesc::Render(r) = pass else { continue };
        let first = r.color.first().map(|c| (&c.texture, &c.view)).or(r.depth.as_ref().map(|d| (&d.texture, &d.view)));
        let size = first.and_then(|(name, view)| {
            let t = *graph.textures.get(name)?;
            let tex = &g.textures[t];
            let SizeDesc::Fixed(w, h) = tex.size else { return None };
            if graph.image_paths.get(t).is_some_and(Option::is_some) {
                return None;
            }
            let mip = view.resolve(tex, ViewUse::Attachment).map_or(0, |v| v.mips.0);
            Some(mip_extent((w, h), mip))
        });
        for (field, region) in [("viewport", &r.viewport), ("scissor", &r.scissor)] {
            let Some(region) = region else { continue };
            if let Some((empty, why)) = region.problem(size) {
                let code = if empty { Code::RegionEmpty } else { Code::RegionOutside };
                diags.push(parsed.error(
                    code,
                    &format!("passes[{i}].{field}"),
                    format!("pass `{}`'s {field}: {why}", r.name),
                ));
            }
        }
    }
}
