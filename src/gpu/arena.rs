//! The uniform arena: every scheduled pass's `TgFrame` and parameter block, and one
//! `TgObject` per object it draws, at aligned offsets of one buffer. What changes per frame
//! (frames, parameters, moving objects) comes first and is uploaded each frame; the blocks of
//! objects that never move follow, written once when the renderer is built.

use smallvec::SmallVec;

use super::params::{params_size, write_params};
use crate::compile::Compiled;
use crate::desc::{Draw, PassDesc};
use crate::layouts::{FrameUniforms, ObjectUniforms};
use crate::scene::Scene;

/// Where a scheduled pass's uniforms live in the arena.
pub(super) struct PassSlots {
    pub(super) frame: u64,
    pub(super) params: Option<(u64, u64)>,
    /// The objects it may draw (on either side of a plane its selection `touches`), each
    /// with its block's offset.
    pub(super) objects: SmallVec<[(usize, u64); 8]>,
    /// Those of `objects` that move, whose blocks are written every frame.
    pub(super) moving: SmallVec<[(usize, u64); 4]>,
}

/// The arena's layout: the slots, its initial bytes, and how many of them (from the start)
/// change from frame to frame.
pub(super) struct Layout {
    pub(super) slots: Vec<PassSlots>,
    pub(super) bytes: Vec<u8>,
    pub(super) per_frame: usize,
}

/// Every scheduled pass's slots, and the arena's initial bytes (parameter blocks written;
/// the rest is written per frame, or once for objects that do not move), its length a
/// multiple of `align`.
pub(super) fn layout(compiled: &Compiled, scene: &Scene, align: u64) -> Layout {
    let up = |x: u64| x.div_ceil(align) * align;
    let cursor = std::cell::Cell::new(0u64);
    let take = |bytes: u64| {
        let at = cursor.get();
        cursor.set(up(at + bytes));
        at
    };
    let mut slots = Vec::with_capacity(compiled.plan.order.len());
    for &p in &compiled.plan.order {
        let pass = &compiled.graph.desc.passes[p];
        let frame = take(std::mem::size_of::<FrameUniforms>() as u64);
        let params = params_size(compiled, p).map(|s| (take(s), s));
        let (mut objects, mut moving) = (SmallVec::new(), SmallVec::new());
        // An instanced pass reads its objects from the scene buffers, not from here.
        let instanced = pass.inputs().iter().any(|i| matches!(i, crate::desc::Input::SceneInstances { .. }));
        if let PassDesc::Render(r) = pass {
            if let (Draw::Objects(sel), false) = (&r.draw, instanced) {
                // Whatever side of a plane they are on now: a move across it only shows or
                // hides their draw (`DrawItem::shown`).
                for o in scene.may_draw(sel, compiled.topology_of(pass)) {
                    // Static objects get their offsets after the per-frame part.
                    let at = if scene.moves(o) {
                        let at = take(std::mem::size_of::<ObjectUniforms>() as u64);
                        moving.push((o, at));
                        at
                    } else {
                        u64::MAX
                    };
                    objects.push((o, at));
                }
            }
        }
        slots.push(PassSlots { frame, params, objects, moving });
    }
    let per_frame = cursor.get().max(align) as usize;
    for s in &mut slots {
        for (_, at) in s.objects.iter_mut().filter(|(_, at)| *at == u64::MAX) {
            *at = take(std::mem::size_of::<ObjectUniforms>() as u64);
        }
    }
    let mut bytes = vec![0u8; cursor.get().max(align) as usize];
    for (k, &p) in compiled.plan.order.iter().enumerate() {
        if let Some((at, len)) = slots[k].params {
            write_params(compiled, p, &mut bytes[at as usize..(at + len) as usize]);
        }
    }
    Layout { slots, bytes, per_frame }
}
