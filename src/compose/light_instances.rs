//! Light-view passes expanded into their instances: one pass per cascade or cube face, named
//! `pass[cascade 2]` or `pass[face -y]`, each drawing into its own layer of the depth
//! attachment. Expanding here, before any check, makes every instance an ordinary pass that
//! validation, scheduling, plans and the GPU handle as any other, and each keeps its
//! declaration's origin, so messages point at what was written.

use super::items::{Item, ItemNode};
use crate::desc::{Dimension, LightViewKind, PassDesc, TextureDesc, ViewInstance};

/// Replaces every light-view pass by its instances, each with the declaration's node; returns
/// whether there were any. A declaration that asks for more layers than its texture has
/// expands to as many as fit (validation reports the rest).
pub(super) fn expand(passes: &mut Vec<Item<PassDesc>>, textures: &[Item<TextureDesc>]) -> bool {
    if !passes.iter().any(|p| matches!(&p.desc, PassDesc::Render(r) if r.view.is_some())) {
        return false;
    }
    let mut caster = 0;
    let mut out = Vec::with_capacity(passes.len());
    for item in passes.drain(..) {
        let PassDesc::Render(r) = &item.desc else {
            out.push(item);
            continue;
        };
        let Some(view) = &r.view else {
            out.push(item);
            continue;
        };
        let kind = view.kind();
        let count = kind.instances();
        let depth = r.depth.as_ref();
        let texture = depth.and_then(|d| textures.iter().find(|t| t.desc.name == d.texture)).map(|t| &t.desc);
        let base = depth.and_then(|d| d.view.layer).unwrap_or(0);
        let fit = match (kind, texture) {
            (LightViewKind::CubeFaces, Some(t)) if !matches!(t.dimension, Dimension::Cube | Dimension::CubeArray) => 1,
            (_, Some(t)) => count.min(t.array_layers().saturating_sub(base)).max(1),
            (_, None) => 1,
        };
        let many = count > 1;
        let node = item.node("passes").cloned().map_or(item.node.clone(), ItemNode::Owned);
        for i in 0..fit {
            let mut r = r.clone();
            r.instance = Some(ViewInstance { index: i, count, caster });
            if many {
                r.name = format!("{}[{}]", r.name, kind.instance_label(i));
            }
            // An attachment is one layer: each instance draws into its own.
            if many || texture.is_some_and(|t| t.dimension != Dimension::D2) {
                if let Some(d) = &mut r.depth {
                    d.view.layer = Some(base + i);
                    d.view.layers = None;
                    d.view.face = None;
                }
            }
            out.push(Item { desc: PassDesc::Render(r), origin: item.origin.clone(), node: node.clone() });
        }
        caster += 1;
    }
    *passes = out;
    true
}
