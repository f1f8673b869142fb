//! Bringing the GPU side up to the world: at each frame, the changes the world's journal
//! holds since the renderer last drew it. Moves (the common case, every frame for many
//! objects) rewrite only the moved objects' blocks and records, in runs of consecutive
//! bytes; any other change builds the scene-dependent half again (see `scene_state.rs`),
//! keeping pipelines, textures and the graph's buffers.

use super::frame::Placement;
use super::renderer::Renderer;
use super::GpuError;
use crate::world::{ItemKind, Refused, What, World};

impl Renderer {
    /// The world it draws.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world it draws, to change: the next frame draws the changes.
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Draws another world from the next frame on (the whole of it is synced then). A world
    /// holding items this graph cannot draw is refused, and handed back with the errors.
    pub fn set_world(&mut self, mut world: World) -> Result<(), Box<Refused>> {
        let errors = world.set_needs(std::sync::Arc::new(self.compiled.draw_needs()));
        if !errors.is_empty() {
            return Err(Box::new(Refused { world, errors }));
        }
        self.world = world;
        Ok(())
    }

    /// Bytes the last sync uploaded (its moves' blocks and records; a rebuild's whole arena).
    pub fn last_sync_bytes(&self) -> usize {
        self.sync_bytes
    }

    /// Why the world's latest changes are not drawn, where the device refused what they
    /// need (the last state that could be drawn is drawn meanwhile).
    pub fn world_error(&self) -> Option<&str> {
        self.world_error.as_deref()
    }

    /// Hands the world over (to another renderer, or a thread that changes it), leaving an
    /// empty one.
    pub fn take_world(&mut self) -> World {
        std::mem::take(&mut self.world)
    }

    /// Brings the GPU side up to the world's changes (what [`Renderer::render`] does first):
    /// call it to pay for the changes apart from recording. A failure (the device refusing
    /// a buffer) keeps the last synced state, and is tried again at the next call.
    pub fn sync(&mut self, queue: &wgpu::Queue) -> Result<(), GpuError> {
        self.sync_world(queue)
    }

    pub(super) fn sync_world(&mut self, queue: &wgpu::Queue) -> Result<(), GpuError> {
        self.sync_bytes = 0;
        let (id, revision) = self.synced;
        let changes = if id == self.world.id() { self.world.changes_since(revision) } else { None };
        let assets_kept =
            changes.is_some_and(|c| c.iter().all(|c| !matches!(c.kind, ItemKind::Mesh | ItemKind::Material)));
        let moves = changes.filter(|c| c.iter().all(|c| c.kind == ItemKind::Object && c.what == What::Moved));
        let done = match moves {
            Some(moved) => {
                let mut objects: Vec<usize> = moved.iter().map(|c| c.index as usize).collect();
                let moved_now = objects.clone();
                objects.extend_from_slice(&self.settling);
                let done = self.apply_moves(queue, objects);
                self.settling = moved_now;
                done
            }
            None => false,
        };
        if !done {
            self.rebuild_scene(queue, assets_kept)?;
        }
        self.synced = (self.world.id(), self.world.revision());
        self.world_error = None;
        Ok(())
    }

    /// Rewrites the blocks and scene records of moved objects (and of those moved last
    /// frame, whose `prev_world` catches up); `false` where an instanced pass that selects
    /// by a plane's side would batch other objects, which a rebuild handles. Each object is
    /// placed once (its inverse transpose), then each pass's block is written straight into
    /// the queue's staging memory, one write per run of consecutive blocks.
    fn apply_moves(&mut self, queue: &wgpu::Queue, mut objects: Vec<usize>) -> bool {
        if objects.is_empty() {
            return true;
        }
        // As bits, then back: sorted and without repeats, in time linear in the slots' words
        // (a sort of this frame's and last frame's moves cost more than the moves' blocks).
        let moved = ObjectSet::new(&objects, self.drawn.len());
        objects.clear();
        objects.extend(moved.iter());
        if !self.show_across_planes(&objects, &moved) {
            return false;
        }
        let scene = self.world.scene();
        let (mut placed, mut scratch) = (std::mem::take(&mut self.placed), std::mem::take(&mut self.scratch));
        placed.clear();
        placed.extend(objects.iter().map(|&o| Placement::new(scene.objects[o].world, self.drawn[o])));
        let stride = self.block_stride();
        let mut blocks: Vec<(usize, usize)> = Vec::with_capacity(objects.len());
        for k in 0..self.slots.len() {
            blocks.clear();
            blocks.extend(objects.iter().enumerate().filter_map(|(i, &o)| {
                let at = self.blocks[k].get(o).copied().filter(|&at| at != u64::MAX && at >= self.per_frame as u64)?;
                Some((i, at as usize))
            }));
            let tr = &self.transforms[k];
            for run in blocks.chunk_by(|a, b| a.1 + stride == b.1) {
                let start = run[0].1;
                let block = |&(i, _): &(usize, usize)| tr.placed_block(scene, objects[i], &placed[i]);
                self.sync_bytes += write_run(queue, &self.arena, (start, stride), run.iter().map(block), &mut scratch);
            }
        }
        self.sync_bytes += self.scene_buffers.write_moved(queue, scene, (&objects, &placed), &mut scratch);
        for gp in self.passes.iter_mut().chain(self.passes_odd.iter_mut()) {
            for d in &mut gp.draws[gp.blend_from..] {
                if moved.contains(d.object) {
                    d.centre = scene.objects[d.object].bounds.0.midpoint(scene.objects[d.object].bounds.1);
                }
            }
        }
        for &o in &objects {
            self.drawn[o] = scene.objects[o].world;
        }
        (self.placed, self.scratch) = (placed, scratch);
        true
    }

    /// Shows or hides the draws of moved objects in passes whose selection `touches` a
    /// plane's side, as they now reach it or not; `false` where an instanced pass would
    /// draw other objects (its batches are built again).
    fn show_across_planes(&mut self, objects: &[usize], moved: &ObjectSet) -> bool {
        let (g, scene) = (&self.compiled.graph.desc, self.world.scene());
        for (k, &p) in self.compiled.plan.order.iter().enumerate() {
            let Some(sel) = g.passes[p].selection().filter(|s| s.touches.is_some()) else { continue };
            let instanced = g.passes[p].inputs().iter().any(|i| matches!(i, crate::desc::Input::SceneInstances { .. }));
            if instanced {
                // Its batches hold the objects on the plane's side when they were built.
                if objects.iter().any(|&o| scene.selects_object(sel, &scene.objects[o], false)) {
                    return false;
                }
                continue;
            }
            for gp in [self.passes.get_mut(k), self.passes_odd.get_mut(k)].into_iter().flatten() {
                for d in gp.draws.iter_mut().filter(|d| moved.contains(d.object)) {
                    d.shown = scene.selects(sel, d.object);
                }
            }
        }
        true
    }

    /// The distance between consecutive `TgObject` blocks of the arena.
    fn block_stride(&self) -> usize {
        let align = u64::from(self.device.limits().min_uniform_buffer_offset_alignment).max(16);
        (std::mem::size_of::<crate::layouts::ObjectUniforms>() as u64).div_ceil(align) as usize * align as usize
    }

    /// Builds the scene-dependent half again from the world, and every pass's bind groups.
    /// `assets_kept`: no mesh or material changed, so theirs stay as they are.
    fn rebuild_scene(&mut self, queue: &wgpu::Queue, assets_kept: bool) -> Result<(), GpuError> {
        let device = self.device.clone();
        let scene = self.world.scene();
        if !assets_kept {
            let assets =
                super::scene_state::SceneAssets::new(&device, queue, &self.compiled, &self.world, &self.mipgen)?;
            self.meshes = assets.meshes;
            self.materials = assets.materials;
        }
        let state = super::scene_state::SceneState::new(&device, queue, &self.compiled, scene, &self.meshes);
        self.deform = state.deform;
        self.transforms = state.transforms;
        self.slots = state.slots;
        self.blocks = state.blocks;
        self.drawn = state.drawn;
        self.arena = state.arena;
        self.arena_cpu = state.arena_cpu;
        self.per_frame = state.per_frame;
        self.scene_buffers = state.scene_buffers;
        self.settling.clear();
        self.sync_bytes += self.arena_cpu.len();
        self.bind_passes(&device)
    }
}

/// Writes `items` into `buffer` from `start`, `stride` bytes apart, in one `write_buffer`
/// made in `scratch` (kept between calls, so a frame of moves allocates nothing of ours).
/// The bytes between items, padding no binding covers, are zeros. (`write_buffer_with` would
/// save the copy, but wgpu's API trace does not record it, and the upload tests read the
/// trace.) Returns the bytes written.
pub(super) fn write_run<T: bytemuck::Pod>(
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    (start, stride): (usize, usize),
    items: impl ExactSizeIterator<Item = T>,
    scratch: &mut Vec<u8>,
) -> usize {
    let size = std::mem::size_of::<T>();
    let n = items.len();
    if n == 0 {
        return 0;
    }
    scratch.clear();
    scratch.resize((n - 1) * stride + size, 0);
    for (i, item) in items.enumerate() {
        scratch[i * stride..i * stride + size].copy_from_slice(bytemuck::bytes_of(&item));
    }
    queue.write_buffer(buffer, start as u64, scratch);
    scratch.len()
}

/// Object slots as bits: whether a draw's object moved, in one look-up.
struct ObjectSet(Vec<u64>);

impl ObjectSet {
    fn new(objects: &[usize], slots: usize) -> ObjectSet {
        let mut words = vec![0u64; slots.div_ceil(64)];
        for &o in objects.iter().filter(|&&o| o < slots) {
            words[o / 64] |= 1 << (o % 64);
        }
        ObjectSet(words)
    }

    fn contains(&self, o: usize) -> bool {
        self.0.get(o / 64).is_some_and(|w| w & (1 << (o % 64)) != 0)
    }

    /// The slots in the set, in increasing order.
    fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().enumerate().flat_map(|(i, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                (w != 0).then(|| {
                    let bit = w.trailing_zeros() as usize;
                    w &= w - 1;
                    i * 64 + bit
                })
            })
        })
    }
}
