//! Batched draws: instanced (one draw per batch of the objects a pass selects, when its
//! pipeline reads `SceneInstances`) and indirect (one draw per scene batch with arguments an
//! earlier pass wrote), and indirect dispatches.
//!
//! Instanced draws bind each batch's mesh: one `draw_indexed` per batch. Indirect draws bind
//! the mesh pool (`mesh_pool.rs`) once, whose batches' arguments name their meshes by
//! `first_index` and `base_vertex`, so consecutive batches that share a material group are
//! one `multi_draw_indexed_indirect` (or, with `RenderOptions::multi_draw` off, one
//! `draw_indexed_indirect` each). Indirect draws give each batch its place in the visible
//! list as `first_instance`, which needs `INDIRECT_FIRST_INSTANCE` (requested where the
//! adapter has it).

use smallvec::SmallVec;

use super::pass_binding::MaterialGroups;
use super::renderer::Renderer;
use super::GpuError;
use crate::desc::{Dispatch, Draw, PassDesc, RenderPipelineDesc, Uniform};

/// One batch's draw.
pub(super) struct BatchDraw {
    pub(super) mesh: usize,
    /// Its objects mirror: drawn with the mirrored pipeline.
    pub(super) mirrored: bool,
    /// Its material group, in the pass's `bind1`.
    pub(super) bind1: usize,
    /// The first instance and how many.
    pub(super) instances: (u32, u32),
}

/// Consecutive indirect batches with one material group and handedness: one multi-draw.
pub(super) struct Run {
    /// Its material group, in the pass's `bind1`.
    pub(super) bind1: usize,
    /// Its batches mirror: drawn with the mirrored pipeline.
    pub(super) mirrored: bool,
    /// The first batch's arguments' offset.
    pub(super) offset: u64,
    /// How many batches.
    pub(super) count: u32,
}

/// The pooled meshes' buffers an indirect pass binds: its vertex streams and the indices.
pub(super) struct Pooled {
    streams: SmallVec<[wgpu::Buffer; 4]>,
    indices: wgpu::Buffer,
}

/// A pass's batched draws and indirect arguments.
#[derive(Default)]
pub(super) struct Batched {
    /// Instanced draws.
    pub(super) draws: SmallVec<[BatchDraw; 4]>,
    /// The arguments buffer of indirect draws.
    pub(super) indirect: Option<wgpu::Buffer>,
    /// Indirect draws, in runs of one material group.
    pub(super) runs: SmallVec<[Run; 4]>,
    /// The mesh pool, for indirect draws.
    pub(super) pooled: Option<Pooled>,
    /// One multi-draw per run, else one indirect draw per batch.
    pub(super) multi_draw: bool,
    /// The arguments buffer and offset of an indirect dispatch.
    pub(super) dispatch: Option<(wgpu::Buffer, u64)>,
}

impl Batched {
    /// The draw calls one frame records for its indirect draws.
    pub(super) fn indirect_calls(&self) -> usize {
        if self.multi_draw {
            self.runs.len()
        } else {
            self.runs.iter().map(|r| r.count as usize).sum()
        }
    }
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
        // A group 1 with nothing of the material in it is the same for every batch.
        let one_group = pdesc.material.is_empty() && !wants_object;
        let mut by_material: std::collections::HashMap<usize, usize> = Default::default();
        for (b, first, count) in runs {
            let batch = &scene.batches[b];
            let key = if one_group { usize::MAX } else { batch.material };
            let next = bind1.len();
            let index = *by_material.entry(key).or_insert(next);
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
            let offset = base + crate::layouts::DRAW_ARGS_BYTES * b as u64;
            let mirrored = batch.mirrored;
            if out.indirect.is_some() {
                match out.runs.last_mut() {
                    Some(run) if run.bind1 == index && run.mirrored == mirrored => run.count += 1,
                    _ => out.runs.push(Run { bind1: index, mirrored, offset, count: 1 }),
                }
            } else {
                out.draws.push(BatchDraw { mesh: batch.mesh, mirrored, bind1: index, instances: (first, count) });
            }
        }
        if out.indirect.is_some() {
            let pool = scene.pool.as_ref().ok_or(GpuError::NotInGraph { kind: "mesh pool", name: r.name.clone() })?;
            let streams = super::vertex::slots(&pdesc.vertex_layout).iter().map(|s| pool.stream(s.0).clone()).collect();
            out.pooled = Some(Pooled { streams, indices: pool.indices.clone() });
            out.multi_draw = self.options.multi_draw;
        }
        Ok(out)
    }
}

impl Renderer {
    /// The indirect draw calls a frame records, over every pass: one per run of batches that
    /// share a material group with multi-draw, else one per batch.
    pub fn indirect_draw_calls(&self) -> usize {
        self.passes.iter().map(|p| p.batched.indirect_calls()).sum()
    }
}

/// The pipelines a pass draws with: its own and, where it draws mirrored objects, the one
/// with the other front face; and which of them is set.
pub(super) struct Pipelines<'p> {
    pub(super) own: &'p wgpu::RenderPipeline,
    pub(super) mirrored: Option<&'p wgpu::RenderPipeline>,
    pub(super) set_mirrored: bool,
}

impl Pipelines<'_> {
    /// Sets the pipeline for objects that do or do not mirror, where it is not set already.
    pub(super) fn select(&mut self, rp: &mut wgpu::RenderPass<'_>, mirrored: bool) {
        let Some(other) = self.mirrored else { return };
        if mirrored != self.set_mirrored {
            rp.set_pipeline(if mirrored { other } else { self.own });
            self.set_mirrored = mirrored;
        }
    }
}

/// Records a pass's batched draws (after its pipeline and group 0 are set).
pub(super) fn record_batches(
    rp: &mut wgpu::RenderPass<'_>,
    pipelines: &mut Pipelines<'_>,
    batched: &Batched,
    bind1: &[wgpu::BindGroup],
    dynamic: bool,
    streams: &[super::vertex::Stream],
    meshes: &[super::resources::GpuMesh],
) {
    for d in &batched.draws {
        pipelines.select(rp, d.mirrored);
        rp.set_bind_group(1, &bind1[d.bind1], if dynamic { &[0] } else { &[] });
        let mesh = &meshes[d.mesh];
        for (slot, &stream) in streams.iter().enumerate() {
            rp.set_vertex_buffer(slot as u32, mesh.stream(stream).slice(..));
        }
        rp.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        rp.draw_indexed(0..mesh.count, 0, d.instances.0..d.instances.0 + d.instances.1);
    }
    let (Some(args), Some(pooled)) = (&batched.indirect, &batched.pooled) else { return };
    for (slot, buffer) in pooled.streams.iter().enumerate() {
        rp.set_vertex_buffer(slot as u32, buffer.slice(..));
    }
    rp.set_index_buffer(pooled.indices.slice(..), wgpu::IndexFormat::Uint32);
    for run in &batched.runs {
        pipelines.select(rp, run.mirrored);
        rp.set_bind_group(1, &bind1[run.bind1], if dynamic { &[0] } else { &[] });
        if batched.multi_draw {
            rp.multi_draw_indexed_indirect(args, run.offset, run.count);
        } else {
            for i in 0..u64::from(run.count) {
                rp.draw_indexed_indirect(args, run.offset + crate::layouts::DRAW_ARGS_BYTES * i);
            }
        }
    }
}
