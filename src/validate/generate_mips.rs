//! Mip generation passes: a texture with levels to fill, in a format whose texels can be
//! averaged and drawn into on every device.

use crate::desc::{Dimension, GraphDesc, Mips, PassDesc, SampleType};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, pass) in g.passes.iter().enumerate() {
        let PassDesc::GenerateMips(m) = pass else { continue };
        let Some(&t) = graph.textures.get(&m.texture) else { continue };
        let tex = &g.textures[t];
        let at = format!("passes[{i}].texture");
        let shape = if tex.mips == Mips::Levels(1) {
            Some("has one mip level, so there is nothing to generate; give it `mips: Full` or `mips: Levels(n)`")
        } else if tex.dimension == Dimension::D3 {
            Some("is 3D; mip generation averages 2D levels (of 2D textures, arrays and cubes)")
        } else {
            None
        };
        if let Some(why) = shape {
            diags.push(parsed.error(
                Code::MipsShape,
                &at,
                format!("pass `{}` generates the mips of `{}`, which {why}", m.name, tex.name),
            ));
        }
        let averaged = matches!(tex.format.sample_type(), SampleType::Filterable | SampleType::Unfilterable);
        let drawable = tex.format.guaranteed().allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT);
        if !averaged || !drawable {
            let why = if averaged {
                "which not every device can draw into"
            } else {
                "whose texels are not colours that can be averaged"
            };
            diags.push(parsed.error(
                Code::MipsFormat,
                &at,
                format!("pass `{}` generates the mips of `{}`, which is {:?}, {why}; write its levels with passes of your own (see `shaders/downsample.wgsl`)", m.name, tex.name, tex.format),
            ));
        }
    }
}
