//! A compiled graph on a device: everything created once, then frames recorded into one
//! command encoder without allocating.

use smallvec::SmallVec;

use super::arena::PassSlots;
use super::frame::PassTransforms;
use super::pipeline_cache::{build_pipelines, PipelineCache};
use super::resources::{create_sampler, decode_image, upload_image, GpuMesh, GpuTexture, MaterialImages};
use super::GpuError;
use crate::compile::Compiled;
use crate::desc::TextureKind;
use crate::shader::{CLIP_DISTANCES, DEPTH_LOAD};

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
    /// Define `DEPTH_LOAD` for shaders: the backend can read depth textures (not GL).
    pub depth_load: bool,
    /// The device can view a texture in the other sRGB-ness of its format (not GL), so such
    /// textures may share memory.
    pub srgb_views: bool,
    /// Draw consecutive indirect batches that share a material group with one
    /// `multi_draw_indexed_indirect` (wgpu loops where the driver lacks it); `false` records
    /// one `draw_indexed_indirect` per batch (the fallback, for comparing the two).
    pub multi_draw: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            hardware_clip_distances: true,
            reuse: true,
            transient_attachments: false,
            inspectable: false,
            depth_load: true,
            srgb_views: true,
            multi_draw: true,
        }
    }
}

impl RenderOptions {
    /// The defaults, with transient attachments where the adapter says they save memory.
    pub fn for_adapter(info: &wgpu::AdapterInfo) -> RenderOptions {
        RenderOptions {
            transient_attachments: info.transient_saves_memory == Some(true),
            depth_load: info.backend != wgpu::Backend::Gl,
            srgb_views: info.backend != wgpu::Backend::Gl,
            ..Default::default()
        }
    }
}

/// A graph realized on a device.
pub struct Renderer {
    pub(super) compiled: Compiled,
    /// The device it was built on: world changes create buffers between frames.
    pub(super) device: wgpu::Device,
    /// What it draws.
    pub(super) world: crate::world::World,
    /// The world (its id) and revision the GPU side was last brought up to.
    pub(super) synced: (u64, u64),
    /// Why the world's last changes could not be drawn (the last synced state is drawn).
    pub(super) world_error: Option<String>,
    /// Bytes the last sync uploaded.
    pub(super) sync_bytes: usize,
    pub(super) size: (u32, u32),
    pub(super) clip_distances: bool,
    pub(super) options: RenderOptions,
    pub(super) textures: Vec<Option<GpuTexture>>,
    /// Per logical texture: whether it shares its memory with another.
    pub(super) shared: Vec<bool>,
    /// Per logical texture: whether this build made it (rather than keeping the previous
    /// renderer's persistent texture).
    pub(super) created: Vec<bool>,
    /// Which passes run on change, and which of them are out of date.
    pub(super) on_change: super::on_change::OnChange,
    /// Per logical texture: a transient attachment, whose store op must discard.
    pub(super) transient: Vec<bool>,
    pub(super) images: Vec<Option<GpuTexture>>,
    /// Per logical texture: both copies of a history texture, indexed by parity.
    pub(super) history: Vec<Option<[GpuTexture; 2]>>,
    /// Which copy of each history texture this frame writes (the other holds last frame's).
    pub(super) parity: usize,
    /// Every pass's GPU side for parity 1, where the graph has history textures (their bind
    /// groups and attachments name the other copies); parity 0 uses `passes`.
    pub(super) passes_odd: Vec<GpuPass>,
    /// Frame counts and the previous frame, for history, motion and jitter.
    pub(super) clock: super::frame::FrameClock,
    /// Views of parts of textures (mips, layers, other dimensions): the texture and the view.
    pub(super) sub_views: Vec<(usize, wgpu::TextureView)>,
    /// The index (texture count + position in `sub_views`) of each (texture, view, depth
    /// aspect only).
    pub(super) sub_view_index: std::collections::HashMap<(usize, crate::desc::View, bool), usize>,
    pub(super) samplers: Vec<wgpu::Sampler>,
    pub(super) meshes: Vec<GpuMesh>,
    /// Poses the deforming meshes (skins, animated morph weights) before each frame.
    pub(super) deform: super::deform::Deform,
    pub(super) materials: MaterialImages,
    /// Fills mip levels: `GenerateMips` passes and images with levels.
    pub(super) mipgen: super::mipgen::MipGenerator,
    pub(super) pipelines: Vec<PassPipeline>,
    pub(super) passes: Vec<GpuPass>,
    pub(super) transforms: Vec<PassTransforms>,
    pub(super) slots: Vec<PassSlots>,
    /// Per scheduled pass, per object slot: the offset of its `TgObject` block in the arena
    /// (`u64::MAX` where the pass does not draw it).
    pub(super) blocks: Vec<Vec<u64>>,
    /// Per object slot: its world matrix as last drawn (the next frame's `prev_world`).
    pub(super) drawn: Vec<glam::Mat4>,
    /// Objects moved last frame: their blocks are written once more, `prev_world` catching up.
    pub(super) settling: Vec<usize>,
    /// The moved objects' placements, kept between syncs to reuse the allocation.
    pub(super) placed: Vec<super::frame::Placement>,
    /// The bytes of one run of moved blocks, kept between syncs likewise.
    pub(super) scratch: Vec<u8>,
    pub(super) arena: wgpu::Buffer,
    /// The arena's bytes as built. The first `per_frame` are kept current and uploaded each
    /// frame; past them, the blocks of objects the application moved are written to the GPU
    /// alone (`world_sync.rs`), so only their material fields are current here.
    pub(super) arena_cpu: Vec<u8>,
    /// How many bytes from the arena's start change from frame to frame.
    pub(super) per_frame: usize,
    /// What the last frame wrote and uploaded.
    pub(super) uploads: Uploads,
    /// The graph's buffers.
    pub(super) buffers: super::buffers::GpuBuffers,
    /// The scene as storage buffers, for the passes that bind it.
    pub(super) scene_buffers: super::scene_buffers::SceneBuffers,
    /// Pipelines by everything they are built from, kept for the next rebuild.
    pipeline_cache: PipelineCache,
    /// How many pipelines this renderer compiled (the rest came from its predecessor).
    pipelines_built: usize,
    pub(super) timer: Option<super::timing::GpuTimer>,
    /// Microseconds spent recording each scheduled pass in the last frame.
    pub(super) cpu_us: Vec<f64>,
    /// Microseconds of the whole last `render` call: uniforms, upload and recording.
    pub(super) frame_cpu_us: f64,
}

/// What a frame wrote into the uniform arena and uploaded: objects that do not move cost
/// nothing per frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Uploads {
    /// `TgObject` blocks computed and written.
    pub objects: usize,
    /// Bytes uploaded (one `write_buffer`).
    pub bytes: usize,
    /// Bytes of the whole arena; the rest was uploaded when the renderer was built.
    pub arena_bytes: usize,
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
    Render {
        pipeline: wgpu::RenderPipeline,
        group0: wgpu::BindGroupLayout,
        group1: wgpu::BindGroupLayout,
        /// The same with the other front face, for mirrored objects, where the pass draws any.
        mirrored: Option<wgpu::RenderPipeline>,
    },
    Compute {
        pipeline: wgpu::ComputePipeline,
        group0: wgpu::BindGroupLayout,
    },
    /// A pass the framework records without a pipeline of the graph's (a copy).
    Builtin,
}

/// A colour attachment: view, resolve view, load and store ops. Views are numbered as
/// [`Renderer::view_index`] does: a texture's default view has the texture's index.
pub(super) type ColorTarget = (usize, Option<usize>, wgpu::LoadOp<wgpu::Color>, wgpu::StoreOp);

/// What recording one pass needs, inline where small: a frame walks these, and when the CPU
/// comes back cold from waiting on the GPU every separate allocation is a cache miss.
pub(super) struct GpuPass {
    /// Group 0; `None` for built-in passes.
    pub(super) bind0: Option<wgpu::BindGroup>,
    /// A copy pass's copy.
    pub(super) copy: Option<super::copy::CopyOp>,
    /// A mip generation pass's levels.
    pub(super) mips: Option<super::mipgen::MipSteps>,
    pub(super) bind1: SmallVec<[wgpu::BindGroup; 4]>,
    pub(super) draws: SmallVec<[DrawItem; 8]>,
    pub(super) dispatch: [u32; 3],
    pub(super) target: (u32, u32),
    /// Colour attachments.
    pub(super) colors: SmallVec<[ColorTarget; 2]>,
    /// The depth attachment: view, load and store ops.
    pub(super) depth: Option<(usize, wgpu::LoadOp<f32>, wgpu::StoreOp)>,
    /// Whether group 1 takes a dynamic offset (the pipeline binds `Object`).
    pub(super) dynamic: bool,
    /// Draws one full-screen triangle rather than objects.
    pub(super) full_screen: bool,
    /// The mesh stream of each vertex buffer slot its pipeline reads.
    pub(super) streams: SmallVec<[super::vertex::Stream; 4]>,
    /// Where the draws of blended objects start: they come last, sorted farthest first
    /// each frame.
    pub(super) blend_from: usize,
    /// The viewport (x, y, width, height in pixels), where the pass declares one.
    pub(super) viewport: Option<[u32; 4]>,
    /// The scissor rectangle, where the pass declares one.
    pub(super) scissor: Option<[u32; 4]>,
    /// Instanced and indirect draws, indirect dispatch.
    pub(super) batched: super::indirect::Batched,
}

pub(super) struct DrawItem {
    /// The object's slot.
    pub(super) object: usize,
    pub(super) mesh: usize,
    /// The object's world matrix mirrors: drawn with the mirrored pipeline.
    pub(super) mirrored: bool,
    pub(super) bind1: usize,
    pub(super) offset: u32,
    /// The centre of the object's world bounds (at time 0; each frame's for moving objects),
    /// to sort blended objects by.
    pub(super) centre: glam::Vec3,
    /// For a moving object: its index and its mesh's centre, to find `centre` each frame.
    pub(super) moving: Option<(usize, glam::Vec3)>,
    /// Whether the pass draws it now: an object on the other side of the plane a selection
    /// `touches` keeps its draw, hidden, until it moves across.
    pub(super) shown: bool,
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
        compiled.check_size(size).map_err(|diagnostics| GpuError::InvalidAtSize { size, diagnostics })?;
        let clip_distances =
            device.features().contains(wgpu::Features::CLIP_DISTANCES) && options.hardware_clip_distances;
        super::error::scoped(device, "creating the graph's pipelines and resources", || {
            Self::build(device, queue, compiled, size, clip_distances, options, None)
        })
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
        let mut defines: Vec<&str> = Vec::new();
        if clip_distances {
            defines.push(CLIP_DISTANCES);
        }
        if options.depth_load {
            defines.push(DEPTH_LOAD);
        }
        // The defines the graph's options make.
        defines.extend(compiled.composition.defines.iter().map(String::as_str));
        let defines = defines.as_slice();
        let (pipelines, pipeline_cache, pipelines_built) =
            build_pipelines(device, &compiled, defines, previous.map(|p| &p.pipeline_cache))?;

        // The world the application changed stays across a rebuild; else the scene's.
        let mut world = match previous {
            Some(p) if p.world.revision() > 0 => p.world.clone(),
            _ => crate::world::World::from_scene(compiled.scene.clone()),
        };
        let errors = world.set_needs(std::sync::Arc::new(compiled.draw_needs()));
        if !errors.is_empty() {
            return Err(GpuError::World { errors });
        }
        let samplers = g.samplers.iter().map(|s| create_sampler(device, s)).collect();
        let mipgen = super::mipgen::MipGenerator::new(device);
        let (images, image_hashes) = graph_images(device, queue, &compiled, &mipgen)?;
        let kept = previous.map(|p| super::buffers::Previous { buffers: &p.buffers, parity: p.parity });
        let buffers = super::buffers::GpuBuffers::new(device, queue, &compiled, options.reuse, kept)?;
        let assets = super::scene_state::SceneAssets::new(device, queue, &compiled, &world, &mipgen)?;
        let state = super::scene_state::SceneState::new(device, queue, &compiled, world.scene(), &assets.meshes);
        let compiled_passes = compiled.plan.order.len();
        let synced = (world.id(), world.revision());
        let on_change = super::on_change::OnChange::new(&compiled, defines, &image_hashes);
        let mut r = Renderer {
            on_change,
            created: Vec::new(),
            device: device.clone(),
            world,
            synced,
            world_error: None,
            sync_bytes: 0,
            mipgen,
            materials: assets.materials,
            compiled,
            size,
            clip_distances,
            options,
            textures: Vec::new(),
            shared: Vec::new(),
            transient: Vec::new(),
            images,
            sub_views: Vec::new(),
            history: Vec::new(),
            parity: 0,
            passes_odd: Vec::new(),
            clock: Default::default(),
            sub_view_index: Default::default(),
            samplers,
            meshes: assets.meshes,
            deform: state.deform,
            blocks: state.blocks,
            drawn: state.drawn,
            settling: Vec::new(),
            placed: Vec::new(),
            scratch: Vec::new(),
            pipelines,
            passes: Vec::new(),
            transforms: state.transforms,
            slots: state.slots,
            arena: state.arena,
            arena_cpu: state.arena_cpu,
            per_frame: state.per_frame,
            uploads: Uploads::default(),
            buffers,
            scene_buffers: state.scene_buffers,
            pipeline_cache,
            pipelines_built,
            timer: None,
            cpu_us: vec![0.0; compiled_passes],
            frame_cpu_us: 0.0,
        };
        r.build_sized(device, previous)?;
        Ok(r)
    }

    /// Follows a new output size: recreates the size-dependent textures and bind groups.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) -> Result<(), GpuError> {
        if size == self.size {
            return Ok(());
        }
        check_size(device, size)?;
        self.compiled.check_size(size).map_err(|diagnostics| GpuError::InvalidAtSize { size, diagnostics })?;
        self.size = size;
        self.on_change.mark_all();
        super::error::scoped(device, "resizing the graph's textures", || self.build_sized(device, None))
    }

    /// Forgets the previous frame, as after a camera cut: history textures read as their
    /// declared clear value in the next frame, `TgFrame.frame` counts from 0 again and the
    /// previous matrices are this frame's.
    pub fn reset_history(&mut self) {
        self.clock.reset();
    }

    /// Turns on per-pass GPU timing; `false` where the device has no timestamp queries.
    pub fn enable_gpu_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        self.timer = super::timing::GpuTimer::new(device, queue, self.compiled.plan.order.len());
        self.timer.is_some()
    }

    /// The last frame's per-pass times, in schedule order. With GPU timing on, this waits for
    /// the frame to finish on the GPU; call it after submitting the frame.
    pub fn timings(&self, device: &wgpu::Device) -> Vec<PassTiming> {
        self.frame_timings(device).0
    }

    /// [`Renderer::timings`], and the whole frame's GPU milliseconds from the first pass's
    /// start to the last pass's end (where timing is on): what the passes take plus the gaps
    /// between them.
    pub fn frame_timings(&self, device: &wgpu::Device) -> (Vec<PassTiming>, Option<f64>) {
        let gpu = self.timer.as_ref().and_then(|t| t.read_spans(device));
        let passes = self
            .compiled
            .plan
            .order
            .iter()
            .enumerate()
            .map(|(k, &p)| PassTiming {
                name: self.compiled.graph.desc.passes[p].name().to_owned(),
                gpu_ms: gpu.as_ref().and_then(|g| g.0.get(k).copied()),
                cpu_us: self.cpu_us[k],
            })
            .collect();
        (passes, gpu.map(|g| g.1))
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
        // A history texture: the copy the last frame wrote.
        if let Some(copies) = self.history.get(t).and_then(Option::as_ref) {
            let last = if self.clock.total > 0 { 1 - self.parity } else { self.parity };
            return Some(&copies[last].texture);
        }
        self.textures[t].as_ref().or(self.images[t].as_ref()).map(|x| &x.texture)
    }

    /// A persistent texture of this renderer matching a description, for a successor to keep.
    pub(super) fn persistent_texture(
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
            && old.shape(size) == desc.shape(size)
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
        let size = self.size;
        compiled.check_size(size).map_err(|diagnostics| GpuError::InvalidAtSize { size, diagnostics })?;
        super::error::scoped(device, "rebuilding the graph", || {
            Self::build(device, queue, compiled, self.size, self.clip_distances, self.options, Some(self))
        })
    }

    /// What the last frame wrote into the uniform arena and uploaded.
    pub fn uploads(&self) -> Uploads {
        self.uploads
    }

    /// How many pipelines building this renderer compiled; the others were reused.
    pub fn pipelines_built(&self) -> usize {
        self.pipelines_built
    }

    /// How many frames each scheduled pass was recorded in, in schedule order: every frame
    /// for most, only those in which they were out of date for passes that run on change.
    pub fn pass_runs(&self) -> Vec<(String, u64)> {
        let g = &self.compiled.graph.desc;
        self.compiled
            .plan
            .order
            .iter()
            .zip(self.on_change.runs())
            .map(|(&p, &n)| (g.passes[p].name().to_owned(), n))
            .collect()
    }

    /// The memory plan in use.
    pub fn memory_plan(&self) -> crate::plan::MemoryPlan {
        self.compiled.memory_plan_for(self.size, self.options.reuse, self.options.srgb_views)
    }
}

fn check_size(device: &wgpu::Device, size: (u32, u32)) -> Result<(), GpuError> {
    let limit = device.limits().max_texture_dimension_2d;
    if size.0 == 0 || size.1 == 0 || size.0 > limit || size.1 > limit {
        return Err(GpuError::BadSize(size.0, size.1, limit));
    }
    Ok(())
}

/// A graph's image textures (none where a texture is no image) and their contents' hashes.
type GraphImages = (Vec<Option<GpuTexture>>, Vec<Option<u64>>);

/// The graph's image textures, each converted to its declared format, with its levels, and
/// a hash of each one's contents (what passes that run on change compare).
fn graph_images(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    compiled: &Compiled,
    mipgen: &super::mipgen::MipGenerator,
) -> Result<GraphImages, GpuError> {
    let g = &compiled.graph.desc;
    let mut images = Vec::new();
    let mut hashes = Vec::new();
    for (t, path) in g.textures.iter().zip(&compiled.graph.image_paths) {
        hashes.push(None);
        images.push(match path {
            Some(p) => {
                let img = decode_image(p)?;
                *hashes.last_mut().expect("pushed") = Some(super::on_change::image_hash(&img));
                let mips = t.mip_count((img.width(), img.height()));
                let usage = wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_DST
                    | wgpu::TextureUsages::COPY_SRC;
                Some(upload_image(device, queue, &t.name, &img, t.format, usage, (mips > 1).then_some((mips, mipgen)))?)
            }
            None => None,
        });
    }
    Ok((images, hashes))
}
