//! The graph file: textures, samplers, pipelines and passes.

use serde::Deserialize;

use super::*;

/// A whole graph file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Graph")]
pub struct GraphDesc {
    /// The scene rendered when none is given on the command line, relative to the graph file.
    #[serde(default)]
    pub scene: Option<String>,
    /// The texture that is the frame's result (the surface, the PNG, or the embedder's view).
    pub output: String,
    /// Every texture the graph uses.
    #[serde(default)]
    pub textures: Vec<TextureDesc>,
    /// Every buffer the graph uses.
    #[serde(default)]
    pub buffers: Vec<BufferDesc>,
    /// Every sampler the graph uses.
    #[serde(default)]
    pub samplers: Vec<SamplerDesc>,
    /// Pipeline states: a shader, its entry points and fixed-function state.
    #[serde(default)]
    pub pipelines: Vec<PipelineDesc>,
    /// The passes, in any order: the schedule comes from what they read and write.
    pub passes: Vec<PassDesc>,
}
