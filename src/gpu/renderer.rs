//! A compiled graph on a device: everything created once, then frames recorded into one
//! command encoder without allocating.

use std::collections::HashMap;
use std::num::NonZeroU64;

use super::frame::PassTransforms;
use super::pipelines::{group_layout, render_pipeline};
use super::resources::{
    create_sampler, create_texture, decode_image, texture_size, upload_image, usages, GpuMesh, GpuTexture,
    MaterialImages,
};
use super::GpuError;
use crate::compile::Compiled;
use crate::desc::{
    Dispatch, Draw, Input, LoadColor, LoadDepth, MaterialBinding, PassDesc, PipelineDesc, StateOverrides, TextureKind,
    Uniform,
};
use crate::shader::{BindingKind, CLIP_DISTANCES};
use crate::uniforms::{FrameUniforms, ObjectUniforms};

/// Choices made when realizing a graph.
#[derive(Clone, Copy, Debug)]
pub struct RenderOptions {
    /// Use hardware clip distances where the device has them; `false` forces the shaders'
    /// discard fallback (for comparing the two).
    pub hardware_clip_distances: bool,
    /// Let transient textures with disjoint lifetimes share memory. Off, every texture keeps
    /// its own contents to the end of the frame (for dumps and debugging).
    pub reuse: bool,
    /// Mark attachments used by one pass only as `TRANSIENT_ATTACHMENT`; set it where
    /// `AdapterInfo::transient_saves_memory` says so (tile-based GPUs).
    pub transient_attachments: bool,
    /// Make every texture sampleable, so that a viewer can show any of them.
    pub inspectable: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { hardware_clip_distances: true, reuse: true, transient_attachments: false, inspectable: false }
    }
}

impl RenderOptions {
    /// The defaults, with transient attachments where the adapter says they save memory.
    pub fn for_adapter(info: &wgpu::AdapterInfo) -> RenderOptions {
        RenderOptions { transient_attachments: info.transient_saves_memory == Some(true), ..Default::default() }
    }
}

/// A graph realized on a device.
pub struct Renderer {
    pub(super) compiled: Compiled,
    size: (u32, u32),
    clip_distances: bool,
    options: RenderOptions,
    pub(super) textures: Vec<Option<GpuTexture>>,
    /// Per logical texture: whether it shares its memory with another.
    shared: Vec<bool>,
    /// Per logical texture: a transient attachment, whose store op must discard.
    transient: Vec<bool>,
    pub(super) images: Vec<Option<GpuTexture>>,
    samplers: Vec<wgpu::Sampler>,
    pub(super) meshes: Vec<GpuMesh>,
    pub(super) materials: MaterialImages,
    pub(super) pipelines: Vec<PassPipeline>,
    pub(super) passes: Vec<GpuPass>,
    pub(super) transforms: Vec<PassTransforms>,
    pub(super) slots: Vec<PassSlots>,
    pub(super) arena: wgpu::Buffer,
    pub(super) arena_cpu: Vec<u8>,
    /// Pipelines by a hash of everything they are built from, kept for the next rebuild.
    pipeline_cache: HashMap<u64, PassPipeline>,
    /// How many pipelines this renderer compiled (the rest came from its predecessor).
    pipelines_built: usize,
    pub(super) timer: Option<super::timing::GpuTimer>,
    /// Microseconds spent recording each scheduled pass in the last frame.
    pub(super) cpu_us: Vec<f64>,
    /// Microseconds of the whole last `render` call: uniforms, upload and recording.
    pub(super) frame_cpu_us: f64,
}

/// One pass's time in the last frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    /// The pass.
    pub name: String,
    /// GPU milliseconds, where the device has timestamp queries and timing is on.
    pub gpu_ms: Option<f64>,
    /// CPU microseconds to record it.
    pub cpu_us: f64,
}

#[derive(Clone)]
pub(super) enum PassPipeline {
    Render { pipeline: wgpu::RenderPipeline, group0: wgpu::BindGroupLayout, group1: wgpu::BindGroupLayout },
    Compute { pipeline: wgpu::ComputePipeline, group0: wgpu::BindGroupLayout },
}

/// Where a scheduled pass's uniforms live in the arena buffer.
pub(super) struct PassSlots {
    pub(super) frame: u64,
    pub(super) params: Option<(u64, u64)>,
    pub(super) objects: Vec<(usize, u64)>,
}

pub(super) struct GpuPass {
    pub(super) bind0: wgpu::BindGroup,
    pub(super) bind1: Vec<wgpu::BindGroup>,
    pub(super) draws: Vec<DrawItem>,
    pub(super) dispatch: [u32; 3],
    pub(super) target: (u32, u32),
    /// Colour attachments: texture, resolve texture, load and store ops.
    pub(super) colors: Vec<(usize, Option<usize>, wgpu::LoadOp<wgpu::Color>, wgpu::StoreOp)>,
    /// The depth attachment: texture, load and store ops.
    pub(super) depth: Option<(usize, wgpu::LoadOp<f32>, wgpu::StoreOp)>,
    /// Whether group 1 takes a dynamic offset (the pipeline binds `Object`).
    pub(super) dynamic: bool,
    /// Draws one full-screen triangle rather than objects.
    pub(super) full_screen: bool,
}

pub(super) struct DrawItem {
    pub(super) mesh: usize,
    pub(super) bind1: usize,
    pub(super) offset: u32,
}

impl Renderer {
    /// Realizes a compiled graph at an output size. wgpu errors are caught and returned.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: Compiled,
        size: (u32, u32),
    ) -> Result<Renderer, GpuError> {
        Self::with_options(device, queue, compiled, size, RenderOptions::default())
    }

    /// [`Renderer::new`] with options.
    pub fn with_options(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: Compiled,
        size: (u32, u32),
        options: RenderOptions,
    ) -> Result<Renderer, GpuError> {
        check_size(device, size)?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let clip_distances =
            device.features().contains(wgpu::Features::CLIP_DISTANCES) && options.hardware_clip_distances;
        let result = Self::build(device, queue, compiled, size, clip_distances, options, None);
        let error = pollster::block_on(scope.pop());
        match (result, error) {
            (Ok(r), None) => Ok(r),
            (Err(e), _) => Err(e),
            (Ok(_), Some(e)) => Err(GpuError::Wgpu {
                what: "creating the graph's pipelines and resources".into(),
                message: super::error::describe(&e),
            }),
        }
    }

    fn build(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: Compiled,
        size: (u32, u32),
        clip_distances: bool,
        options: RenderOptions,
        previous: Option<&Renderer>,
    ) -> Result<Renderer, GpuError> {
        let g = &compiled.graph.desc;
        let defines: &[&str] = if clip_distances { &[CLIP_DISTANCES] } else { &[] };
        let mut modules: HashMap<usize, wgpu::ShaderModule> = HashMap::new();
        let mut cache: HashMap<u64, PassPipeline> = HashMap::new();
        let mut pipelines_built = 0;
        let mut pipelines = Vec::new();
        for &p in &compiled.plan.order {
            let pass = &g.passes[p];
            let pi = compiled.graph.pipelines[pass.pipeline()];
            let overrides = match pass {
                PassDesc::Render(r) => r.overrides,
                PassDesc::Compute(_) => StateOverrides::default(),
            };
            let shader = &compiled.shaders[&compiled.graph.shader_paths[pi]];
            let source = shader.gpu_source(defines);
            let key = pipeline_key(&g.pipelines[pi], overrides, &source);
            if let Some(old) = previous.and_then(|p| p.pipeline_cache.get(&key)) {
                cache.entry(key).or_insert_with(|| old.clone());
            }
            if !cache.contains_key(&key) {
                pipelines_built += 1;
            }
            let built = cache.entry(key).or_insert_with(|| {
                let module = modules.entry(pi).or_insert_with(|| {
                    device.create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some(&compiled.graph.shader_paths[pi].display().to_string()),
                        source: wgpu::ShaderSource::Wgsl(source.into()),
                    })
                });
                match &g.pipelines[pi] {
                    PipelineDesc::Render(desc) => {
                        let vis = wgpu::ShaderStages::VERTEX_FRAGMENT;
                        let group0 = group_layout(device, shader, 0, vis);
                        let group1 = group_layout(device, shader, 1, vis);
                        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                            label: Some(&desc.name),
                            bind_group_layouts: &[Some(&group0), Some(&group1)],
                            immediate_size: 0,
                        });
                        let pipeline = render_pipeline(device, module, &layout, desc, overrides);
                        PassPipeline::Render { pipeline, group0, group1 }
                    }
                    PipelineDesc::Compute(desc) => {
                        let group0 = group_layout(device, shader, 0, wgpu::ShaderStages::COMPUTE);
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
            });
            pipelines.push(match built {
                PassPipeline::Render { pipeline, group0, group1 } => {
                    PassPipeline::Render { pipeline: pipeline.clone(), group0: group0.clone(), group1: group1.clone() }
                }
                PassPipeline::Compute { pipeline, group0 } => {
                    PassPipeline::Compute { pipeline: pipeline.clone(), group0: group0.clone() }
                }
            });
        }

        let scene = &compiled.scene;
        let meshes = scene.meshes.iter().map(|m| GpuMesh::new(device, m)).collect();
        let samplers = g.samplers.iter().map(|s| create_sampler(device, s)).collect();
        let mut images = Vec::new();
        for (t, path) in g.textures.iter().zip(&compiled.graph.image_paths) {
            images.push(match path {
                Some(p) => Some(upload_image(
                    device,
                    queue,
                    &t.name,
                    &decode_image(p)?,
                    t.format.to_wgpu(),
                    wgpu::TextureUsages::TEXTURE_BINDING
                        | wgpu::TextureUsages::COPY_DST
                        | wgpu::TextureUsages::COPY_SRC,
                )),
                None => None,
            });
        }

        // The arena: every pass's frame and parameter block and every drawn object's block.
        let align = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
        let up = |x: u64| x.div_ceil(align) * align;
        let mut cursor = 0u64;
        let mut slots = Vec::new();
        let mut transforms = Vec::new();
        for &p in &compiled.plan.order {
            let pass = &g.passes[p];
            transforms.push(PassTransforms::new(pass, scene));
            let frame = cursor;
            cursor = up(cursor + std::mem::size_of::<FrameUniforms>() as u64);
            let params = params_size(&compiled, p).map(|s| {
                let at = cursor;
                cursor = up(cursor + s);
                (at, s)
            });
            let mut objects = Vec::new();
            if let PassDesc::Render(r) = pass {
                if let Draw::Objects(sel) = &r.draw {
                    for (o, obj) in scene.objects.iter().enumerate() {
                        let tagged = sel.tags.is_empty() || obj.tags.iter().any(|t| sel.tags.contains(t));
                        let excluded = obj.tags.iter().any(|t| sel.exclude.contains(t));
                        let side = sel.touches.as_ref().is_none_or(|s| {
                            let side = match s {
                                crate::desc::PlaneSide::Above(_) => crate::desc::Side::Above,
                                crate::desc::PlaneSide::Below(_) => crate::desc::Side::Below,
                            };
                            scene.planes.get(s.plane()).is_some_and(|pl| obj.touches(pl, side))
                        });
                        if tagged && !excluded && side {
                            objects.push((o, cursor));
                            cursor = up(cursor + std::mem::size_of::<ObjectUniforms>() as u64);
                        }
                    }
                }
            }
            slots.push(PassSlots { frame, params, objects });
        }
        let arena = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("tidegraph uniforms"),
            size: cursor.max(align),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut arena_cpu = vec![0u8; cursor.max(align) as usize];
        for (k, &p) in compiled.plan.order.iter().enumerate() {
            if let Some((at, len)) = slots[k].params {
                write_params(&compiled, p, &mut arena_cpu[at as usize..(at + len) as usize]);
            }
        }

        let compiled_passes = compiled.plan.order.len();
        let mut materials = MaterialImages::new(device, queue);
        for p in &g.pipelines {
            let PipelineDesc::Render(p) = p else { continue };
            for m in &p.material {
                let MaterialBinding::Texture { slot, srgb, .. } = m else { continue };
                for mat in &scene.materials {
                    if let Some(path) = mat.textures.get(slot) {
                        materials.load(device, queue, path, *srgb)?;
                    }
                }
            }
        }
        let mut r = Renderer {
            materials,
            compiled,
            size,
            clip_distances,
            options,
            textures: Vec::new(),
            shared: Vec::new(),
            transient: Vec::new(),
            images,
            samplers,
            meshes,
            pipelines,
            passes: Vec::new(),
            transforms,
            slots,
            arena,
            arena_cpu,
            pipeline_cache: cache,
            pipelines_built,
            timer: None,
            cpu_us: vec![0.0; compiled_passes],
            frame_cpu_us: 0.0,
        };
        r.build_sized(device, previous)?;
        Ok(r)
    }

    /// Creates the size-dependent textures and every bind group.
    fn build_sized(&mut self, device: &wgpu::Device, previous: Option<&Renderer>) -> Result<(), GpuError> {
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
        let memory = compiled.memory_plan(self.size, self.options.reuse);
        let mut transient = vec![false; g.textures.len()];
        if self.options.transient_attachments && !self.options.inspectable {
            for (t, lifetime) in compiled.plan.lifetimes.iter().enumerate() {
                let single = lifetime.is_some_and(|l| l.first == l.last)
                    && memory.slots[memory.slot_of[t].unwrap_or(0)].len() == 1;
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
        for members in &memory.slots {
            let first = members[0];
            if g.textures[first].kind != TextureKind::Transient && g.textures[first].kind != TextureKind::Persistent {
                continue; // images are loaded once, in `images`
            }
            let slot_usage = members.iter().fold(wgpu::TextureUsages::empty(), |u, &t| u | usage[t]);
            let mut view_formats: Vec<wgpu::TextureFormat> =
                members.iter().map(|&t| g.textures[t].format.to_wgpu()).collect();
            view_formats.retain(|f| *f != g.textures[first].format.to_wgpu());
            view_formats.dedup();
            let size = texture_size(&g.textures[first].size, self.size);
            // A persistent texture of the same description keeps its contents across a rebuild.
            let kept = (g.textures[first].kind == TextureKind::Persistent)
                .then(|| previous.and_then(|p| p.persistent_texture(&g.textures[first], size, slot_usage)))
                .flatten();
            let physical = match kept {
                Some(texture) => GpuTexture { view: texture.create_view(&Default::default()), texture },
                None => create_texture(device, &g.textures[first], size, slot_usage, &view_formats)?,
            };
            for &t in members {
                shared[t] = members.len() > 1;
                let view = physical.texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some(&g.textures[t].name),
                    format: Some(g.textures[t].format.to_wgpu()),
                    ..Default::default()
                });
                textures[t] = Some(GpuTexture { texture: physical.texture.clone(), view });
            }
        }
        self.textures = textures;
        self.shared = shared;
        self.transient = transient;

        let mut passes = Vec::with_capacity(self.pipelines.len());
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

            let mut bind1 = Vec::new();
            let mut draws = Vec::new();
            let mut by_material: HashMap<usize, usize> = HashMap::new();
            if let (Some(group1), PipelineDesc::Render(pdesc)) = (group1, &g.pipelines[pi]) {
                let wants_object = pdesc.uniforms.contains(&Uniform::Object);
                for &(o, offset) in &slots.objects {
                    let obj = &compiled.scene.objects[o];
                    let next = bind1.len();
                    let index = *by_material.entry(obj.material).or_insert(next);
                    if index == next {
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
                                let v = self.materials.view(material.textures.get(slot).map(|p| p.as_path()), *srgb);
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
                        bind1.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                            label: Some(&material.name),
                            layout: group1,
                            entries: &entries,
                        }));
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
                        let t = &g.textures[compiled.graph.textures[texture]];
                        let (w, h) = texture_size(&t.size, self.size);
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
                PassDesc::Compute(_) => (Vec::new(), None, false),
            };
            let dynamic = compiled.graph.desc.pipelines[pi].uniforms().contains(&Uniform::Object);
            passes.push(GpuPass { bind0, bind1, draws, dispatch, target, colors, depth, dynamic, full_screen });
        }
        self.passes = passes;
        Ok(())
    }

    /// The size of a pass's attachments (the output's for compute passes).
    fn pass_target(&self, p: usize) -> (u32, u32) {
        let g = &self.compiled.graph;
        let first = match &g.desc.passes[p] {
            PassDesc::Render(r) => r.color.first().map(|c| &c.texture).or(r.depth.as_ref().map(|d| &d.texture)),
            PassDesc::Compute(_) => None,
        };
        match first {
            Some(name) => texture_size(&g.desc.textures[g.textures[name]].size, self.size),
            None => self.size,
        }
    }

    /// Follows a new output size: recreates the size-dependent textures and bind groups.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) -> Result<(), GpuError> {
        if size == self.size {
            return Ok(());
        }
        check_size(device, size)?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        self.size = size;
        let result = self.build_sized(device, None);
        let error = pollster::block_on(scope.pop());
        result?;
        match error {
            Some(e) => Err(GpuError::Wgpu {
                what: "resizing the graph's textures".into(),
                message: super::error::describe(&e),
            }),
            None => Ok(()),
        }
    }

    /// Turns on per-pass GPU timing; `false` where the device has no timestamp queries.
    pub fn enable_gpu_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        self.timer = super::timing::GpuTimer::new(device, queue, self.compiled.plan.order.len());
        self.timer.is_some()
    }

    /// The last frame's per-pass times, in schedule order. With GPU timing on, this waits for
    /// the frame to finish on the GPU; call it after submitting the frame.
    pub fn timings(&self, device: &wgpu::Device) -> Vec<PassTiming> {
        let gpu = self.timer.as_ref().and_then(|t| t.read(device));
        self.compiled
            .plan
            .order
            .iter()
            .enumerate()
            .map(|(k, &p)| PassTiming {
                name: self.compiled.graph.desc.passes[p].name().to_owned(),
                gpu_ms: gpu.as_ref().and_then(|g| g.get(k).copied()),
                cpu_us: self.cpu_us[k],
            })
            .collect()
    }

    /// The compiled graph this renders.
    pub fn compiled(&self) -> &Compiled {
        &self.compiled
    }

    /// The output size.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Whether shaders were built with hardware clip distances (else the discard fallback).
    pub fn uses_clip_distances(&self) -> bool {
        self.clip_distances
    }

    /// A graph texture by name, if it is allocated and holds its own contents at the end of
    /// a frame (not when it shares memory with another texture; see [`RenderOptions::reuse`]).
    pub fn texture(&self, name: &str) -> Option<&wgpu::Texture> {
        let t = *self.compiled.graph.textures.get(name)?;
        if self.shared.get(t).copied().unwrap_or(false) || self.transient.get(t).copied().unwrap_or(false) {
            return None;
        }
        self.textures[t].as_ref().or(self.images[t].as_ref()).map(|x| &x.texture)
    }

    /// A persistent texture of this renderer matching a description, for a successor to keep.
    fn persistent_texture(
        &self,
        desc: &crate::desc::TextureDesc,
        size: (u32, u32),
        usage: wgpu::TextureUsages,
    ) -> Option<wgpu::Texture> {
        let g = &self.compiled.graph.desc;
        let t = *self.compiled.graph.textures.get(&desc.name)?;
        let old = &g.textures[t];
        let texture = self.textures[t].as_ref()?.texture.clone();
        let same = old.kind == TextureKind::Persistent
            && old.format == desc.format
            && old.samples == desc.samples
            && (texture.width(), texture.height()) == size
            && texture.usage() == usage;
        same.then_some(texture)
    }

    /// Builds a renderer for a new compiled graph at the same size and options, reusing this
    /// one's pipelines whose shader and state did not change, and its persistent textures.
    /// This renderer is left untouched: on error the caller keeps using it.
    pub fn rebuild(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: Compiled,
    ) -> Result<Renderer, GpuError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = Self::build(device, queue, compiled, self.size, self.clip_distances, self.options, Some(self));
        let error = pollster::block_on(scope.pop());
        match (result, error) {
            (Ok(r), None) => Ok(r),
            (Err(e), _) => Err(e),
            (Ok(_), Some(e)) => {
                Err(GpuError::Wgpu { what: "rebuilding the graph".into(), message: super::error::describe(&e) })
            }
        }
    }

    /// How many pipelines building this renderer compiled; the others were reused.
    pub fn pipelines_built(&self) -> usize {
        self.pipelines_built
    }

    /// The memory plan in use.
    pub fn memory_plan(&self) -> crate::plan::MemoryPlan {
        self.compiled.memory_plan(self.size, self.options.reuse)
    }
}

/// A hash of everything a pipeline is built from: its description, the pass's overrides and
/// the full shader text handed to the device.
fn pipeline_key(desc: &PipelineDesc, overrides: StateOverrides, source: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{desc:?}").hash(&mut h);
    overrides.hash(&mut h);
    source.hash(&mut h);
    h.finish()
}

fn check_size(device: &wgpu::Device, size: (u32, u32)) -> Result<(), GpuError> {
    let limit = device.limits().max_texture_dimension_2d;
    if size.0 == 0 || size.1 == 0 || size.0 > limit || size.1 > limit {
        return Err(GpuError::BadSize(size.0, size.1, limit));
    }
    Ok(())
}

/// The size of a pass's parameter block, from its shader's declaration.
fn params_size(c: &Compiled, pass: usize) -> Option<u64> {
    let desc = &c.graph.desc.passes[pass];
    let binding = desc.inputs().iter().find_map(|i| match i {
        Input::Params { binding } => Some(*binding),
        _ => None,
    })?;
    let shader = &c.shaders[&c.graph.shader_paths[c.graph.pipelines[desc.pipeline()]]];
    match &shader.bindings.get(&(0, binding))?.kind {
        BindingKind::Uniform { size, .. } => Some(u64::from(*size)),
        _ => None,
    }
}

/// Writes a pass's named parameters at their members' offsets.
fn write_params(c: &Compiled, pass: usize, out: &mut [u8]) {
    use crate::desc::ParamValue;
    let desc = &c.graph.desc.passes[pass];
    let Some(binding) = desc.inputs().iter().find_map(|i| match i {
        Input::Params { binding } => Some(*binding),
        _ => None,
    }) else {
        return;
    };
    let shader = &c.shaders[&c.graph.shader_paths[c.graph.pipelines[desc.pipeline()]]];
    let Some(BindingKind::Uniform { members, .. }) = shader.bindings.get(&(0, binding)).map(|b| &b.kind) else {
        return;
    };
    for m in members {
        let (Some(value), Some((kind, _))) = (desc.params().get(&m.name), m.shape) else { continue };
        let words: Vec<[u8; 4]> = match (value, kind) {
            (ParamValue::Bool(b), _) => vec![u32::from(*b).to_le_bytes()],
            (ParamValue::Number(n), naga::ScalarKind::Uint) => vec![(*n as u32).to_le_bytes()],
            (ParamValue::Number(n), naga::ScalarKind::Sint) => vec![(*n as i32).to_le_bytes()],
            (ParamValue::Number(n), _) => vec![(*n as f32).to_le_bytes()],
            (ParamValue::Vector(v), _) => v.iter().map(|x| (*x as f32).to_le_bytes()).collect(),
        };
        for (i, w) in words.iter().enumerate() {
            let at = m.offset as usize + i * 4;
            if let Some(dst) = out.get_mut(at..at + 4) {
                dst.copy_from_slice(w);
            }
        }
    }
}
