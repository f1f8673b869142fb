//! The size-dependent half of a renderer: textures from the memory plan (one per slot, a view
//! per logical texture, persistent ones kept across rebuilds) and every bind group.

use std::collections::HashMap;
use std::num::NonZeroU64;

use smallvec::SmallVec;

use super::renderer::{DrawItem, GpuPass, PassPipeline, Renderer};
use super::resources::{create_texture, usages, GpuTexture};
use super::GpuError;
use crate::desc::{
    Dispatch, Draw, Input, LoadColor, LoadDepth, MaterialBinding, PassDesc, PipelineDesc, TextureKind, Uniform,
};
use crate::uniforms::{FrameUniforms, ObjectUniforms};

impl Renderer {
    /// Creates the size-dependent textures and every bind group.
    pub(super) fn build_sized(&mut self, device: &wgpu::Device, previous: Option<&Renderer>) -> Result<(), GpuError> {
        let compiled = &self.compiled;
        let g = &compiled.graph.desc;
        let mut storage = vec![false; g.textures.len()];
        for pass in &g.passes {
            for i in pass.inputs() {
                if let Input::Storage { texture, .. } = i {
                    storage[compiled.graph.textures[texture]] = true;
                }
            }
        }
        let mut usage = usages(&g.textures, &compiled.graph.pass_nodes, &storage);
        if self.options.inspectable {
            for (u, t) in usage.iter_mut().zip(&g.textures) {
                if t.samples == 1 {
                    *u |= wgpu::TextureUsages::TEXTURE_BINDING;
                }
            }
        }
        let memory = compiled.memory_plan_for(self.size, self.options.reuse, self.options.srgb_views);
        let mut transient = vec![false; g.textures.len()];
        if self.options.transient_attachments && !self.options.inspectable {
            for (t, lifetime) in compiled.plan.lifetimes.iter().enumerate() {
                let single = lifetime.is_some_and(|l| l.first == l.last)
                    && memory.slot(memory.slot_of[t].unwrap_or(0)).len() == 1;
                let attachment_only =
                    usage[t] & !wgpu::TextureUsages::COPY_SRC == wgpu::TextureUsages::RENDER_ATTACHMENT;
                if single
                    && attachment_only
                    && t != compiled.graph.output
                    && g.textures[t].kind == TextureKind::Transient
                {
                    transient[t] = true;
                    usage[t] = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TRANSIENT_ATTACHMENT;
                }
            }
        }
        let mut textures: Vec<Option<GpuTexture>> = (0..g.textures.len()).map(|_| None).collect();
        let mut shared = vec![false; g.textures.len()];
        for members in memory.slots() {
            let first = members[0];
            if g.textures[first].kind != TextureKind::Transient && g.textures[first].kind != TextureKind::Persistent {
                continue; // images are loaded once, in `images`
            }
            let slot_usage = members.iter().fold(wgpu::TextureUsages::empty(), |u, &t| u | usage[t]);
            // Members whose formats differ in sRGB-ness share one texture of the linear format
            // (the one that can be a storage texture), each seen through a view of its own.
            let own = g.textures[first].format.to_wgpu();
            let mixed = members.iter().any(|&t| g.textures[t].format.to_wgpu() != own);
            let format = if mixed { own.remove_srgb_suffix() } else { own };
            let mut view_formats: Vec<wgpu::TextureFormat> =
                members.iter().map(|&t| g.textures[t].format.to_wgpu()).filter(|f| *f != format).collect();
            view_formats.sort_by_key(|f| format!("{f:?}"));
            view_formats.dedup();
            let size = g.textures[first].size.resolve(self.size);
            // A persistent texture of the same description keeps its contents across a rebuild.
            let kept = (g.textures[first].kind == TextureKind::Persistent)
                .then(|| previous.and_then(|p| p.persistent_texture(&g.textures[first], size, slot_usage)))
                .flatten();
            let physical = match kept {
                Some(texture) => texture,
                None => create_texture(device, &g.textures[first], format, size, slot_usage, &view_formats)?,
            };
            for &t in members {
                shared[t] = members.len() > 1;
                // A view may use only what its own format allows (no storage through sRGB).
                let view = physical.create_view(&wgpu::TextureViewDescriptor {
                    label: Some(&g.textures[t].name),
                    format: Some(g.textures[t].format.to_wgpu()),
                    usage: mixed.then_some(usage[t] & !wgpu::TextureUsages::COPY_SRC),
                    ..Default::default()
                });
                textures[t] = Some(GpuTexture { texture: physical.clone(), view });
            }
        }
        self.textures = textures;
        self.shared = shared;
        self.transient = transient;

        let mut passes = Vec::with_capacity(self.pipelines.len());
        // A material's group 1 depends on the pipeline description and the material only, so
        // passes drawing with one pipeline (its state overrides aside) share it: fewer objects
        // for the device to track, as a hand-written program would have. Layouts of equal
        // entries are one layout to wgpu.
        let mut material_groups: HashMap<(usize, usize), wgpu::BindGroup> = HashMap::new();
        for (k, &p) in compiled.plan.order.iter().enumerate() {
            let pass = &g.passes[p];
            let slots = &self.slots[k];
            let view = |name: &str| -> &wgpu::TextureView {
                let t = compiled.graph.textures[name];
                match (&self.textures[t], &self.images[t]) {
                    (Some(x), _) | (None, Some(x)) => &x.view,
                    (None, None) => &self.materials.white.view,
                }
            };
            let frame_binding = wgpu::BufferBinding {
                buffer: &self.arena,
                offset: slots.frame,
                size: NonZeroU64::new(std::mem::size_of::<FrameUniforms>() as u64),
            };
            let pi = compiled.graph.pipelines[pass.pipeline()];
            let mut entries = Vec::new();
            if compiled.graph.desc.pipelines[pi].uniforms().contains(&Uniform::Frame) {
                entries
                    .push(wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::Buffer(frame_binding) });
            }
            for input in pass.inputs() {
                let resource = match input {
                    Input::Texture { texture, .. } | Input::Storage { texture, .. } => {
                        wgpu::BindingResource::TextureView(view(texture))
                    }
                    Input::Sampler { sampler, .. } => {
                        wgpu::BindingResource::Sampler(&self.samplers[compiled.graph.samplers[sampler]])
                    }
                    Input::Params { .. } => {
                        let (offset, size) = slots.params.unwrap_or((0, 16));
                        wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &self.arena,
                            offset,
                            size: NonZeroU64::new(size),
                        })
                    }
                };
                entries.push(wgpu::BindGroupEntry { binding: input.binding(), resource });
            }
            let (group0, group1) = match &self.pipelines[k] {
                PassPipeline::Render { group0, group1, .. } => (group0, Some(group1)),
                PassPipeline::Compute { group0, .. } => (group0, None),
            };
            let bind0 = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(pass.name()),
                layout: group0,
                entries: &entries,
            });

            let mut bind1 = SmallVec::new();
            let mut draws = SmallVec::new();
            let mut by_material: HashMap<usize, usize> = HashMap::new();
            if let (Some(group1), PipelineDesc::Render(pdesc)) = (group1, &g.pipelines[pi]) {
                let wants_object = pdesc.uniforms.contains(&Uniform::Object);
                for &(o, offset) in &slots.objects {
                    let obj = &compiled.scene.objects[o];
                    let next = bind1.len();
                    let index = *by_material.entry(obj.material).or_insert(next);
                    if index == next {
                        let group = material_groups.entry((pi, obj.material)).or_insert_with(|| {
                            let material = &compiled.scene.materials[obj.material];
                            let mut entries = Vec::new();
                            if wants_object {
                                entries.push(wgpu::BindGroupEntry {
                                    binding: 0,
                                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                        buffer: &self.arena,
                                        offset: 0,
                                        size: NonZeroU64::new(std::mem::size_of::<ObjectUniforms>() as u64),
                                    }),
                                });
                            }
                            for m in &pdesc.material {
                                if let MaterialBinding::Texture { binding, slot, srgb } = m {
                                    let v =
                                        self.materials.view(material.textures.get(slot).map(|p| p.as_path()), *srgb);
                                    entries.push(wgpu::BindGroupEntry {
                                        binding: *binding,
                                        resource: wgpu::BindingResource::TextureView(v),
                                    });
                                }
                            }
                            for m in &pdesc.material {
                                if let MaterialBinding::Sampler { binding, sampler } = m {
                                    entries.push(wgpu::BindGroupEntry {
                                        binding: *binding,
                                        resource: wgpu::BindingResource::Sampler(
                                            &self.samplers[compiled.graph.samplers[sampler]],
                                        ),
                                    });
                                }
                            }
                            device.create_bind_group(&wgpu::BindGroupDescriptor {
                                label: Some(&material.name),
                                layout: group1,
                                entries: &entries,
                            })
                        });
                        bind1.push(group.clone());
                    }
                    draws.push(DrawItem {
                        mesh: obj.mesh,
                        bind1: index,
                        offset: if wants_object { offset as u32 } else { 0 },
                    });
                }
                // A full-screen draw still sets group 1, empty; an empty selection draws nothing.
                if bind1.is_empty() && matches!(pass, PassDesc::Render(r) if matches!(r.draw, Draw::FullScreen)) {
                    bind1.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: None,
                        layout: group1,
                        entries: &[],
                    }));
                }
            }
            let target = self.pass_target(p);
            let dispatch = match pass {
                PassDesc::Compute(c) => match &c.dispatch {
                    Dispatch::Fixed(x, y, z) => [*x, *y, *z],
                    Dispatch::Cover { texture, workgroup } => {
                        // An image's size is its file's, not its size description's.
                        let (w, h) = compiled.texture_extent(compiled.graph.textures[texture], self.size);
                        [w.div_ceil(workgroup.0), h.div_ceil(workgroup.1), 1]
                    }
                },
                PassDesc::Render(_) => [0; 3],
            };
            let store = |keep: bool, t: usize| {
                if keep && !self.transient[t] {
                    wgpu::StoreOp::Store
                } else {
                    wgpu::StoreOp::Discard
                }
            };
            let (colors, depth, full_screen) = match pass {
                PassDesc::Render(r) => (
                    r.color
                        .iter()
                        .map(|c| {
                            let t = compiled.graph.textures[&c.texture];
                            let load = match c.load {
                                LoadColor::Clear(r, g, b, a) => wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                                LoadColor::Load => wgpu::LoadOp::Load,
                            };
                            (t, c.resolve.as_ref().map(|n| compiled.graph.textures[n]), load, store(c.store, t))
                        })
                        .collect(),
                    r.depth.as_ref().map(|d| {
                        let t = compiled.graph.textures[&d.texture];
                        let load = match d.load {
                            LoadDepth::Clear(v) => wgpu::LoadOp::Clear(v),
                            LoadDepth::Load => wgpu::LoadOp::Load,
                        };
                        (t, load, store(d.store, t))
                    }),
                    matches!(r.draw, Draw::FullScreen),
                ),
                PassDesc::Compute(_) => (SmallVec::new(), None, false),
            };
            let dynamic = compiled.graph.desc.pipelines[pi].uniforms().contains(&Uniform::Object);
            passes.push(GpuPass { bind0, bind1, draws, dispatch, target, colors, depth, dynamic, full_screen });
        }
        self.passes = passes;
        Ok(())
    }

    /// The size of a pass's attachments (the output's for compute passes).
    pub(super) fn pass_target(&self, p: usize) -> (u32, u32) {
        let g = &self.compiled.graph;
        let first = match &g.desc.passes[p] {
            PassDesc::Render(r) => r.color.first().map(|c| &c.texture).or(r.depth.as_ref().map(|d| &d.texture)),
            PassDesc::Compute(_) => None,
        };
        match first {
            Some(name) => g.desc.textures[g.textures[name]].size.resolve(self.size),
            None => self.size,
        }
    }
}
