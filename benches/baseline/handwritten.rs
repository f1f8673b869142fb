//! The showcase's water frame (`graphs/water.ron` drawing `assets/scenes/pool.ron`) written by
//! hand against wgpu, glam and naga, with no graph and nothing from tidegraph: its own scene
//! constants, meshes, uniform blocks and maths, and its own copies of the shaders, each with
//! its one copy of the prelude after it. `tidegraph bench --against-baseline` measures the
//! graph against it, and a test checks that the two draw the same pixels, so that identical
//! pictures mean two separate implementations agree.
//!
//! It lives outside `src/` because it knows about water; the CLI and a test include it.

mod layout;
mod mesh;
mod resources;
mod scene;
mod timer;
mod uniforms;
#[allow(dead_code)] // read by the CLI's check, not by the test
pub mod written_for;

use glam::{Mat4, Vec4};

use resources::{GpuMesh, Images, Target};
use scene::{Object, Png};
use uniforms::{FrameBlock, ObjectBlock};

const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// One object drawn by a lit pass.
struct Draw {
    object: &'static Object,
    /// Object to world, before the pass's transform.
    world: Mat4,
    mesh: GpuMesh,
    /// Its material's maps and sampler, and the object block (at a dynamic offset).
    group: wgpu::BindGroup,
}

/// `main`, `reflection` or `refraction`.
struct LitPass {
    color: wgpu::TextureView,
    depth: wgpu::TextureView,
    clear: wgpu::Color,
    pipeline: wgpu::RenderPipeline,
    frame_group: wgpu::BindGroup,
    /// The mirror, for the reflection's world matrices and lights.
    mirror: Option<Mat4>,
    clip: Vec4,
    size: (u32, u32),
    draws: Vec<Draw>,
}

/// The water plane, drawn over the main pass's picture.
struct WaterPass {
    pipeline: wgpu::RenderPipeline,
    frame_group: wgpu::BindGroup,
    object_group: wgpu::BindGroup,
    mesh: GpuMesh,
    world: Mat4,
}

/// The water frame, by hand.
pub struct HandWritten {
    frame: Target,
    depth: Target,
    /// Kept alive for the bind groups and passes that use their views.
    _intermediates: [Target; 4],
    /// In the graph's order: main, reflection, refraction.
    lit: [LitPass; 3],
    water: WaterPass,
    /// The frame blocks of the four passes, then the water parameters.
    frames: wgpu::Buffer,
    /// Every draw's object block, in recording order.
    objects: wgpu::Buffer,
    frame_stride: usize,
    object_stride: usize,
    /// This frame's blocks, rebuilt every frame.
    frame_bytes: Vec<u8>,
    object_bytes: Vec<u8>,
    timer: Option<timer::Timer>,
    /// Microseconds to compute the uniforms, upload them and record the last frame.
    pub cpu_us: f64,
}

impl HandWritten {
    /// Builds everything at `size`. `clip_distances`: clip with hardware clip distances (the
    /// device must have them), as the graph does where it can; otherwise discard.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        clip_distances: bool,
    ) -> Result<HandWritten, String> {
        layout::check_shaders(clip_distances)?;
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
        let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let built = Self::build(device, queue, size, clip_distances);
        // Scopes pop innermost first.
        let caught = [memory.pop(), internal.pop(), validation.pop()].map(pollster::block_on);
        match caught.into_iter().flatten().next() {
            Some(e) => Err(format!("building the hand-written baseline: {}", describe(&e))),
            None => built,
        }
    }

    fn build(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        clip_distances: bool,
    ) -> Result<HandWritten, String> {
        let layouts = layout::Layouts::new(device);
        let pipelines = layout::Pipelines::new(device, &layouts, clip_distances);
        let half = (size.0.div_ceil(2), size.1.div_ceil(2));
        let frame = resources::target(device, size, COLOR, false);
        let depth = resources::target(device, size, DEPTH, false);
        let refraction = resources::target(device, size, COLOR, true);
        let refraction_depth = resources::target(device, size, DEPTH, true);
        let reflection = resources::target(device, half, COLOR, true);
        let reflection_depth = resources::target(device, half, DEPTH, false);
        let tiling = resources::sampler(device, wgpu::AddressMode::Repeat);
        let mut images = Images::default();

        // The four passes' frame blocks, then the parameters, in one buffer; every draw's
        // object block in another, at dynamic offsets.
        let align = device.limits().min_uniform_buffer_offset_alignment.max(16) as usize;
        let frame_stride = std::mem::size_of::<FrameBlock>().next_multiple_of(align);
        let object_stride = std::mem::size_of::<ObjectBlock>().next_multiple_of(align);
        let params_at = 4 * frame_stride;
        let frames = uniform_buffer(device, params_at + std::mem::size_of::<scene::WaterParams>());
        queue.write_buffer(&frames, params_at as u64, bytemuck::bytes_of(&scene::WATER_PARAMS));
        let drawn = solids(device)?;
        let draw_count =
            1 + drawn.iter().filter(|s| s.above).count() + drawn.iter().filter(|s| s.below).count() + drawn.len();
        let objects = uniform_buffer(device, draw_count * object_stride);

        let frame_group = |k: usize| layouts.lit_frame_group(device, &frames, k * frame_stride);
        let mut draws = |keep: &dyn Fn(&Solid) -> bool| -> Result<Vec<Draw>, String> {
            let mut out = Vec::new();
            for s in drawn.iter().filter(|s| keep(s)) {
                let Some((diffuse, specular)) = s.object.material.maps else {
                    return Err("a solid object without maps".into());
                };
                let diffuse = images.view(device, queue, diffuse, COLOR)?;
                let specular = images.view(device, queue, specular, wgpu::TextureFormat::Rgba8Unorm)?;
                let group = layouts.material_group(device, &objects, &diffuse, &specular, &tiling);
                out.push(Draw { object: s.object, world: s.world, mesh: s.mesh.clone(), group });
            }
            Ok(out)
        };
        let mirror = uniforms::mirror();
        let lit = [
            LitPass {
                color: frame.view.clone(),
                depth: depth.view.clone(),
                clear: scene::SKY,
                pipeline: pipelines.lit_back.clone(),
                frame_group: frame_group(0),
                mirror: None,
                clip: uniforms::KEEP_ALL,
                size,
                draws: draws(&|_| true)?,
            },
            LitPass {
                color: reflection.view.clone(),
                depth: reflection_depth.view.clone(),
                clear: scene::SKY,
                // Mirrored matrices turn the winding inside out.
                pipeline: pipelines.lit_front.clone(),
                frame_group: frame_group(1),
                mirror: Some(mirror),
                // After mirroring, what was below the water lies above it.
                clip: uniforms::keep_below(0.0),
                size: half,
                draws: draws(&|s| s.above)?,
            },
            LitPass {
                color: refraction.view.clone(),
                depth: refraction_depth.view.clone(),
                clear: scene::MURK,
                pipeline: pipelines.lit_back.clone(),
                frame_group: frame_group(2),
                mirror: None,
                clip: uniforms::keep_below(scene::REFRACTION_CLIP_BIAS),
                size,
                draws: draws(&|s| s.below)?,
            },
        ];
        let normal_map = images.view(device, queue, Png::WaterNormal, wgpu::TextureFormat::Rgba8Unorm)?;
        let inputs = layout::WaterInputs {
            frames: &frames,
            frame_at: 3 * frame_stride,
            params_at,
            reflection: &reflection.view,
            refraction: &refraction.view,
            refraction_depth: &refraction_depth.view,
            normal_map: &normal_map,
            screen: &resources::sampler(device, wgpu::AddressMode::ClampToEdge),
            tiling: &tiling,
        };
        let water = WaterPass {
            pipeline: pipelines.water,
            frame_group: layouts.water_frame_group(device, &inputs),
            object_group: layouts.water_object_group(device, &objects),
            mesh: resources::upload_mesh(device, &mesh::generate(scene::WATER_OBJECT.shape)),
            world: uniforms::world(&scene::WATER_OBJECT),
        };
        Ok(HandWritten {
            frame,
            depth,
            _intermediates: [refraction, refraction_depth, reflection, reflection_depth],
            lit,
            water,
            frames,
            objects,
            frame_stride,
            object_stride,
            frame_bytes: Vec::new(),
            object_bytes: Vec::new(),
            timer: None,
            cpu_us: 0.0,
        })
    }

    /// Turns on per-pass GPU timing where the device has timestamp queries.
    #[allow(dead_code)] // used by the CLI's bench, not by the test
    pub fn enable_gpu_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        self.timer = timer::Timer::new(device, queue, 4);
        self.timer.is_some()
    }

    /// The last frame's GPU milliseconds, summed over its passes (waits for it).
    #[allow(dead_code)] // used by the CLI's bench, not by the test
    pub fn gpu_ms(&self, device: &wgpu::Device) -> Option<f64> {
        self.timer.as_ref()?.total_ms(device)
    }

    /// The picture: its `Rgba8UnormSrgb` texels, rows packed (waits for the frame).
    #[allow(dead_code)] // read by the test that compares the two pictures
    pub fn pixels(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Vec<u8>, String> {
        resources::read_rgba8(device, queue, &self.frame.texture)
    }

    /// Records one frame at `time` seconds. Every frame computes and uploads every uniform
    /// block, as the graph does, so that the CPU times compare the same work.
    pub fn render(&mut self, queue: &wgpu::Queue, encoder: &mut wgpu::CommandEncoder, time: f32) {
        let start = std::time::Instant::now();
        self.frame_bytes.clear();
        self.object_bytes.clear();
        for pass in &self.lit {
            let frame = uniforms::frame_block(time, pass.mirror, pass.clip, pass.size);
            push(&mut self.frame_bytes, &frame, self.frame_stride);
            for d in &pass.draws {
                let world = pass.mirror.map_or(d.world, |m| m * d.world);
                push(&mut self.object_bytes, &uniforms::object_block(world, d.object), self.object_stride);
            }
        }
        let frame = uniforms::frame_block(
            time,
            None,
            uniforms::KEEP_ALL,
            (self.frame.texture.width(), self.frame.texture.height()),
        );
        push(&mut self.frame_bytes, &frame, self.frame_stride);
        let water_at = self.object_bytes.len() as u32;
        push(
            &mut self.object_bytes,
            &uniforms::object_block(self.water.world, &scene::WATER_OBJECT),
            self.object_stride,
        );
        queue.write_buffer(&self.frames, 0, &self.frame_bytes);
        queue.write_buffer(&self.objects, 0, &self.object_bytes);

        let mut object_at = 0;
        for (k, pass) in self.lit.iter().enumerate() {
            let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(attachment(&pass.color, wgpu::LoadOp::Clear(pass.clear)))],
                depth_stencil_attachment: Some(depth_attachment(&pass.depth, wgpu::LoadOp::Clear(1.0))),
                timestamp_writes: self.timer.as_ref().map(|t| t.pass(k as u32)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            rp.set_pipeline(&pass.pipeline);
            rp.set_bind_group(0, &pass.frame_group, &[]);
            for d in &pass.draws {
                rp.set_bind_group(1, &d.group, &[object_at]);
                draw(&mut rp, &d.mesh);
                object_at += self.object_stride as u32;
            }
        }
        {
            let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(attachment(&self.frame.view, wgpu::LoadOp::Load))],
                depth_stencil_attachment: Some(depth_attachment(&self.depth.view, wgpu::LoadOp::Load)),
                timestamp_writes: self.timer.as_ref().map(|t| t.pass(3)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            rp.set_pipeline(&self.water.pipeline);
            rp.set_bind_group(0, &self.water.frame_group, &[]);
            rp.set_bind_group(1, &self.water.object_group, &[water_at]);
            draw(&mut rp, &self.water.mesh);
        }
        if let Some(t) = &self.timer {
            t.resolve(encoder);
        }
        self.cpu_us = start.elapsed().as_secs_f64() * 1e6;
    }
}

/// A wgpu error with its description, not only its kind.
fn describe(e: &wgpu::Error) -> String {
    match e {
        wgpu::Error::Validation { description, .. } | wgpu::Error::Internal { description, .. } => description.clone(),
        other => other.to_string(),
    }
}

/// A solid object, its mesh on the device, and which sides of the water it reaches.
struct Solid {
    object: &'static Object,
    world: Mat4,
    mesh: GpuMesh,
    above: bool,
    below: bool,
}

/// The solid objects, each shape generated and uploaded once.
fn solids(device: &wgpu::Device) -> Result<Vec<Solid>, String> {
    let mut shapes: Vec<(scene::Shape, mesh::Mesh, GpuMesh)> = Vec::new();
    let mut out = Vec::new();
    for object in &scene::SOLIDS {
        if !shapes.iter().any(|(s, _, _)| *s == object.shape) {
            let m = mesh::generate(object.shape);
            let gpu = resources::upload_mesh(device, &m);
            shapes.push((object.shape, m, gpu));
        }
        let Some((_, m, gpu)) = shapes.iter().find(|(s, _, _)| *s == object.shape) else {
            return Err("a shape that was not generated".into());
        };
        out.push(Solid {
            object,
            world: uniforms::world(object),
            mesh: gpu.clone(),
            above: uniforms::reaches(object, &m.vertices, true),
            below: uniforms::reaches(object, &m.vertices, false),
        });
    }
    Ok(out)
}

fn uniform_buffer(device: &wgpu::Device, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Appends a block, padded to `stride`.
fn push<T: bytemuck::Pod>(bytes: &mut Vec<u8>, block: &T, stride: usize) {
    let end = bytes.len() + stride;
    bytes.extend_from_slice(bytemuck::bytes_of(block));
    bytes.resize(end, 0);
}

fn attachment(view: &wgpu::TextureView, load: wgpu::LoadOp<wgpu::Color>) -> wgpu::RenderPassColorAttachment<'_> {
    wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations { load, store: wgpu::StoreOp::Store },
    }
}

fn depth_attachment(view: &wgpu::TextureView, load: wgpu::LoadOp<f32>) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations { load, store: wgpu::StoreOp::Store }),
        stencil_ops: None,
    }
}

fn draw(rp: &mut wgpu::RenderPass<'_>, mesh: &GpuMesh) {
    rp.set_vertex_buffer(0, mesh.vertices.slice(..));
    rp.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
    rp.draw_indexed(0..mesh.count, 0, 0..1);
}
