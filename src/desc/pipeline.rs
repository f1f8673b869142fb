//! Pipeline states: shaders, vertex input, fixed-function state, bindings.

use serde::Deserialize;

use super::defaults::*;
use super::*;

/// A pipeline state.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename = "Pipeline")]
pub enum PipelineDesc {
    /// A render pipeline.
    Render(RenderPipelineDesc),
    /// A compute pipeline.
    Compute(ComputePipelineDesc),
}

impl PipelineDesc {
    /// The entry points it runs: vertex and fragment, or compute.
    pub fn entry_points(&self) -> Vec<&str> {
        match self {
            PipelineDesc::Render(r) => std::iter::once(r.vertex.as_str()).chain(r.fragment.as_deref()).collect(),
            PipelineDesc::Compute(c) => vec![c.entry.as_str()],
        }
    }

    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            PipelineDesc::Render(p) => &p.name,
            PipelineDesc::Compute(p) => &p.name,
        }
    }
    /// Its shader path, as written.
    pub fn shader(&self) -> &str {
        match self {
            PipelineDesc::Render(p) => &p.shader,
            PipelineDesc::Compute(p) => &p.shader,
        }
    }
    /// The framework uniforms it binds.
    pub fn uniforms(&self) -> &[Uniform] {
        match self {
            PipelineDesc::Render(p) => &p.uniforms,
            PipelineDesc::Compute(p) => &p.uniforms,
        }
    }
}

/// A render pipeline: shader, vertex input and fixed-function state.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "RenderPipeline")]
pub struct RenderPipelineDesc {
    /// Its name, unique among pipelines.
    pub name: String,
    /// The WGSL file, relative to the graph file.
    pub shader: String,
    /// The vertex entry point.
    #[serde(default = "vs_main")]
    pub vertex: String,
    /// The fragment entry point; `None` for a depth-only pipeline.
    #[serde(default = "fs_main")]
    pub fragment: Option<String>,
    /// What the vertex shader reads.
    #[serde(default)]
    pub vertex_layout: VertexLayout,
    /// Primitive topology.
    #[serde(default)]
    pub topology: Topology,
    /// Which faces are culled.
    #[serde(default)]
    pub cull: Cull,
    /// Which winding is the front.
    #[serde(default)]
    pub front_face: FrontFace,
    /// Depth test and write; `None` for no depth attachment.
    #[serde(default)]
    pub depth: Option<DepthState>,
    /// One entry per colour attachment.
    #[serde(default)]
    pub targets: Vec<TargetDesc>,
    /// MSAA sample count of its attachments.
    #[serde(default = "one")]
    pub samples: u32,
    /// Framework uniforms the shader binds.
    #[serde(default)]
    pub uniforms: Vec<Uniform>,
    /// Material resources the shader binds in group 1.
    #[serde(default)]
    pub material: Vec<MaterialBinding>,
}

/// A compute pipeline.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "ComputePipeline")]
pub struct ComputePipelineDesc {
    /// Its name, unique among pipelines.
    pub name: String,
    /// The WGSL file, relative to the graph file.
    pub shader: String,
    /// The compute entry point.
    #[serde(default = "cs_main")]
    pub entry: String,
    /// Framework uniforms the shader binds (only `Frame` makes sense here).
    #[serde(default)]
    pub uniforms: Vec<Uniform>,
}

/// The framework's uniform blocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
pub enum Uniform {
    /// `@group(0) @binding(0) var<uniform> frame: TgFrame`: camera, time, lights, clip plane.
    Frame,
    /// `@group(1) @binding(0) var<uniform> object: TgObject`: world matrix and material numbers.
    Object,
}

/// A material resource bound in group 1.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Deserialize)]
pub enum MaterialBinding {
    /// The material's texture in a slot (`"diffuse"`, `"specular"`, ...).
    Texture {
        /// The WGSL binding in group 1.
        binding: u32,
        /// The slot name in the scene's materials.
        slot: String,
        /// Whether the image holds sRGB colours rather than data; by default, by slot:
        /// linear for `metallic_roughness`, `normal`, `occlusion` and `specular`, sRGB for the
        /// others (`base_color`, `emissive`, `diffuse`, ...).
        #[serde(default)]
        srgb: Option<bool>,
    },
    /// A graph sampler.
    Sampler {
        /// The WGSL binding in group 1.
        binding: u32,
        /// The sampler's name.
        sampler: String,
    },
    /// The material's own sampler for the texture in a slot (glTF's; linear and repeating
    /// where the material names none).
    TextureSampler {
        /// The WGSL binding in group 1.
        binding: u32,
        /// The slot name.
        slot: String,
    },
    /// The material's factors as a `TgMaterial` uniform block.
    Factors {
        /// The WGSL binding in group 1.
        binding: u32,
    },
}

impl MaterialBinding {
    /// The WGSL binding in group 1.
    pub fn binding(&self) -> u32 {
        match self {
            MaterialBinding::Texture { binding, .. }
            | MaterialBinding::Sampler { binding, .. }
            | MaterialBinding::TextureSampler { binding, .. }
            | MaterialBinding::Factors { binding } => *binding,
        }
    }
}

/// Whether a material texture slot holds colours (sampled as sRGB) by default, rather than
/// data.
pub fn srgb_slot(slot: &str) -> bool {
    !matches!(slot, "metallic_roughness" | "normal" | "occlusion" | "specular")
}

/// What a render pipeline's vertex shader reads.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum VertexLayout {
    /// Scene meshes: position (location 0), normal (1), uv0 (2); shorthand for those three
    /// `Attributes`.
    #[default]
    Mesh,
    /// No vertex buffers (full-screen triangles, generated geometry).
    None,
    /// Mesh attributes by meaning, each at a shader location.
    Attributes(Vec<VertexAttribute>),
}

impl VertexLayout {
    /// The attributes it reads; `Mesh` spelled out.
    pub fn attributes(&self) -> Vec<VertexAttribute> {
        match self {
            VertexLayout::Mesh => vec![
                VertexAttribute { semantic: Semantic::Position, location: 0 },
                VertexAttribute { semantic: Semantic::Normal, location: 1 },
                VertexAttribute { semantic: Semantic::Uv0, location: 2 },
            ],
            VertexLayout::None => Vec::new(),
            VertexLayout::Attributes(a) => a.clone(),
        }
    }
}

/// One mesh attribute a vertex shader reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VertexAttribute {
    /// What it is.
    pub semantic: Semantic,
    /// The WGSL `@location`.
    pub location: u32,
}

/// What a vertex attribute means; each has one format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
pub enum Semantic {
    /// Object-space position, `vec3f`.
    Position,
    /// Object-space unit normal, `vec3f` (flat where the source has none).
    Normal,
    /// Tangent and bitangent sign, `vec4f` (MikkTSpace where the source has none).
    Tangent,
    /// First texture coordinates, `vec2f`.
    Uv0,
    /// Second texture coordinates, `vec2f`.
    Uv1,
    /// Linear RGBA colour, `vec4f` (white where the source has none).
    Color,
}

impl Semantic {
    /// Its component count (all are 32-bit floats).
    pub fn components(self) -> u8 {
        match self {
            Semantic::Position | Semantic::Normal => 3,
            Semantic::Tangent | Semantic::Color => 4,
            Semantic::Uv0 | Semantic::Uv1 => 2,
        }
    }
    /// Its name in messages and docs.
    pub fn name(self) -> &'static str {
        match self {
            Semantic::Position => "position",
            Semantic::Normal => "normal",
            Semantic::Tangent => "tangent",
            Semantic::Uv0 => "uv0",
            Semantic::Uv1 => "uv1",
            Semantic::Color => "colour",
        }
    }
}

/// Primitive topology.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Topology {
    #[default]
    TriangleList,
    TriangleStrip,
    LineList,
    PointList,
}

/// Face culling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Cull {
    None,
    Front,
    #[default]
    Back,
}

/// Front-face winding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum FrontFace {
    #[default]
    Ccw,
    Cw,
}

/// Depth-stencil state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthState {
    /// The depth attachment's format.
    pub format: Format,
    /// Whether depth is written.
    #[serde(default = "yes")]
    pub write: bool,
    /// The depth test.
    #[serde(default = "less")]
    pub compare: Compare,
    /// Depth bias, for shadow maps; none by default.
    #[serde(default)]
    pub bias: DepthBias,
}

/// One colour target of a render pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Target")]
pub struct TargetDesc {
    /// The attachment's format.
    pub format: Format,
    /// How the fragment's colour combines with what is there.
    #[serde(default)]
    pub blend: Blend,
}

/// Colour blending.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum Blend {
    /// Overwrite.
    #[default]
    Replace,
    /// Straight alpha blending.
    Alpha,
    /// Add to what is there.
    Additive,
}
