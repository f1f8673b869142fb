//! The uniform arena: every scheduled pass's `TgFrame` and parameter block, and one
//! `TgObject` per object it draws, at aligned offsets of one buffer written once per frame.

use smallvec::SmallVec;

use super::params::{params_size, write_params};
use crate::compile::Compiled;
use crate::desc::{Draw, PassDesc};
use crate::uniforms::{FrameUniforms, ObjectUniforms};

/// Where a scheduled pass's uniforms live in the arena.
pub(super) struct PassSlots {
    pub(super) frame: u64,
    pub(super) params: Option<(u64, u64)>,
    /// The objects it draws, each with its block's offset.
    pub(super) objects: SmallVec<[(usize, u64); 8]>,
}

/// Every scheduled pass's slots, and the arena's initial bytes (parameter blocks written;
/// the rest is written per frame), its length a multiple of `align`.
pub(super) fn layout(compiled: &Compiled, align: u64) -> (Vec<PassSlots>, Vec<u8>) {
    let up = |x: u64| x.div_ceil(align) * align;
    let mut cursor = 0u64;
    let mut take = |bytes: u64| {
        let at = cursor;
        cursor = up(cursor + bytes);
        at
    };
    let mut slots = Vec::with_capacity(compiled.plan.order.len());
    for &p in &compiled.plan.order {
        let pass = &compiled.graph.desc.passes[p];
        let frame = take(std::mem::size_of::<FrameUniforms>() as u64);
        let params = params_size(compiled, p).map(|s| (take(s), s));
        let mut objects = SmallVec::new();
        if let PassDesc::Render(r) = pass {
            if let Draw::Objects(sel) = &r.draw {
                for o in compiled.scene.selected(sel) {
                    objects.push((o, take(std::mem::size_of::<ObjectUniforms>() as u64)));
                }
            }
        }
        slots.push(PassSlots { frame, params, objects });
    }
    let mut bytes = vec![0u8; cursor.max(align) as usize];
    for (k, &p) in compiled.plan.order.iter().enumerate() {
        if let Some((at, len)) = slots[k].params {
            write_params(compiled, p, &mut bytes[at as usize..(at + len) as usize]);
        }
    }
    (slots, bytes)
}
