//! The size-dependent half of a renderer: textures from the memory plan (one per slot, a view
//! per logical texture, persistent ones kept across rebuilds), then every pass's bind groups
//! and attachments (`pass_binding.rs`).

use std::collections::HashMap;

use super::error::lookup;
use super::renderer::Renderer;
use super::resources::{create_texture, usages, GpuTexture};
use super::GpuError;
use crate::desc::{mip_extent, Dimension, Input, PassDesc, TextureDesc, TextureKind, View, ViewDesc, ViewUse};
use crate::plan::MemoryPlan;

impl Renderer {
    /// Creates the size-dependent textures and every pass's bind groups.
    pub(super) fn build_sized(&mut self, device: &wgpu::Device, previous: Option<&Renderer>) -> Result<(), GpuError> {
        let history_kept = self.create_textures(device, previous)?;
        // Passes that run on change run again where what they write was made anew.
        let g = &self.compiled.graph;
        let order = &self.compiled.plan.order;
        let writes_new = |k: usize| {
            let p = order[k];
            g.pass_nodes[p].writes.iter().any(|(w, _)| self.created[w.texture])
                || g.buffer_uses[p].writes.iter().any(|&b| self.buffers.created(b))
        };
        let mut on_change = std::mem::take(&mut self.on_change);
        on_change.refresh(previous.map(|p| &p.on_change), writes_new);
        self.on_change = on_change;
        let any_history = self.history.iter().any(Option::is_some) || self.buffers.has_history();
        // New history copies hold no previous frame; where a rebuild kept every one, last
        // frame's copies are still last frame's (reordered so that parity 0 writes next).
        match previous {
            Some(p) if any_history && history_kept && self.buffers.history_kept && p.clock.since_reset > 0 => {
                self.clock = p.clock.clone();
            }
            _ => self.clock.reset(),
        }
        self.parity = 0;
        self.bind_passes(device)
    }

    /// Every pass's bind groups and attachments, for both parities where the graph has
    /// history (the parity the next frame writes is kept).
    pub(super) fn bind_passes(&mut self, device: &wgpu::Device) -> Result<(), GpuError> {
        // A material's group 1 depends on the pipeline description and the material only, so
        // passes drawing with one pipeline (its state overrides aside) share it: fewer objects
        // for the device to track, as a hand-written program would have.
        let mut material_groups = HashMap::new();
        let has_history = self.history.iter().any(Option::is_some) || self.buffers.has_history();
        let next = self.parity;
        let mut sets = [Vec::new(), Vec::new()];
        for (parity, set) in sets.iter_mut().enumerate().take(if has_history { 2 } else { 1 }) {
            self.parity = parity;
            for k in 0..self.compiled.plan.order.len() {
                set.push(self.gpu_pass(device, k, &mut material_groups)?);
            }
        }
        self.parity = next;
        let [even, odd] = sets;
        self.passes = even;
        self.passes_odd = odd;
        Ok(())
    }

    /// Per logical texture: its usages, from how passes use it and the options.
    fn texture_usages(&self) -> Result<Vec<wgpu::TextureUsages>, GpuError> {
        let g = &self.compiled.graph;
        let mut storage = vec![false; g.desc.textures.len()];
        let mut attachment = vec![false; g.desc.textures.len()];
        let mut copied = vec![false; g.desc.textures.len()];
        for pass in &g.desc.passes {
            for i in pass.inputs() {
                if let Input::Storage { texture, .. } = i {
                    storage[lookup(&g.textures, "texture", texture)?] = true;
                }
            }
            if let Some(to) = match pass {
                PassDesc::Copy(c) => c.to.texture(),
                _ => None,
            } {
                copied[lookup(&g.textures, "texture", to)?] = true;
            }
            if let PassDesc::Render(r) = pass {
                let drawn = r.color.iter().flat_map(|c| std::iter::once(&c.texture).chain(&c.resolve));
                for name in drawn.chain(r.depth.as_ref().map(|d| &d.texture)) {
                    attachment[lookup(&g.textures, "texture", name)?] = true;
                }
            }
            // Mip generation draws each level from the one above.
            if let PassDesc::GenerateMips(m) = pass {
                attachment[lookup(&g.textures, "texture", &m.texture)?] = true;
            }
        }
        let mut usage = usages(&g.desc.textures, &g.pass_nodes, &storage, &attachment, &copied);
        // Last frame's copy is sampled, though `Previous` orders nothing (so is no read of
        // the scheduler's).
        for pass in &g.desc.passes {
            for i in pass.inputs() {
                if let Input::Previous { texture, .. } = i {
                    usage[lookup(&g.textures, "texture", texture)?] |= wgpu::TextureUsages::TEXTURE_BINDING;
                }
            }
        }
        if self.options.inspectable {
            for (u, t) in usage.iter_mut().zip(&g.desc.textures) {
                if t.samples == 1 {
                    *u |= wgpu::TextureUsages::TEXTURE_BINDING;
                }
            }
        }
        Ok(usage)
    }

    /// One physical texture per slot of the memory plan and one view per logical texture;
    /// marks the attachments that can be transient. Says whether every history texture was
    /// kept from `previous` (or there are none).
    fn create_textures(&mut self, device: &wgpu::Device, previous: Option<&Renderer>) -> Result<bool, GpuError> {
        let compiled = &self.compiled;
        let g = &compiled.graph.desc;
        let mut usage = self.texture_usages()?;
        let memory = compiled.memory_plan_for(self.size, self.options.reuse, self.options.srgb_views);
        let transient = self.transient_attachments(&memory, &mut usage);
        let mut textures: Vec<Option<GpuTexture>> = (0..g.textures.len()).map(|_| None).collect();
        let mut history: Vec<Option<[GpuTexture; 2]>> = (0..g.textures.len()).map(|_| None).collect();
        let mut view_usage = vec![None; g.textures.len()];
        let mut shared = vec![false; g.textures.len()];
        let mut created = vec![true; g.textures.len()];
        let mut all_history_kept = true;
        for members in memory.slots() {
            let first = members[0];
            if matches!(g.textures[first].kind, TextureKind::Image(_)) {
                continue; // images are loaded once, in `images`
            }
            let slot = self.slot_texture(device, previous, members, &usage)?;
            all_history_kept &= slot.history_kept;
            history[first] = slot.history;
            for &t in members {
                created[t] = slot.made;
                shared[t] = members.len() > 1;
                // A view may use only what its own format allows (no storage through sRGB).
                view_usage[t] = slot.mixed.then_some(usage[t] & !wgpu::TextureUsages::COPY_SRC);
                let whole = g.textures[t].whole_view();
                let view = create_view(&slot.physical, &g.textures[t], whole, view_usage[t], false);
                textures[t] = Some(GpuTexture { texture: slot.physical.clone(), view });
            }
        }
        self.textures = textures;
        self.created = created;
        self.history = history;
        self.shared = shared;
        self.transient = transient;
        self.create_sub_views(&view_usage)?;
        Ok(all_history_kept)
    }

    /// Which textures can be transient attachments (memoryless where the device allows):
    /// transient ones of one pass, alone in their slot, used only as attachments and not the
    /// output. Their usages become those of a transient attachment.
    fn transient_attachments(&self, memory: &MemoryPlan, usage: &mut [wgpu::TextureUsages]) -> Vec<bool> {
        let compiled = &self.compiled;
        let g = &compiled.graph.desc;
        let mut transient = vec![false; g.textures.len()];
        if !self.options.transient_attachments || self.options.inspectable {
            return transient;
        }
        for (t, lifetime) in compiled.plan.lifetimes.iter().enumerate() {
            let single = lifetime.is_some_and(|l| l.first == l.last)
                && memory.slot_of[t].is_some_and(|s| memory.slot(s).len() == 1);
            let attachment_only = usage[t] & !wgpu::TextureUsages::COPY_SRC == wgpu::TextureUsages::RENDER_ATTACHMENT;
            if single && attachment_only && t != compiled.graph.output && g.textures[t].kind == TextureKind::Transient {
                transient[t] = true;
                usage[t] = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TRANSIENT_ATTACHMENT;
            }
        }
        transient
    }

    /// The physical texture of one memory slot (`members`, the first describing it), kept
    /// from `previous` where it has a persistent or history texture of the same description,
    /// else made; a history texture's two copies with it.
    fn slot_texture(
        &self,
        device: &wgpu::Device,
        previous: Option<&Renderer>,
        members: &[usize],
        usage: &[wgpu::TextureUsages],
    ) -> Result<SlotTexture, GpuError> {
        let g = &self.compiled.graph.desc;
        let desc = &g.textures[members[0]];
        let slot_usage = members.iter().fold(wgpu::TextureUsages::empty(), |u, &t| u | usage[t]);
        // Members whose formats differ in sRGB-ness share one texture of the linear format
        // (the one that can be a storage texture), each seen through a view of its own.
        let own = desc.format.to_wgpu();
        let mixed = members.iter().any(|&t| g.textures[t].format.to_wgpu() != own);
        let format = if mixed { own.remove_srgb_suffix() } else { own };
        let mut view_formats: Vec<wgpu::TextureFormat> =
            members.iter().map(|&t| g.textures[t].format.to_wgpu()).filter(|f| *f != format).collect();
        view_formats.dedup();
        let size = desc.size.resolve(self.size);
        // A persistent texture of the same description keeps its contents across a rebuild.
        let kept = (desc.kind == TextureKind::Persistent)
            .then(|| previous.and_then(|p| p.persistent_texture(desc, size, slot_usage)))
            .flatten();
        let is_history = desc.kind.is_history();
        // History copies are cleared as attachments where there is no previous frame.
        let slot_usage = if is_history { slot_usage | wgpu::TextureUsages::RENDER_ATTACHMENT } else { slot_usage };
        // A history texture of the same description keeps both copies.
        let kept_history =
            is_history.then(|| previous.and_then(|p| p.history_textures(desc, size, slot_usage))).flatten();
        let history_kept = !is_history || kept_history.is_some();
        let (kept, kept_other) = match kept_history {
            Some([a, b]) => (Some(a), Some(b)),
            None => (kept, None),
        };
        let made = kept.is_none();
        let physical = match kept {
            Some(texture) => texture,
            None => create_texture(device, desc, format, size, slot_usage, &view_formats)?,
        };
        let mut history = None;
        if is_history {
            let other = match kept_other {
                Some(t) => t,
                None => create_texture(device, desc, format, size, slot_usage, &view_formats)?,
            };
            let whole = desc.whole_view();
            let copy = |t: wgpu::Texture| {
                let view = create_view(&t, desc, whole, None, false);
                GpuTexture { texture: t, view }
            };
            history = Some([copy(physical.clone()), copy(other)]);
        }
        Ok(SlotTexture { physical, made, mixed, history, history_kept })
    }

    /// Both copies of a history texture of this renderer matching a description, for a
    /// successor to keep: first the copy the next frame would write, so that the successor's
    /// parity 0 writes it.
    fn history_textures(
        &self,
        desc: &TextureDesc,
        size: (u32, u32),
        usage: wgpu::TextureUsages,
    ) -> Option<[wgpu::Texture; 2]> {
        let t = *self.compiled.graph.textures.get(&desc.name)?;
        let old = &self.compiled.graph.desc.textures[t];
        let copies = self.history.get(t)?.as_ref()?;
        let texture = &copies[0].texture;
        let same = old.kind == desc.kind
            && old.format == desc.format
            && old.samples == desc.samples
            && (texture.width(), texture.height()) == size
            && texture.usage() == usage;
        let next = self.parity;
        same.then(|| [copies[next].texture.clone(), copies[1 - next].texture.clone()])
    }

    /// A view for every use of part of a texture (a mip, a layer, another dimension), each
    /// made once; uses of the whole texture take its default view.
    fn create_sub_views(&mut self, view_usage: &[Option<wgpu::TextureUsages>]) -> Result<(), GpuError> {
        let g = &self.compiled.graph;
        let mut sub_views = Vec::new();
        let mut index = HashMap::new();
        for pass in &g.desc.passes {
            for (name, desc, usage) in view_uses(pass) {
                let t = lookup(&g.textures, "texture", name)?;
                let tex = &g.desc.textures[t];
                let Ok(view) = desc.resolve(tex, usage) else { continue };
                let depth_only = depth_only(tex, usage);
                if (view == tex.whole_view() && !depth_only) || index.contains_key(&(t, view, depth_only)) {
                    continue;
                }
                let physical = match (&self.textures[t], &self.images[t]) {
                    (Some(x), _) | (None, Some(x)) => &x.texture,
                    (None, None) => continue,
                };
                let mips = physical.mip_level_count();
                if view.mips.1 != u32::MAX && view.mips.0 + view.mips.1 > mips {
                    return Err(GpuError::Shape {
                        texture: tex.name.clone(),
                        message: format!(
                            "a pass uses mip level {}, but at this output size it has {mips}",
                            view.mips.0 + view.mips.1 - 1
                        ),
                    });
                }
                index.insert((t, view, depth_only), g.desc.textures.len() + sub_views.len());
                sub_views.push((t, create_view(physical, tex, view, view_usage[t], depth_only)));
            }
        }
        self.sub_views = sub_views;
        self.sub_view_index = index;
        Ok(())
    }

    /// The index of the view a pass uses for (part of) texture `t`: below the texture count,
    /// a texture's default view; above, one of the sub-resource views.
    pub(super) fn view_index(&self, t: usize, desc: &ViewDesc, usage: ViewUse) -> usize {
        let tex = &self.compiled.graph.desc.textures[t];
        match desc.resolve(tex, usage) {
            Ok(view) => self.sub_view_index.get(&(t, view, depth_only(tex, usage))).copied().unwrap_or(t),
            Err(_) => t,
        }
    }

    /// The size of a texture at this renderer's output size: an image's own, else its
    /// description's.
    pub(super) fn texture_size(&self, t: usize) -> (u32, u32) {
        match &self.images[t] {
            Some(image) => (image.texture.width(), image.texture.height()),
            None => self.compiled.graph.desc.textures[t].size.resolve(self.size),
        }
    }

    /// The size of a pass's attachments, at their mip level (the output's for compute
    /// passes).
    pub(super) fn pass_target(&self, p: usize) -> Result<(u32, u32), GpuError> {
        let g = &self.compiled.graph;
        let first = match &g.desc.passes[p] {
            PassDesc::Render(r) => {
                r.color.first().map(|c| (&c.texture, &c.view)).or(r.depth.as_ref().map(|d| (&d.texture, &d.view)))
            }
            _ => None,
        };
        match first {
            Some((name, view)) => {
                let t = lookup(&g.textures, "texture", name)?;
                let mip = view.resolve(&g.desc.textures[t], ViewUse::Attachment).map_or(0, |v| v.mips.0);
                Ok(mip_extent(self.texture_size(t), mip))
            }
            None => Ok(self.size),
        }
    }
}

/// The textures a pass uses through views, with how it uses each.
/// The attachment, sampled and storage views a pass names (copies make their own).
fn view_uses(pass: &PassDesc) -> impl Iterator<Item = (&str, &ViewDesc, ViewUse)> {
    pass.view_uses().into_iter().filter(|u| u.usage != ViewUse::Copy).map(|u| (u.texture, u.view, u.usage))
}

/// Whether a use needs a depth-only view: shaders sample the depth of a depth-stencil format.
fn depth_only(tex: &TextureDesc, usage: ViewUse) -> bool {
    usage == ViewUse::Sampled && tex.format.to_wgpu().has_stencil_aspect()
}

/// A view of a physical texture: the logical texture's format (its depth aspect alone where
/// `depth_only`), the view's mips, layers and dimension.
fn create_view(
    physical: &wgpu::Texture,
    tex: &TextureDesc,
    view: View,
    usage: Option<wgpu::TextureUsages>,
    depth_only: bool,
) -> wgpu::TextureView {
    use wgpu::TextureViewDimension as V;
    physical.create_view(&wgpu::TextureViewDescriptor {
        label: Some(&tex.name),
        format: (!depth_only).then(|| tex.format.to_wgpu()),
        aspect: if depth_only { wgpu::TextureAspect::DepthOnly } else { wgpu::TextureAspect::All },
        dimension: Some(match view.dimension {
            Dimension::D2 => V::D2,
            Dimension::D2Array => V::D2Array,
            Dimension::Cube => V::Cube,
            Dimension::CubeArray => V::CubeArray,
            Dimension::D3 => V::D3,
        }),
        usage,
        base_mip_level: view.mips.0,
        mip_level_count: (view.mips.1 != u32::MAX).then_some(view.mips.1),
        base_array_layer: view.layers.0,
        array_layer_count: Some(view.layers.1),
    })
}

/// One memory slot's physical texture, as made or kept.
struct SlotTexture {
    physical: wgpu::Texture,
    /// Made by this build rather than kept from the previous renderer.
    made: bool,
    /// Its members' formats differ in sRGB-ness: each is seen through a view of its own.
    mixed: bool,
    /// For a history texture: both copies, with their views.
    history: Option<[GpuTexture; 2]>,
    /// False for a history texture whose copies were made anew.
    history_kept: bool,
}
