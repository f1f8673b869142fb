//! Passes: attachments, inputs, draws, per-pass transforms, parameters, dispatches.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::defaults::*;
use super::*;

/// A pass.
#[derive(Clone, Debug, Deserialize)]
// Parsed once per file; boxing the large variant would buy nothing.
#[allow(clippy::large_enum_variant)]
#[serde(rename = "Pass")]
pub enum PassDesc {
    /// Draws into attachments.
    Render(RenderPassDesc),
    /// Dispatches a compute shader.
    Compute(ComputePassDesc),
    /// Copies one resource's part into another's (`copy.rs`).
    Copy(CopyPassDesc),
    /// Fills a texture's mip levels from level 0 (`generate_mips.rs`).
    GenerateMips(GenerateMipsDesc),
}

/// What a pass without inputs or parameters returns for them.
static NO_PARAMS: BTreeMap<String, ParamValue> = BTreeMap::new();

impl PassDesc {
    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            PassDesc::Render(p) => &p.name,
            PassDesc::Compute(p) => &p.name,
            PassDesc::Copy(p) => &p.name,
            PassDesc::GenerateMips(p) => &p.name,
        }
    }
    /// Its pipeline's name; `None` for passes the framework runs without one (copies, mip
    /// generation).
    pub fn pipeline(&self) -> Option<&str> {
        match self {
            PassDesc::Render(p) => Some(&p.pipeline),
            PassDesc::Compute(p) => Some(&p.pipeline),
            PassDesc::Copy(_) | PassDesc::GenerateMips(_) => None,
        }
    }
    /// The resources it binds.
    pub fn inputs(&self) -> &[Input] {
        match self {
            PassDesc::Render(p) => &p.inputs,
            PassDesc::Compute(p) => &p.inputs,
            PassDesc::Copy(_) | PassDesc::GenerateMips(_) => &[],
        }
    }
    /// Passes it must follow.
    pub fn after(&self) -> &[String] {
        match self {
            PassDesc::Render(p) => &p.after,
            PassDesc::Compute(p) => &p.after,
            PassDesc::Copy(p) => &p.after,
            PassDesc::GenerateMips(p) => &p.after,
        }
    }
    /// Its named parameters.
    pub fn params(&self) -> &BTreeMap<String, ParamValue> {
        match self {
            PassDesc::Render(p) => &p.params,
            PassDesc::Compute(p) => &p.params,
            PassDesc::Copy(_) | PassDesc::GenerateMips(_) => &NO_PARAMS,
        }
    }
    /// The expression that enables it, if it has one.
    pub fn enabled(&self) -> Option<&str> {
        match self {
            PassDesc::Render(p) => p.enabled.as_deref(),
            PassDesc::Compute(p) => p.enabled.as_deref(),
            PassDesc::Copy(p) => p.enabled.as_deref(),
            PassDesc::GenerateMips(p) => p.enabled.as_deref(),
        }
    }
    /// Whether it runs every frame or only when what it makes is out of date.
    pub fn run(&self) -> Run {
        match self {
            PassDesc::Render(p) => p.run,
            PassDesc::Compute(p) => p.run,
            PassDesc::Copy(p) => p.run,
            PassDesc::GenerateMips(p) => p.run,
        }
    }
    /// The camera it renders from, if named.
    pub fn camera(&self) -> Option<&str> {
        match self {
            PassDesc::Render(p) => p.camera.as_deref(),
            PassDesc::Compute(p) => p.camera.as_deref(),
            PassDesc::Copy(_) | PassDesc::GenerateMips(_) => None,
        }
    }
}

/// When a pass runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum Run {
    /// Every frame.
    #[default]
    EveryFrame,
    /// Only when what it writes is out of date: in the first frame after its persistent
    /// outputs were created (the first build, a rebuild or resize that made them anew), after
    /// a rebuild that changed the pass, its pipeline or shader, or an image it reads, after
    /// `Renderer::set_param` changed its parameters, and in any frame in which a pass that
    /// writes what it reads ran. It writes only persistent textures and buffers, which keep
    /// its results for the frames it skips; it reads only images and persistent resources
    /// that such passes write (E0716).
    OnChange,
}

/// A render pass.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "RenderPass")]
pub struct RenderPassDesc {
    /// Its name, unique among passes.
    pub name: String,
    /// The render pipeline it draws with.
    pub pipeline: String,
    /// Colour attachments, in the pipeline's target order.
    #[serde(default)]
    pub color: Vec<ColorAttachment>,
    /// The depth attachment.
    #[serde(default)]
    pub depth: Option<DepthAttachment>,
    /// Textures, samplers and parameter blocks bound in group 0.
    #[serde(default)]
    pub inputs: Vec<Input>,
    /// What it draws.
    #[serde(default)]
    pub draw: Draw,
    /// The scene camera it renders from; the scene's first camera by default.
    #[serde(default)]
    pub camera: Option<String>,
    /// Renders from a light instead (once per cascade or cube face); `camera` then names the
    /// camera whose frustum cascades split.
    #[serde(default)]
    pub view: Option<PassView>,
    /// Which instance of a light-view pass this is (set by expansion, never written).
    #[serde(skip)]
    pub instance: Option<ViewInstance>,
    /// Reflect every drawn object's world matrix across this scene plane.
    #[serde(default)]
    pub mirror_world: Option<String>,
    /// Reflect the camera (its view matrix) across this scene plane.
    #[serde(default)]
    pub mirror_camera: Option<String>,
    /// Reflect the lights across this scene plane, for this pass only.
    #[serde(default)]
    pub mirror_lights: Option<String>,
    /// Keep only what lies on one side of a plane.
    #[serde(default)]
    pub clip: Option<ClipDesc>,
    /// Pipeline state changed for this pass only.
    #[serde(default)]
    pub overrides: StateOverrides,
    /// The part of the target drawn into (clip space maps onto it); all of it by default.
    #[serde(default)]
    pub viewport: Option<Region>,
    /// The part of the target kept; fragments outside it are dropped.
    #[serde(default)]
    pub scissor: Option<Region>,
    /// Named parameters, written into the shader's parameter block by member name.
    #[serde(default)]
    pub params: BTreeMap<String, ParamValue>,
    /// Passes that must run before this one (to order several loads of one texture).
    #[serde(default)]
    pub after: Vec<String>,
    /// An expression over the graph's options; the pass exists only where it is true.
    #[serde(default)]
    pub enabled: Option<String>,
    /// Every frame, or only when what it makes is out of date ([`Run`]).
    #[serde(default)]
    pub run: Run,
}

/// A compute pass.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "ComputePass")]
pub struct ComputePassDesc {
    /// Its name, unique among passes.
    pub name: String,
    /// The compute pipeline it dispatches.
    pub pipeline: String,
    /// Resources bound in group 0; `Storage` inputs are what it writes.
    #[serde(default)]
    pub inputs: Vec<Input>,
    /// How many workgroups.
    pub dispatch: Dispatch,
    /// The camera whose numbers fill the frame uniforms.
    #[serde(default)]
    pub camera: Option<String>,
    /// Named parameters, as for render passes.
    #[serde(default)]
    pub params: BTreeMap<String, ParamValue>,
    /// Passes that must run before this one.
    #[serde(default)]
    pub after: Vec<String>,
    /// An expression over the graph's options; the pass exists only where it is true.
    #[serde(default)]
    pub enabled: Option<String>,
    /// Every frame, or only when what it makes is out of date ([`Run`]).
    #[serde(default)]
    pub run: Run,
}

/// A colour attachment.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColorAttachment {
    /// The texture drawn into.
    pub texture: String,
    /// Clear it first, or keep what an earlier pass wrote.
    #[serde(default)]
    pub load: LoadColor,
    /// Whether the result is kept.
    #[serde(default = "yes")]
    pub store: bool,
    /// A single-sampled texture the multisampled attachment resolves into.
    #[serde(default)]
    pub resolve: Option<String>,
    /// The mip level and layer drawn into.
    #[serde(default)]
    pub view: ViewDesc,
}

/// How a colour attachment starts.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
pub enum LoadColor {
    /// Cleared to this linear RGBA colour.
    Clear(f64, f64, f64, f64),
    /// Keeps the contents an earlier pass wrote.
    Load,
}

impl Default for LoadColor {
    fn default() -> Self {
        LoadColor::Clear(0.0, 0.0, 0.0, 1.0)
    }
}

/// A depth attachment.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthAttachment {
    /// The depth texture.
    pub texture: String,
    /// Clear it first, or keep what an earlier pass wrote.
    #[serde(default)]
    pub load: LoadDepth,
    /// Whether the result is kept.
    #[serde(default = "yes")]
    pub store: bool,
    /// The mip level and layer drawn into.
    #[serde(default)]
    pub view: ViewDesc,
}

/// How a depth attachment starts.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
pub enum LoadDepth {
    /// Cleared to this depth.
    Clear(f32),
    /// Keeps the contents an earlier pass wrote.
    Load,
}

impl Default for LoadDepth {
    fn default() -> Self {
        LoadDepth::Clear(1.0)
    }
}

/// A resource bound in group 0 of a pass.
#[derive(Clone, Debug, Deserialize)]
pub enum Input {
    /// A texture the pass samples or loads.
    Texture {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The texture's name.
        texture: String,
        /// The part of it bound, and the dimension it is seen as.
        #[serde(default)]
        view: ViewDesc,
    },
    /// A sampler.
    Sampler {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The sampler's name.
        sampler: String,
    },
    /// A storage texture the (compute) pass writes.
    Storage {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The texture's name.
        texture: String,
        /// The mip level (and layers) written.
        #[serde(default)]
        view: ViewDesc,
    },
    /// Last frame's contents of a history texture (ordering nothing: it is another copy).
    Previous {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The history texture's name.
        texture: String,
    },
    /// The pass's named parameters, as a uniform struct.
    Params {
        /// The WGSL binding in group 0.
        binding: u32,
    },
    /// An input that exists only where an expression over the graph's options is true;
    /// composition replaces it by `input` or drops it, so no later step sees one.
    When {
        /// The expression.
        enabled: String,
        /// The input.
        input: Box<Input>,
    },
    /// A graph buffer the pass reads: `var<storage, read>`.
    StorageBuffer {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The buffer's name.
        buffer: String,
    },
    /// A graph buffer the pass reads and writes: `var<storage, read_write>`.
    StorageBufferReadWrite {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The buffer's name.
        buffer: String,
    },
    /// A graph buffer read as `var<uniform>`.
    UniformBuffer {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The buffer's name.
        buffer: String,
    },
    /// The scene's objects as `array<TgInstance>` (`var<storage, read>`), after the pass's
    /// world transform.
    SceneObjects {
        /// The WGSL binding in group 0.
        binding: u32,
    },
    /// The scene's draw batches (objects sharing a mesh and a material) as
    /// `array<TgBatch>`.
    SceneBatches {
        /// The WGSL binding in group 0.
        binding: u32,
    },
    /// The objects a render pass draws, as `array<u32>` of object indices grouped by batch:
    /// binding it makes the pass's draws instanced, one per batch.
    SceneInstances {
        /// The WGSL binding in group 0.
        binding: u32,
    },
    /// The scene's lights as `array<TgLight>`, after the pass's light transform.
    SceneLights {
        /// The WGSL binding in group 0.
        binding: u32,
    },
    /// Last frame's copy of a history buffer: `var<storage, read>`.
    PreviousBuffer {
        /// The WGSL binding in group 0.
        binding: u32,
        /// The buffer's name.
        buffer: String,
    },
}

impl Input {
    /// Its binding number.
    pub fn binding(&self) -> u32 {
        match self {
            Input::Texture { binding, .. }
            | Input::Sampler { binding, .. }
            | Input::Storage { binding, .. }
            | Input::Previous { binding, .. }
            | Input::Params { binding }
            | Input::StorageBuffer { binding, .. }
            | Input::StorageBufferReadWrite { binding, .. }
            | Input::UniformBuffer { binding, .. }
            | Input::SceneObjects { binding }
            | Input::SceneBatches { binding }
            | Input::SceneInstances { binding }
            | Input::SceneLights { binding }
            | Input::PreviousBuffer { binding, .. } => *binding,
            Input::When { input, .. } => input.binding(),
        }
    }
}

/// What a render pass draws.
#[derive(Clone, Debug, Default, Deserialize)]
pub enum Draw {
    /// Scene objects chosen by tag and by plane side.
    Objects(Selection),
    /// One triangle covering the target (vertex index 0..3, no vertex buffer).
    #[default]
    FullScreen,
    /// Every batch of the scene (see `SceneBatches`), each with one indexed indirect draw
    /// whose arguments an earlier pass wrote into `buffer`, batch `b`'s at
    /// `offset + 20 * b`.
    Indirect {
        /// The arguments buffer.
        buffer: String,
        /// Byte offset of the first batch's arguments (a multiple of 4).
        #[serde(default)]
        offset: u64,
    },
}

/// A selection of scene objects.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Selection {
    /// Objects with any of these tags; every object when empty.
    #[serde(default)]
    pub tags: Vec<String>,
    /// Objects with any of these tags are left out.
    #[serde(default)]
    pub exclude: Vec<String>,
    /// Only objects whose bounds reach at least partly to this side of a plane.
    #[serde(default)]
    pub touches: Option<PlaneSide>,
    /// Only objects whose material has one of these alpha modes; every object when empty.
    /// `Blend` objects are drawn after the others, farthest first.
    #[serde(default)]
    pub alpha: Vec<super::AlphaMode>,
}

/// One side of a named scene plane.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum PlaneSide {
    /// The side the normal points to.
    Above(String),
    /// The other side.
    Below(String),
}

impl PlaneSide {
    /// The plane's name.
    pub fn plane(&self) -> &str {
        match self {
            PlaneSide::Above(p) | PlaneSide::Below(p) => p,
        }
    }
}

/// Which side of a plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[allow(missing_docs)]
pub enum Side {
    Above,
    Below,
}

/// A clip plane for a pass.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Clip")]
pub struct ClipDesc {
    /// The scene plane.
    pub plane: String,
    /// Which side is kept.
    pub keep: Side,
    /// Moves the boundary this far (world units) into the clipped side, keeping a little more.
    #[serde(default)]
    pub bias: f32,
}

/// Pipeline state changed for one pass.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Overrides")]
pub struct StateOverrides {
    /// Replaces the pipeline's cull mode.
    #[serde(default)]
    pub cull: Option<Cull>,
    /// Replaces the pipeline's front face.
    #[serde(default)]
    pub front_face: Option<FrontFace>,
    /// Replaces the pipeline's depth bias.
    #[serde(default)]
    pub depth_bias: Option<DepthBias>,
}

/// The value of a named parameter.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A switch; a `u32` 0 or 1 in the shader.
    Bool(bool),
    /// A number; `f32`, `u32` or `i32` in the shader.
    Number(f64),
    /// A vector of 2 to 4 numbers.
    Vector(Vec<f64>),
}

/// How many workgroups a compute pass dispatches.
#[derive(Clone, Debug, Deserialize)]
pub enum Dispatch {
    /// Exactly this many.
    Fixed(u32, u32, u32),
    /// Enough workgroups of this size to cover a texture.
    Cover {
        /// The texture.
        texture: String,
        /// The mip level whose size is covered.
        #[serde(default)]
        mip: u32,
        /// The shader's workgroup size in x and y.
        workgroup: (u32, u32),
    },
    /// The workgroup counts an earlier pass wrote into a buffer (three `u32`s at `offset`).
    Indirect {
        /// The arguments buffer.
        buffer: String,
        /// Byte offset of the arguments (a multiple of 4).
        #[serde(default)]
        offset: u64,
    },
}

/// One use of a view of a texture by a pass, and where it is written in the pass.
#[derive(Clone, Copy, Debug)]
pub struct ViewUseOf<'a> {
    /// The texture's name.
    pub texture: &'a str,
    /// The part of it.
    pub view: &'a ViewDesc,
    /// How the pass uses it.
    pub usage: ViewUse,
    /// Where, in the pass (`color[0]`, `depth`, `inputs[2]`, `from`, `to`).
    pub at: ViewAt,
}

/// Where a view use is written in its pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum ViewAt {
    Color(usize),
    Depth,
    Input(usize),
    From,
    To,
}

impl std::fmt::Display for ViewAt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ViewAt::Color(j) => write!(f, "color[{j}]"),
            ViewAt::Depth => f.write_str("depth"),
            ViewAt::Input(j) => write!(f, "inputs[{j}]"),
            ViewAt::From => f.write_str("from"),
            ViewAt::To => f.write_str("to"),
        }
    }
}

impl PassDesc {
    /// The objects a render pass draws one by one (`draw: Objects(..)`), if it does.
    pub fn selection(&self) -> Option<&Selection> {
        match self {
            PassDesc::Render(r) => match &r.draw {
                Draw::Objects(s) => Some(s),
                _ => None,
            },
            _ => None,
        }
    }

    /// Every view of a texture the pass names: attachments, sampled and storage inputs, and
    /// copy ends.
    pub fn view_uses(&self) -> Vec<ViewUseOf<'_>> {
        fn of<'a>(texture: &'a str, view: &'a ViewDesc, usage: ViewUse, at: ViewAt) -> ViewUseOf<'a> {
            ViewUseOf { texture, view, usage, at }
        }
        let mut out = Vec::new();
        if let PassDesc::Render(r) = self {
            for (j, c) in r.color.iter().enumerate() {
                out.push(of(&c.texture, &c.view, ViewUse::Attachment, ViewAt::Color(j)));
            }
            if let Some(d) = &r.depth {
                out.push(of(&d.texture, &d.view, ViewUse::Attachment, ViewAt::Depth));
            }
        }
        for (j, i) in self.inputs().iter().enumerate() {
            match i {
                Input::Texture { texture, view, .. } => out.push(of(texture, view, ViewUse::Sampled, ViewAt::Input(j))),
                Input::Storage { texture, view, .. } => out.push(of(texture, view, ViewUse::Storage, ViewAt::Input(j))),
                _ => {}
            }
        }
        if let PassDesc::Copy(c) = self {
            for (end, at) in [(&c.from, ViewAt::From), (&c.to, ViewAt::To)] {
                if let Some(texture) = end.texture() {
                    out.push(of(texture, end.view(), ViewUse::Copy, at));
                }
            }
        }
        out
    }
}
