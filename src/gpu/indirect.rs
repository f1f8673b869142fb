//! Batched draws: instanced (one draw per batch of the objects a pass selects, when its
//! pipeline reads `SceneInstances`) and indirect (one draw per scene batch with arguments an
//! earlier pass wrote), and indirect dispatches.
//!
//! Every mesh has its own vertex and index buffers, so batches cannot be merged into one
//! multi-draw call: each batch is one `draw_indexed` or `draw_indexed_indirect`, and a frame
//! of thousands of objects costs as many calls as it has batches. Indirect draws give each
//! batch its place in the visible list as `first_instance`, which needs
//! `INDIRECT_FIRST_INSTANCE` (requested where the adapter has it).

use smallvec::SmallVec;

use super::pass_binding::MaterialGroups;
use super::renderer::Renderer;
use super::GpuError;
use crate::desc::{Dispatch, Draw, PassDesc, RenderPipelineDesc, Uniform};

/// One batch's draw.
pub(super) struct BatchDraw {
    pub(super) mesh: usize,
    /// Its material group, in the pass's `bind1`.
    pub(super) bind1: usize,
    /// Instanced: the first instance and how many.
    pub(super) instances: (u32, u32),
    /// Indirect: the arguments' offset.
    pub(super) offset: u64,
}

/// A pass's batched draws and indirect arguments.
#[derive(Default)]
pub(super) struct Batched {
    pub(super) draws: SmallVec<[BatchDraw; 4]>,
    /// The arguments buffer of indirect draws.
    pub(super) indirect: Option<wgpu::Buffer>,
    /// The arguments buffer and offset of an indirect dispatch.
    pub(super) dispatch: Option<(wgpu::Buffer, u64)>,
}

impl Renderer {
    /// Scheduled pass `k`'s batched draws, their material groups pushed onto `bind1`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn batched(
        &self,
        device: &wgpu::Device,
        k: usize,
        pi: usize,
        pdesc: Option<&RenderPipelineDesc>,
        group1: Option<&wgpu::BindGroupLayout>,
        material_groups: &mut MaterialGroups,
        bind1: &mut SmallVec<[wgpu::BindGroup; 4]>,
    ) -> Result<Batched, GpuError> {
        let p = self.compiled.plan.order[k];
        let pass = &self.compiled.graph.desc.passes[p];
        let mut out = Batched::default();
        if let PassDesc::Compute(c) = pass {
            if let Dispatch::Indirect { buffer, offset } = &c.dispatch {
                out.dispatch = Some((self.graph_buffer(buffer)?.buffer.clone(), *offset));
            }
            return Ok(out);
        }
        let (Some(pdesc), Some(group1), PassDesc::Render(r)) = (pdesc, group1, pass) else { return Ok(out) };
        let scene = &self.scene_buffers;
        // (scene batch, first instance, count) of each draw.
        let runs: Vec<(usize, u32, u32)> = match (&r.draw, scene.passes[k].instances) {
            (Draw::Indirect { buffer, .. }, _) => {
                if !device.features().contains(wgpu::Features::INDIRECT_FIRST_INSTANCE) {
                    return Err(GpuError::MissingFeature {
                        what: format!("pass `{}` (an indirect draw)", r.name),
                        feature: "INDIRECT_FIRST_INSTANCE",
                    });
                }
                out.indirect = Some(self.graph_buffer(buffer)?.buffer.clone());
                (0..scene.batches.len()).map(|b| (b, 0, 0)).collect()
            }
            (Draw::Objects(_), Some(i)) => scene.instances[i].1.clone(),
            _ => return Ok(out),
        };
        let base = match &r.draw {
            Draw::Indirect { offset, .. } => *offset,
            _ => 0,
        };
        let wants_object = pdesc.uniforms.contains(&Uniform::Object);
        let mut by_material: std::collections::HashMap<usize, usize> = Default::default();
        for (b, first, count) in runs {
            let batch = &scene.batches[b];
            let next = bind1.len();
            let index = *by_material.entry(batch.material).or_insert(next);
            if index == next {
                let group = match material_groups.get(&(pi, batch.material)) {
                    Some(g) => g.clone(),
                    None => {
                        let g = self.material_group(device, pdesc, group1, batch.material, wants_object)?;
                        material_groups.insert((pi, batch.material), g.clone());
                        g
                    }
                };
                bind1.push(group);
            }
            out.draws.push(BatchDraw {
                mesh: batch.mesh,
                bind1: index,
                instances: (first, count),
                offset: base + crate::buffers::DRAW_ARGS_BYTES * b as u64,
            });
        }
        Ok(out)
    }
}

/// Records a pass's batched draws (after its pipeline and group 0 are set).
pub(super) fn record_batches(
    rp: &mut wgpu::RenderPass<'_>,
    batched: &Batched,
    bind1: &[wgpu::BindGroup],
    dynamic: bool,
    streams: &[super::vertex::Stream],
    meshes: &[super::resources::GpuMesh],
) {
    for d in &batched.draws {
        rp.set_bind_group(1, &bind1[d.bind1], if dynamic { &[0] } else { &[] });
        let mesh = &meshes[d.mesh];
        for (slot, &stream) in streams.iter().enumerate() {
            rp.set_vertex_buffer(slot as u32, mesh.stream(stream).slice(..));
        }
        rp.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        match &batched.indirect {
            Some(args) => rp.draw_indexed_indirect(args, d.offset),
            None => rp.draw_indexed(0..mesh.count, 0, d.instances.0..d.instances.0 + d.instances.1),
        }
    }
}
