//! Buffers of a graph without a GPU: their sizes, the scene's draw batches, and which
//! buffers share memory.

use std::collections::BTreeMap;

use crate::desc::{BufferDesc, BufferSize};
use crate::plan::Lifetime;
use crate::scene::Scene;
use crate::shader::ShaderInfo;

/// Objects that share a mesh, a material and a handedness: one instanced or indirect draw
/// (mirrored objects wind the other way, so they draw with the other front face).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Batch {
    /// Index into `Scene::meshes`.
    pub mesh: usize,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Whether its objects' world matrices mirror ([`crate::scene::Object::mirrored`]).
    pub mirrored: bool,
    /// Its objects, in scene order.
    pub objects: Vec<usize>,
}

/// The batches of `objects` (in that order), in order of each batch's first object.
pub fn batches(scene: &Scene, objects: impl IntoIterator<Item = usize>) -> Vec<Batch> {
    let mut index: BTreeMap<(usize, usize, bool), usize> = BTreeMap::new();
    let mut out: Vec<Batch> = Vec::new();
    for o in objects {
        let obj = &scene.objects[o];
        let key = (obj.mesh, obj.material, obj.mirrored());
        let b = *index.entry(key).or_insert_with(|| {
            out.push(Batch { mesh: key.0, material: key.1, mirrored: key.2, objects: Vec::new() });
            out.len() - 1
        });
        out[b].objects.push(o);
    }
    out
}

/// The size of a named struct as any of `shaders` declares it (its array stride), or of
/// a 32-bit scalar (`u32`, `i32`, `f32`).
pub fn struct_size<'a>(shaders: impl IntoIterator<Item = &'a ShaderInfo>, name: &str) -> Option<u32> {
    if matches!(name, "u32" | "i32" | "f32") {
        return Some(4);
    }
    shaders.into_iter().find_map(|s| s.structs.get(name).copied())
}

/// A buffer's bytes: `None` where its struct is declared by no shader. `objects` and
/// `lights` count the scene's (zero without a scene).
pub fn buffer_bytes(
    desc: &BufferDesc,
    struct_size: impl Fn(&str) -> Option<u32>,
    objects: u64,
    lights: u64,
) -> Option<u64> {
    let each = |s: &str| struct_size(s).map(u64::from);
    Some(match &desc.size {
        BufferSize::Bytes(n) => *n,
        BufferSize::Struct(s, n) => each(s)?.saturating_mul(*n),
        BufferSize::PerObject(s) => each(s)?.saturating_mul(objects),
        BufferSize::PerLight(s) => each(s)?.saturating_mul(lights),
    })
}

/// Which buffers share memory: a slot serves buffers whose lifetimes do not overlap, and
/// has the bytes of its largest.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BufferMemory {
    /// Per buffer: its slot, if allocated.
    pub slot_of: Vec<Option<usize>>,
    /// Per slot: its bytes.
    pub slot_bytes: Vec<u64>,
    /// Bytes if every allocated buffer had its own memory (both copies of a history buffer).
    pub naive_bytes: u64,
    /// Bytes of the slots (and history buffers' second copies).
    pub planned_bytes: u64,
}

/// A buffer as the memory planner sees it.
#[derive(Clone, Copy, Debug)]
pub struct BufferNode {
    /// Its bytes.
    pub bytes: u64,
    /// When it is used; `None` where no scheduled pass uses it (then it is not allocated).
    pub lifetime: Option<Lifetime>,
    /// May share: transient buffers do, persistent ones keep their contents.
    pub shareable: bool,
}

/// First fit, largest first: each shareable buffer joins the first slot none of whose
/// buffers is alive at the same time, else opens a slot. Buffers of any size share (a slot
/// is as large as its largest), so unlike textures there is no group whose colouring is
/// exact; `tests/buffers.rs` compares this with the brute-force optimum (see
/// `docs/architecture.md`).
pub fn plan_buffer_memory(nodes: &[BufferNode], reuse: bool) -> BufferMemory {
    let mut order: Vec<usize> = (0..nodes.len()).filter(|&b| nodes[b].lifetime.is_some()).collect();
    // Largest first; ties by index, for stable plans.
    order.sort_by_key(|&b| (std::cmp::Reverse(nodes[b].bytes), b));
    let mut slot_of = vec![None; nodes.len()];
    let mut slots: Vec<(u64, Vec<Lifetime>, bool)> = Vec::new();
    for b in order {
        let (n, life) = (&nodes[b], nodes[b].lifetime.expect("filtered above"));
        let fits =
            |s: &(u64, Vec<Lifetime>, bool)| s.2 && n.shareable && reuse && s.1.iter().all(|l| !l.overlaps(&life));
        let s = match slots.iter().position(fits) {
            Some(s) => s,
            None => {
                slots.push((0, Vec::new(), n.shareable));
                slots.len() - 1
            }
        };
        slots[s].0 = slots[s].0.max(n.bytes);
        slots[s].1.push(life);
        slot_of[b] = Some(s);
    }
    let naive_bytes = nodes.iter().filter(|n| n.lifetime.is_some()).map(|n| n.bytes).sum();
    let slot_bytes: Vec<u64> = slots.iter().map(|s| s.0).collect();
    BufferMemory { planned_bytes: slot_bytes.iter().sum(), slot_of, slot_bytes, naive_bytes }
}
