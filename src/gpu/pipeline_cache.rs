//! Every scheduled pass's pipeline, built once per distinct description: keyed by value on
//! everything a pipeline is made of (its description, the pass's state overrides and the full
//! shader text handed to the device), so that a rebuild reuses what did not change.

use std::collections::HashMap;

use super::error::lookup;
use super::pipelines::{group_layout, render_pipeline};
use super::renderer::PassPipeline;
use super::GpuError;
use crate::compile::Compiled;
use crate::desc::{Input, PassDesc, PipelineDesc, SampleType, StateOverrides};

/// Everything a pipeline is built from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) struct PipelineKey {
    desc: PipelineDesc,
    overrides: StateOverrides,
    source: String,
    /// Group 0 bindings where the pass binds a float texture that cannot be filtered: their
    /// layout entries (and the samplers that sample them) are non-filtering.
    unfilterable: Vec<u32>,
}

/// Pipelines by what they are built from.
pub(super) type PipelineCache = HashMap<PipelineKey, PassPipeline>;

/// One pipeline per scheduled pass (clones where passes share one), the cache of them, and
/// how many were compiled rather than taken from `previous`.
pub(super) fn build_pipelines(
    device: &wgpu::Device,
    compiled: &Compiled,
    defines: &[&str],
    previous: Option<&PipelineCache>,
) -> Result<(Vec<PassPipeline>, PipelineCache, usize), GpuError> {
    let g = &compiled.graph;
    let mut modules: HashMap<usize, wgpu::ShaderModule> = HashMap::new();
    let mut cache = PipelineCache::new();
    let mut built = 0;
    let mut pipelines = Vec::with_capacity(compiled.plan.order.len());
    for &p in &compiled.plan.order {
        let pass = &g.desc.passes[p];
        let Some(pipeline) = pass.pipeline() else {
            pipelines.push(PassPipeline::Builtin);
            continue;
        };
        let pi = lookup(&g.pipelines, "pipeline", pipeline)?;
        let path = &g.shader_paths[pi];
        let shader = compiled
            .shaders
            .get(path)
            .ok_or_else(|| GpuError::NotInGraph { kind: "shader", name: path.display().to_string() })?;
        let overrides = match pass {
            PassDesc::Render(r) => r.overrides,
            _ => StateOverrides::default(),
        };
        let mut unfilterable = Vec::new();
        for input in pass.inputs() {
            if let Input::Texture { binding, texture, .. } | Input::Previous { binding, texture } = input {
                let t = lookup(&g.textures, "texture", texture)?;
                if g.desc.textures[t].format.sample_type() == SampleType::Unfilterable {
                    unfilterable.push(*binding);
                }
            }
        }
        let key = PipelineKey {
            desc: g.desc.pipelines[pi].clone(),
            overrides,
            source: shader.gpu_source(defines),
            unfilterable,
        };
        let mut get = |key: PipelineKey| -> PassPipeline {
            if let Some(found) = cache.get(&key) {
                return found.clone();
            }
            let pipeline = match previous.and_then(|c| c.get(&key)) {
                Some(old) => old.clone(),
                None => {
                    built += 1;
                    let module = modules.entry(pi).or_insert_with(|| {
                        device.create_shader_module(wgpu::ShaderModuleDescriptor {
                            label: Some(&path.display().to_string()),
                            source: wgpu::ShaderSource::Wgsl(key.source.as_str().into()),
                        })
                    });
                    let shader = shader.for_entries(&key.desc.entry_points());
                    build(device, module, &shader, &key.desc, key.overrides, &key.unfilterable)
                }
            };
            cache.insert(key, pipeline.clone());
            pipeline
        };
        let mut pipeline = get(key.clone());
        // Mirrored objects draw with the other front face (see `mirrored.rs`).
        if let (PipelineDesc::Render(desc), true) = (&key.desc, super::mirrored::draws_mirrored(compiled, pass)) {
            let other = get(PipelineKey { overrides: super::mirrored::flipped(desc, overrides), ..key.clone() });
            if let (PassPipeline::Render { mirrored, .. }, PassPipeline::Render { pipeline: flipped, .. }) =
                (&mut pipeline, other)
            {
                *mirrored = Some(flipped);
            }
        }
        pipelines.push(pipeline);
    }
    Ok((pipelines, cache, built))
}

/// A pipeline and its bind group layouts, from the shader's reflection.
fn build(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    shader: &crate::shader::ShaderInfo,
    desc: &PipelineDesc,
    overrides: StateOverrides,
    unfilterable: &[u32],
) -> PassPipeline {
    match desc {
        PipelineDesc::Render(desc) => {
            let vis = wgpu::ShaderStages::VERTEX_FRAGMENT;
            let group0 = group_layout(device, shader, 0, vis, unfilterable);
            let group1 = group_layout(device, shader, 1, vis, &[]);
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(&desc.name),
                bind_group_layouts: &[Some(&group0), Some(&group1)],
                immediate_size: 0,
            });
            let pipeline = render_pipeline(device, module, &layout, desc, overrides);
            PassPipeline::Render { pipeline, group0, group1, mirrored: None }
        }
        PipelineDesc::Compute(desc) => {
            let group0 = group_layout(device, shader, 0, wgpu::ShaderStages::COMPUTE, unfilterable);
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(&desc.name),
                bind_group_layouts: &[Some(&group0)],
                immediate_size: 0,
            });
            let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(&desc.name),
                layout: Some(&layout),
                module,
                entry_point: Some(&desc.entry),
                compilation_options: Default::default(),
                cache: None,
            });
            PassPipeline::Compute { pipeline, group0 }
        }
    }
}
