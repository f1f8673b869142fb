//! One scheduled pass's GPU side: its group 0 (frame uniforms, inputs), its draws with their
//! material groups, its dispatch size and its attachments' load and store operations.

use std::collections::HashMap;
use std::num::NonZeroU64;

use smallvec::SmallVec;

use super::error::lookup;
use super::renderer::{ColorTarget, DrawItem, GpuPass, PassPipeline, Renderer};
use super::GpuError;
use crate::desc::{
    AlphaMode, Dispatch, Draw, Input, LoadColor, LoadDepth, MaterialBinding, PassDesc, PipelineDesc,
    RenderPipelineDesc, Uniform, ViewDesc, ViewUse,
};
use crate::layouts::{FrameUniforms, ObjectUniforms};

/// Material bind groups by (pipeline, material), shared by the passes of one build.
pub(super) type MaterialGroups = HashMap<(usize, usize), wgpu::BindGroup>;

impl Renderer {
    /// The GPU side of scheduled pass `k`.
    pub(super) fn gpu_pass(
        &self,
        device: &wgpu::Device,
        k: usize,
        material_groups: &mut MaterialGroups,
    ) -> Result<GpuPass, GpuError> {
        let compiled = &self.compiled;
        let p = compiled.plan.order[k];
        let pass = &compiled.graph.desc.passes[p];
        let builtin = match pass {
            PassDesc::Copy(c) => Some((Some(self.copy_op(c)?), None)),
            PassDesc::GenerateMips(m) => Some((None, Some(self.mip_steps(device, m)?))),
            _ => None,
        };
        if let Some((copy, mips)) = builtin {
            return Ok(self.builtin_pass(copy, mips));
        }
        let pi = lookup(&compiled.graph.pipelines, "pipeline", pass.pipeline().unwrap_or_default())?;
        let pipeline = &compiled.graph.desc.pipelines[pi];
        let (group0, group1) = match &self.pipelines[k] {
            PassPipeline::Render { group0, group1, .. } => (group0, Some(group1)),
            PassPipeline::Compute { group0, .. } => (group0, None),
            PassPipeline::Builtin => return Err(GpuError::NotInGraph { kind: "pipeline", name: pass.name().into() }),
        };
        let entries = self.group0_entries(k, pass, pipeline.uniforms().contains(&Uniform::Frame))?;
        let bind0 = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(pass.name()),
            layout: group0,
            entries: &entries,
        });
        let (mut bind1, mut draws, mut blend_from) = (SmallVec::new(), SmallVec::new(), 0);
        if let (Some(group1), PipelineDesc::Render(pdesc), PassDesc::Render(r)) = (group1, pipeline, pass) {
            (bind1, draws, blend_from) = self.material_draws(device, k, pi, pdesc, group1, material_groups)?;
            // A full-screen draw still sets group 1, empty; an empty selection draws nothing.
            if bind1.is_empty() && matches!(r.draw, Draw::FullScreen) {
                bind1.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: group1,
                    entries: &[],
                }));
            }
        }
        let dispatch = self.dispatch_size(pass)?;
        let pdesc = match pipeline {
            PipelineDesc::Render(p) => Some(p),
            PipelineDesc::Compute(_) => None,
        };
        let batched = self.batched(device, k, pi, pdesc, group1, material_groups, &mut bind1)?;
        let (colors, depth) = self.attachments(pass)?;
        let target = self.pass_target(p)?;
        let (viewport, scissor) = match pass {
            PassDesc::Render(r) => (
                r.viewport.map(|v| super::frame::region_in(&v, target)),
                r.scissor.map(|v| super::frame::region_in(&v, target)),
            ),
            _ => (None, None),
        };
        Ok(GpuPass {
            bind0: Some(bind0),
            copy: None,
            mips: None,
            bind1,
            draws,
            dispatch,
            target,
            viewport,
            scissor,
            colors,
            depth,
            dynamic: pipeline.uniforms().contains(&Uniform::Object),
            full_screen: matches!(pass, PassDesc::Render(r) if matches!(r.draw, Draw::FullScreen)),
            blend_from,
            batched,
            streams: match pdesc {
                Some(p) => super::vertex::slots(&p.vertex_layout).iter().map(|s| s.0).collect(),
                None => SmallVec::new(),
            },
        })
    }

    /// A built-in pass's GPU side (a copy or mip generation): no bind groups, draws or
    /// attachments of its own.
    fn builtin_pass(&self, copy: Option<super::copy::CopyOp>, mips: Option<super::mipgen::MipSteps>) -> GpuPass {
        GpuPass {
            bind0: None,
            copy,
            mips,
            bind1: SmallVec::new(),
            draws: SmallVec::new(),
            dispatch: [0; 3],
            target: self.size,
            colors: SmallVec::new(),
            depth: None,
            dynamic: false,
            full_screen: false,
            blend_from: 0,
            streams: SmallVec::new(),
            viewport: None,
            scissor: None,
            batched: Default::default(),
        }
    }

    /// A compute pass's workgroup counts: fixed, or covering its texture's mip level (the
    /// texture's own size: an image's is its file's, not the output's); zero where they are
    /// read from a buffer (see `batched`) and for other passes.
    fn dispatch_size(&self, pass: &PassDesc) -> Result<[u32; 3], GpuError> {
        let PassDesc::Compute(c) = pass else { return Ok([0; 3]) };
        Ok(match &c.dispatch {
            Dispatch::Fixed(x, y, z) => [*x, *y, *z],
            Dispatch::Cover { texture, mip, workgroup } => {
                let size = self.texture_size(lookup(&self.compiled.graph.textures, "texture", texture)?);
                let (w, h) = crate::desc::mip_extent(size, *mip);
                [w.div_ceil(workgroup.0), h.div_ceil(workgroup.1), 1]
            }
            Dispatch::Indirect { .. } => [0; 3],
        })
    }

    /// A mip generation pass's levels: every level below 0 of every layer of its texture,
    /// seen in the texture's own format.
    fn mip_steps(
        &self,
        device: &wgpu::Device,
        m: &crate::desc::GenerateMipsDesc,
    ) -> Result<super::mipgen::MipSteps, GpuError> {
        let g = &self.compiled.graph;
        let t = lookup(&g.textures, "texture", &m.texture)?;
        let tex = &g.desc.textures[t];
        let physical = self.textures[t]
            .as_ref()
            .ok_or_else(|| GpuError::NotInGraph { kind: "texture", name: tex.name.clone() })?;
        Ok(self.mipgen.steps(device, &physical.texture, tex.format.to_wgpu(), 0..tex.array_layers()))
    }

    /// Group 0: the pass's frame uniforms (if the pipeline binds them), then its inputs.
    fn group0_entries(
        &self,
        k: usize,
        pass: &PassDesc,
        frame: bool,
    ) -> Result<Vec<wgpu::BindGroupEntry<'_>>, GpuError> {
        let g = &self.compiled.graph;
        let slots = &self.slots[k];
        let view = |name: &str, desc: &ViewDesc, usage: ViewUse| {
            lookup(&g.textures, "texture", name).map(|t| self.view_of(self.view_index(t, desc, usage)))
        };
        let mut entries = Vec::new();
        if frame {
            entries.push(wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &self.arena,
                    offset: slots.frame,
                    size: NonZeroU64::new(std::mem::size_of::<FrameUniforms>() as u64),
                }),
            });
        }
        for input in pass.inputs() {
            let resource = match input {
                Input::Texture { texture, view: v, .. } => {
                    wgpu::BindingResource::TextureView(view(texture, v, ViewUse::Sampled)?)
                }
                Input::Storage { texture, view: v, .. } => {
                    wgpu::BindingResource::TextureView(view(texture, v, ViewUse::Storage)?)
                }
                Input::Previous { texture, .. } => {
                    let t = lookup(&g.textures, "texture", texture)?;
                    wgpu::BindingResource::TextureView(self.view_of(self.previous_view(t)))
                }
                Input::Sampler { sampler, .. } => {
                    wgpu::BindingResource::Sampler(&self.samplers[lookup(&g.samplers, "sampler", sampler)?])
                }
                // Composition resolved conditional inputs.
                Input::When { .. } => continue,
                Input::Params { .. } => {
                    let (offset, size) = slots.params.unwrap_or((0, 16));
                    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &self.arena,
                        offset,
                        size: NonZeroU64::new(size),
                    })
                }
                Input::StorageBuffer { buffer, .. }
                | Input::StorageBufferReadWrite { buffer, .. }
                | Input::UniformBuffer { buffer, .. } => {
                    let b = self.graph_buffer(buffer)?;
                    // Its own bytes of a slot that may be larger.
                    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &b.buffer,
                        offset: 0,
                        size: NonZeroU64::new(b.bytes),
                    })
                }
                Input::PreviousBuffer { buffer, .. } => {
                    let b = self.previous_buffer(buffer)?;
                    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &b.buffer,
                        offset: 0,
                        size: NonZeroU64::new(b.bytes),
                    })
                }
                Input::SceneObjects { .. }
                | Input::SceneBatches { .. }
                | Input::SceneInstances { .. }
                | Input::SceneLights { .. } => self.scene_binding(k, input)?,
            };
            entries.push(wgpu::BindGroupEntry { binding: input.binding(), resource });
        }
        Ok(entries)
    }

    /// A render pass's draws, one per selected object, and the material groups they use (one
    /// per material, shared with other passes of the same pipeline).
    #[allow(clippy::type_complexity)]
    fn material_draws(
        &self,
        device: &wgpu::Device,
        k: usize,
        pi: usize,
        pdesc: &RenderPipelineDesc,
        group1: &wgpu::BindGroupLayout,
        material_groups: &mut MaterialGroups,
    ) -> Result<(SmallVec<[wgpu::BindGroup; 4]>, SmallVec<[DrawItem; 8]>, usize), GpuError> {
        let wants_object = pdesc.uniforms.contains(&Uniform::Object);
        let (mut bind1, mut draws, mut blended) = (SmallVec::new(), SmallVec::new(), SmallVec::<[DrawItem; 4]>::new());
        let mut by_material: HashMap<usize, usize> = HashMap::new();
        let selection = self.compiled.graph.desc.passes[self.compiled.plan.order[k]].selection();
        for &(o, offset) in &self.slots[k].objects {
            let obj = &self.world.scene().objects[o];
            let next = bind1.len();
            let index = *by_material.entry(obj.material).or_insert(next);
            if index == next {
                let group = match material_groups.get(&(pi, obj.material)) {
                    Some(g) => g.clone(),
                    None => {
                        let g = self.material_group(device, pdesc, group1, obj.material, wants_object)?;
                        material_groups.insert((pi, obj.material), g.clone());
                        g
                    }
                };
                bind1.push(group);
            }
            let item = DrawItem {
                object: o,
                mesh: obj.mesh,
                mirrored: obj.mirrored(),
                bind1: index,
                offset: if wants_object { offset as u32 } else { 0 },
                centre: (obj.bounds.0 + obj.bounds.1) * 0.5,
                moving: self.world.scene().moves(o).then(|| {
                    let (lo, hi) = self.world.scene().meshes[obj.mesh].bounds();
                    (o, (lo + hi) * 0.5)
                }),
                shown: selection.is_none_or(|sel| self.world.scene().selects(sel, o)),
            };
            let blend = self.world.scene().materials.get(obj.material).is_some_and(|m| m.pbr.alpha == AlphaMode::Blend);
            if blend {
                blended.push(item);
            } else {
                draws.push(item);
            }
        }
        // Blended objects last; the others keep the scene's order.
        let blend_from = draws.len();
        draws.extend(blended);
        Ok((bind1, draws, blend_from))
    }

    /// Group 1 for one material: the object uniforms (at a dynamic offset), the material's
    /// textures in the slots the pipeline names, and its samplers.
    pub(super) fn material_group(
        &self,
        device: &wgpu::Device,
        pdesc: &RenderPipelineDesc,
        layout: &wgpu::BindGroupLayout,
        material: usize,
        wants_object: bool,
    ) -> Result<wgpu::BindGroup, GpuError> {
        let index = material;
        let material = &self.world.scene().materials[material];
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
            let resource = match m {
                MaterialBinding::Texture { slot, srgb, .. } => wgpu::BindingResource::TextureView(self.materials.view(
                    material.textures.get(slot).map(|p| p.as_path()),
                    srgb.unwrap_or(crate::desc::srgb_slot(slot)),
                )),
                MaterialBinding::TextureSampler { slot, .. } => wgpu::BindingResource::Sampler(
                    self.materials
                        .sampler(material, slot)
                        .ok_or_else(|| GpuError::NotInGraph { kind: "material sampler", name: slot.clone() })?,
                ),
                MaterialBinding::Factors { .. } => wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &self.materials.factors[index],
                    offset: 0,
                    size: None,
                }),
                MaterialBinding::Sampler { sampler, .. } => wgpu::BindingResource::Sampler(
                    &self.samplers[lookup(&self.compiled.graph.samplers, "sampler", sampler)?],
                ),
            };
            entries.push(wgpu::BindGroupEntry { binding: m.binding(), resource });
        }
        Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&material.name),
            layout,
            entries: &entries,
        }))
    }

    /// A render pass's colour and depth attachments with their operations; a transient
    /// attachment's contents are discarded.
    #[allow(clippy::type_complexity)]
    fn attachments(
        &self,
        pass: &PassDesc,
    ) -> Result<(SmallVec<[ColorTarget; 2]>, Option<(usize, wgpu::LoadOp<f32>, wgpu::StoreOp)>), GpuError> {
        let PassDesc::Render(r) = pass else { return Ok((SmallVec::new(), None)) };
        let names = &self.compiled.graph.textures;
        let store = |keep: bool, t: usize| {
            if keep && !self.transient[t] {
                wgpu::StoreOp::Store
            } else {
                wgpu::StoreOp::Discard
            }
        };
        let mut colors = SmallVec::new();
        for c in &r.color {
            let t = lookup(names, "texture", &c.texture)?;
            let resolve = c.resolve.as_deref().map(|n| lookup(names, "texture", n)).transpose()?;
            let load = match c.load {
                LoadColor::Clear(r, g, b, a) => wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                LoadColor::Load => wgpu::LoadOp::Load,
            };
            colors.push((self.view_index(t, &c.view, ViewUse::Attachment), resolve, load, store(c.store, t)));
        }
        let depth = match &r.depth {
            Some(d) => {
                let t = lookup(names, "texture", &d.texture)?;
                let load = match d.load {
                    LoadDepth::Clear(v) => wgpu::LoadOp::Clear(v),
                    LoadDepth::Load => wgpu::LoadOp::Load,
                };
                Some((self.view_index(t, &d.view, ViewUse::Attachment), load, store(d.store, t)))
            }
            None => None,
        };
        Ok((colors, depth))
    }
}
