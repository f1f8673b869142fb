//! Recording a frame: uniforms written into the arena and uploaded once, then every scheduled
//! pass recorded into the caller's encoder. Nothing is created here.

use super::frame::Frame;
use super::renderer::{GpuPass, PassPipeline, Renderer};
use super::resources::{GpuMesh, GpuTexture};
use super::timing::GpuTimer;
use crate::desc::TextureKind;
use crate::layouts::{FrameUniforms, ObjectUniforms};
use crate::scene::Scene;

/// The most colour attachments a pass can have: WebGPU's limit, which validation enforces
/// (`check_targets`), so no pass is cut short here.
const MAX_COLORS: usize = 8;

impl Renderer {
    /// Records one frame into `encoder`. The output goes to `target` if given (an application's
    /// own view, of the output's format and size), else to the graph's output texture.
    pub fn render(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame,
        target: Option<&wgpu::TextureView>,
    ) {
        let frame_start = web_time::Instant::now();
        if let Err(e) = self.sync_world(queue) {
            self.world_error = Some(e.to_string());
        }
        let prev_time = self.clock.previous.as_ref().map_or(frame.time, |p| p.time);
        self.write_uniforms(queue, frame, prev_time);
        let scene = self.world.scene();
        self.scene_buffers.update(queue, scene, frame.time, prev_time);
        // Deforming meshes are posed before any pass draws them.
        self.deform.update(queue, scene, frame.time);
        self.deform.record(encoder);

        if self.clock.since_reset == 0 {
            self.clear_previous_copies(encoder);
            self.buffers.reset_history(encoder);
        }
        let mut started = self.record_passes(encoder, target);
        if let Some(t) = &self.timer {
            t.resolve(encoder);
            started = web_time::Instant::now();
        }
        self.frame_cpu_us = (started - frame_start).as_secs_f64() * 1e6;
        // This frame's copies become the next frame's previous ones.
        self.clock.advance(frame);
        if !self.passes_odd.is_empty() {
            self.parity ^= 1;
        }
    }

    /// Writes each pass's frame uniforms and its moving objects' blocks into the arena (sorting
    /// its blended draws on the way), then uploads the arena once.
    fn write_uniforms(&mut self, queue: &wgpu::Queue, frame: &Frame, prev_time: f32) {
        let scene = self.world.scene();
        let shadows = super::shadow::ShadowTable::build(
            &self.transforms,
            self.passes.iter().map(|p| p.target),
            scene,
            frame,
            self.size,
        );
        let mut objects = 0;
        for (k, slots) in self.slots.iter().enumerate() {
            let tr = &self.transforms[k];
            let gp = &self.passes[k];
            let view_size = gp.viewport.map_or(gp.target, |v| (v[2], v[3]));
            let f = tr.frame_uniforms(scene, frame, gp.target, view_size, &self.clock, &shadows);
            let at = slots.frame as usize;
            self.arena_cpu[at..at + std::mem::size_of::<FrameUniforms>()].copy_from_slice(bytemuck::bytes_of(&f));
            sort_blended(&mut self.passes[k], scene, frame.time, &f, tr.world);
            // Only moving objects: the others' blocks were written when the renderer was built.
            objects += slots.moving.len();
            for &(o, offset) in &slots.moving {
                let u = tr.object_uniforms(scene, o, frame.time, prev_time);
                let at = offset as usize;
                self.arena_cpu[at..at + std::mem::size_of::<ObjectUniforms>()].copy_from_slice(bytemuck::bytes_of(&u));
            }
        }
        queue.write_buffer(&self.arena, 0, &self.arena_cpu[..self.per_frame]);
        self.uploads = super::renderer::Uploads { objects, bytes: self.per_frame, arena_bytes: self.arena_cpu.len() };
    }

    /// Records every scheduled pass of this parity, skipping those that are up to date, and
    /// times each on the CPU; returns when the last one ended.
    fn record_passes(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: Option<&wgpu::TextureView>,
    ) -> web_time::Instant {
        let output = self.compiled.graph.output;
        let table = ViewTable {
            textures: &self.textures,
            images: &self.images,
            white: &self.materials.white.view,
            subs: &self.sub_views,
            history: &self.history,
            parity: self.parity,
        };
        let view = |v: usize| -> &wgpu::TextureView {
            match (v == output, target) {
                (true, Some(target)) => target,
                _ => table.get(v),
            }
        };
        let rec = Recorder { view: &view, timer: self.timer.as_ref(), meshes: &self.meshes };
        let passes = if self.parity == 1 && !self.passes_odd.is_empty() { &self.passes_odd } else { &self.passes };
        // One clock reading per pass boundary: a pass's end is the next one's start.
        let mut started = web_time::Instant::now();
        for (k, gp) in passes.iter().enumerate() {
            self.buffers.init_before(encoder, k);
            if self.on_change.skips(k) {
                // Up to date: its persistent outputs hold what it made. Its timestamps are
                // still written, so every query the frame resolves was written.
                rec.stamp(encoder, k, 0);
                rec.stamp(encoder, k, 1);
            } else {
                self.on_change.ran(k);
                match &self.pipelines[k] {
                    PassPipeline::Render { pipeline, mirrored, .. } => {
                        rec.render(encoder, k, gp, pipeline, mirrored.as_ref())
                    }
                    PassPipeline::Compute { pipeline, .. } => rec.compute(encoder, k, gp, pipeline),
                    PassPipeline::Builtin => rec.builtin(encoder, k, gp),
                }
            }
            let ended = web_time::Instant::now();
            self.cpu_us[k] = (ended - started).as_secs_f64() * 1e6;
            started = ended;
        }
        started
    }

    /// Where there is no previous frame, the copies that passes read as last frame's hold
    /// their texture's declared clear value.
    fn clear_previous_copies(&self, encoder: &mut wgpu::CommandEncoder) {
        for (t, copies) in self.history.iter().enumerate() {
            let Some(copies) = copies else { continue };
            let TextureKind::History { clear: (r, g, b, a) } = self.compiled.graph.desc.textures[t].kind else {
                continue;
            };
            let view = &copies[1 - self.parity].view;
            let depth = self.compiled.graph.desc.textures[t].format.is_depth();
            let color = [Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                    store: wgpu::StoreOp::Store,
                },
            })];
            encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("history clear"),
                color_attachments: if depth { &[] } else { &color },
                depth_stencil_attachment: depth.then_some(wgpu::RenderPassDepthStencilAttachment {
                    view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(r as f32),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
        }
    }

    /// Records scheduled pass `k`'s attachments with their own load and store operations and
    /// resolves, on the frame's textures, drawing nothing or, with `fill`, one full-screen
    /// triangle: the floors a benchmark compares the pass with. `false` for compute passes.
    pub(crate) fn record_bare(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        k: usize,
        fill: Option<&wgpu::RenderPipeline>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> bool {
        if !matches!(self.pipelines[k], PassPipeline::Render { .. }) {
            return false;
        }
        let view = |t: usize| self.view_of(t);
        let mut rp = begin_attachments(encoder, &self.passes[k], &view, timestamps);
        if let Some(fill) = fill {
            rp.set_pipeline(fill);
            rp.draw(0..3, 0..1);
        }
        true
    }

    /// The formats of scheduled pass `k`'s colour and depth attachments and its sample count;
    /// `None` for compute passes.
    pub(crate) fn attachment_formats(
        &self,
        k: usize,
    ) -> Option<(Vec<wgpu::TextureFormat>, Option<wgpu::TextureFormat>, u32)> {
        if !matches!(self.pipelines[k], PassPipeline::Render { .. }) {
            return None;
        }
        let gp = &self.passes[k];
        let tex = |v: usize| &self.compiled.graph.desc.textures[self.texture_of_view(v)];
        let colors = gp.colors.iter().map(|c| tex(c.0).format.to_wgpu()).collect();
        let depth = gp.depth.map(|d| tex(d.0).format.to_wgpu());
        let samples = gp.colors.first().map(|c| c.0).or(gp.depth.map(|d| d.0)).map_or(1, |t| tex(t).samples);
        Some((colors, depth, samples))
    }

    /// View `v` (see [`Renderer::view_index`]), at the current parity.
    pub(super) fn view_of(&self, v: usize) -> &wgpu::TextureView {
        self.view_table().get(v)
    }

    /// The view index of history texture `t`'s previous copy.
    pub(super) fn previous_view(&self, t: usize) -> usize {
        self.textures.len() + self.sub_views.len() + t
    }

    /// The logical texture view `v` shows.
    pub(super) fn texture_of_view(&self, v: usize) -> usize {
        let n = self.textures.len();
        match v.checked_sub(n) {
            None => v,
            Some(s) if s < self.sub_views.len() => self.sub_views[s].0,
            Some(s) => s - self.sub_views.len(),
        }
    }

    fn view_table(&self) -> ViewTable<'_> {
        ViewTable {
            textures: &self.textures,
            images: &self.images,
            white: &self.materials.white.view,
            subs: &self.sub_views,
            history: &self.history,
            parity: self.parity,
        }
    }

    /// Microseconds the last [`Renderer::render`] took on the CPU, uniforms and upload
    /// included.
    pub fn frame_cpu_us(&self) -> f64 {
        self.frame_cpu_us
    }
}

/// Begins a render pass on a pass's attachments, with its own load and store operations and
/// resolve targets: the frame and its floors record the same attachments by construction.
fn begin_attachments<'e, 'v>(
    encoder: &'e mut wgpu::CommandEncoder,
    gp: &GpuPass,
    view: &dyn Fn(usize) -> &'v wgpu::TextureView,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    let mut colors: [Option<wgpu::RenderPassColorAttachment>; MAX_COLORS] = Default::default();
    for (slot, &(t, resolve, load, store)) in colors.iter_mut().zip(&gp.colors) {
        *slot = Some(wgpu::RenderPassColorAttachment {
            view: view(t),
            depth_slice: None,
            resolve_target: resolve.map(view),
            ops: wgpu::Operations { load, store },
        });
    }
    let depth = gp.depth.map(|(t, load, store)| wgpu::RenderPassDepthStencilAttachment {
        view: view(t),
        depth_ops: Some(wgpu::Operations { load, store }),
        stencil_ops: None,
    });
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: None,
        color_attachments: &colors[..gp.colors.len().min(MAX_COLORS)],
        depth_stencil_attachment: depth,
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Sorts a pass's blended draws farthest first, seen from this frame's camera (`f`, the pass
/// transformed by `world`): moving ones at their place now. Sorted in place: an unstable
/// sort allocates nothing.
fn sort_blended(gp: &mut GpuPass, scene: &Scene, time: f32, f: &FrameUniforms, world: glam::Mat4) {
    if gp.blend_from + 1 >= gp.draws.len() {
        return;
    }
    for d in &mut gp.draws[gp.blend_from..] {
        if let Some((o, c)) = d.moving {
            d.centre = scene.world_at(o, time).transform_point3(c);
        }
    }
    let view = glam::Mat4::from_cols_array_2d(&f.view) * world;
    let depth = |c: glam::Vec3| view.transform_point3(c).z;
    gp.draws[gp.blend_from..].sort_unstable_by(|a, b| depth(a.centre).total_cmp(&depth(b.centre)));
}

/// What recording a scheduled pass reads besides the pass itself: the frame's views, the
/// timer and the meshes.
struct Recorder<'a, 'v> {
    view: &'a dyn Fn(usize) -> &'v wgpu::TextureView,
    timer: Option<&'a GpuTimer>,
    meshes: &'a [GpuMesh],
}

impl Recorder<'_, '_> {
    /// Writes timestamp `i` of pass `k` through an empty compute pass, where the frame is
    /// timed: for passes that have no pass of their own to time, or are skipped.
    fn stamp(&self, encoder: &mut wgpu::CommandEncoder, k: usize, i: u32) {
        if let Some(t) = self.timer {
            drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: None,
                timestamp_writes: Some(t.stamp(k, i)),
            }));
        }
    }

    /// A render pass: its viewport and scissor, a full-screen triangle or each shown draw,
    /// then its batched draws.
    fn render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        k: usize,
        gp: &GpuPass,
        pipeline: &wgpu::RenderPipeline,
        mirrored: Option<&wgpu::RenderPipeline>,
    ) {
        let mut rp = begin_attachments(encoder, gp, self.view, self.timer.map(|t| t.render_writes(k)));
        rp.set_pipeline(pipeline);
        let mut pipelines = super::indirect::Pipelines { own: pipeline, mirrored, set_mirrored: false };
        if let Some([x, y, w, h]) = gp.viewport {
            rp.set_viewport(x as f32, y as f32, w as f32, h as f32, 0.0, 1.0);
        }
        if let Some([x, y, w, h]) = gp.scissor {
            rp.set_scissor_rect(x, y, w, h);
        }
        rp.set_bind_group(0, gp.bind0.as_ref(), &[]);
        if gp.full_screen {
            if let Some(b) = gp.bind1.first() {
                rp.set_bind_group(1, b, &[]);
            }
            rp.draw(0..3, 0..1);
        }
        for d in gp.draws.iter().filter(|d| d.shown) {
            pipelines.select(&mut rp, d.mirrored);
            let offsets = [d.offset];
            rp.set_bind_group(1, &gp.bind1[d.bind1], if gp.dynamic { &offsets[..] } else { &[] });
            let mesh = &self.meshes[d.mesh];
            for (slot, &stream) in gp.streams.iter().enumerate() {
                rp.set_vertex_buffer(slot as u32, mesh.stream(stream).slice(..));
            }
            rp.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            rp.draw_indexed(0..mesh.count, 0, 0..1);
        }
        super::indirect::record_batches(
            &mut rp,
            &mut pipelines,
            &gp.batched,
            &gp.bind1,
            gp.dynamic,
            &gp.streams,
            self.meshes,
        );
    }

    /// A compute pass: its fixed or indirect dispatch.
    fn compute(&self, encoder: &mut wgpu::CommandEncoder, k: usize, gp: &GpuPass, pipeline: &wgpu::ComputePipeline) {
        let mut cp = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: None,
            timestamp_writes: self.timer.map(|t| t.compute_writes(k)),
        });
        cp.set_pipeline(pipeline);
        cp.set_bind_group(0, gp.bind0.as_ref(), &[]);
        match &gp.batched.dispatch {
            Some((args, offset)) => cp.dispatch_workgroups_indirect(args, *offset),
            None => cp.dispatch_workgroups(gp.dispatch[0], gp.dispatch[1], gp.dispatch[2]),
        }
    }

    /// A built-in pass (a copy, mip generation): copies have no pass of their own to time, so
    /// empty compute passes before and after carry the timestamps.
    fn builtin(&self, encoder: &mut wgpu::CommandEncoder, k: usize, gp: &GpuPass) {
        self.stamp(encoder, k, 0);
        if let Some(op) = &gp.copy {
            super::copy::record_copy(encoder, op);
        }
        if let Some(steps) = &gp.mips {
            steps.record(encoder);
        }
        self.stamp(encoder, k, 1);
    }
}

/// Every view a pass may name, by index: logical textures' own (a history texture's copy of
/// this parity), then sub-resource views, then history textures' previous copies.
struct ViewTable<'a> {
    textures: &'a [Option<GpuTexture>],
    images: &'a [Option<GpuTexture>],
    white: &'a wgpu::TextureView,
    subs: &'a [(usize, wgpu::TextureView)],
    history: &'a [Option<[GpuTexture; 2]>],
    parity: usize,
}

impl<'a> ViewTable<'a> {
    fn get(&self, v: usize) -> &'a wgpu::TextureView {
        let n = self.textures.len();
        if let Some(s) = v.checked_sub(n) {
            return match self.subs.get(s) {
                Some(sub) => &sub.1,
                None => self
                    .history
                    .get(s - self.subs.len())
                    .and_then(Option::as_ref)
                    .map_or(self.white, |c| &c[1 - self.parity].view),
            };
        }
        if let Some(copies) = &self.history[v] {
            return &copies[self.parity].view;
        }
        view_in(self.textures, self.images, self.white, v)
    }
}

/// Logical texture `t`'s own view, an image's, or white where neither exists.
fn view_in<'a>(
    textures: &'a [Option<GpuTexture>],
    images: &'a [Option<GpuTexture>],
    white: &'a wgpu::TextureView,
    t: usize,
) -> &'a wgpu::TextureView {
    match (&textures[t], &images[t]) {
        (Some(x), _) | (None, Some(x)) => &x.view,
        (None, None) => white,
    }
}
