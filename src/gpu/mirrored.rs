//! Objects whose world matrices mirror (a negative determinant, as a node scaled by -1 has)
//! wind their triangles the other way on screen: drawn with the pass's pipeline they would be
//! inside out. Their draws, per object and per batch (mirrored objects batch apart), use the
//! same pipeline with the other front face, so culling and `front_facing` see their outsides
//! as front. A pass that mirrors the whole world flips its own front face as before; the two
//! compose.

use crate::compile::Compiled;
use crate::desc::{Draw, FrontFace, PassDesc, RenderPipelineDesc, StateOverrides};

/// Whether scheduled pass `pass` draws a mirrored object, and so needs the mirrored pipeline.
pub(super) fn draws_mirrored(compiled: &Compiled, pass: &PassDesc) -> bool {
    let scene = &compiled.scene;
    let PassDesc::Render(r) = pass else { return false };
    match &r.draw {
        Draw::Objects(sel) => scene.drawn(sel, compiled.topology_of(pass)).any(|o| scene.objects[o].mirrored()),
        Draw::Indirect { .. } => scene.objects.iter().any(|o| o.mirrored()),
        Draw::FullScreen => false,
    }
}

/// A pass's overrides with the front face turned the other way.
pub(super) fn flipped(desc: &RenderPipelineDesc, overrides: StateOverrides) -> StateOverrides {
    let front = match overrides.front_face.unwrap_or(desc.front_face) {
        FrontFace::Ccw => FrontFace::Cw,
        FrontFace::Cw => FrontFace::Ccw,
    };
    StateOverrides { front_face: Some(front), ..overrides }
}
