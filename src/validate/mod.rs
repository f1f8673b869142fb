//! Every check of a graph against itself, its scene and its shaders. All errors are collected,
//! each located in the file it concerns. Nothing here needs a GPU.

mod at_size;
mod binding_kinds;
mod bindings;
mod buffer_checks;
mod buffer_copies;
mod buffers;
mod copies;
mod coverage;
mod generate_mips;
mod history;
mod history_buffers;
mod light_views;
mod name_index;
mod names;
mod on_change;
mod params;
mod passes;
mod render_passes;
mod schedule;
mod shapes;
mod storage_modes;
mod vertex;
mod viewport;

pub use at_size::check as check_at_size;
pub use buffer_copies::{described as buffer_copy_described, fault_code as buffer_copy_code, texel_bytes};
pub use buffers::BufferUses;
pub use copies::{compatible as copy_compatible, described as copy_described};
pub use name_index::Names;

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::desc::GraphDesc;
use crate::diag::Diagnostics;
use crate::load::Parsed;
use crate::plan::{NameOrder, PassNode, Plan, TextureNode};
use crate::scene::Scene;
use crate::shader::ShaderInfo;

/// A graph whose names all resolve: descriptions plus look-up tables and the scheduler's view.
#[derive(Clone, Debug)]
pub struct Graph {
    /// The graph file.
    pub path: PathBuf,
    /// What the file says.
    pub desc: GraphDesc,
    /// Texture index by name.
    pub textures: Names,
    /// Sampler index by name.
    pub samplers: Names,
    /// Pipeline index by name.
    pub pipelines: Names,
    /// Pass index by name.
    pub passes: Names,
    /// Per pipeline: its shader file, resolved (by the caller of [`validate`], which loads
    /// the shaders; empty after [`build_graph`] alone).
    pub shader_paths: Vec<PathBuf>,
    /// Per texture: its image file, resolved, for `Image` textures.
    pub image_paths: Vec<Option<PathBuf>>,
    /// The output texture.
    pub output: usize,
    /// Textures as the scheduler sees them.
    pub texture_nodes: Vec<TextureNode>,
    /// Passes as the scheduler sees them (their texture uses; buffers are in `buffer_uses`).
    pub pass_nodes: Vec<PassNode>,
    /// Buffer index by name.
    pub buffers: Names,
    /// Buffers as the scheduler sees them (after the textures).
    pub buffer_nodes: Vec<TextureNode>,
    /// Per pass: the buffers it reads and writes.
    pub buffer_uses: Vec<BufferUses>,
    /// The passes' order by name, the scheduler's tie-break.
    pub name_order: NameOrder,
}

impl Graph {
    /// Per texture: whether a pass writes only part of a level or layer of it (a storage
    /// write that may not reach every texel) that no pass writes whole, so that the texels
    /// left are what the texture held.
    pub fn partly_written(&self) -> Vec<bool> {
        use crate::plan::WriteMode;
        let mut partly = vec![false; self.texture_nodes.len()];
        let writes = || self.pass_nodes.iter().flat_map(|p| &p.writes);
        for (w, _) in writes().filter(|(_, m)| *m == WriteMode::Partial) {
            let whole =
                writes().any(|(c, m)| *m == WriteMode::Clear && c.texture == w.texture && c.sub.contains(&w.sub));
            partly[w.texture] |= !whole;
        }
        partly
    }

    /// Why a culled pass does not run, in words.
    pub fn why_culled(&self, pass: usize) -> String {
        let output = self.textures.name(self.output);
        let written: Vec<String> =
            self.pass_nodes[pass].writes.iter().map(|&(w, _)| format!("`{}`", self.textures.name(w.texture))).collect();
        if written.is_empty() {
            format!("it writes nothing, so nothing it does reaches the output `{output}`")
        } else {
            format!("nothing that reaches the output `{output}` reads what it writes ({})", written.join(", "))
        }
    }
}

/// Builds the graph from its description: names resolved to indices, the scheduler's view of
/// every pass, duplicates and unknown names reported. The first step of [`validate`], which
/// then moves the description itself into `Graph::desc` (left empty here).
pub fn build_graph(parsed: &Parsed<GraphDesc>) -> (Graph, Diagnostics) {
    let mut diags = Diagnostics::default();
    let graph = names::resolve(parsed, None, &mut diags);
    (graph, diags)
}

/// Runs every check. `shader_paths` has each pipeline's shader file, resolved, and `shaders`
/// what loading each file gave. Returns the resolved graph and plan when there is no error;
/// warnings come back either way.
pub fn validate(
    parsed: Parsed<GraphDesc>,
    scene: Option<&Scene>,
    shader_paths: Vec<PathBuf>,
    shaders: &BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>>,
) -> (Option<Validated>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let storage = storage_modes::StorageModes { desc: &parsed.value, shader_paths: &shader_paths, shaders };
    let mut graph = names::resolve(&parsed, Some(&storage), &mut diags);
    graph.shader_paths = shader_paths;
    if let Some(scene) = scene {
        names::check_scene_names(&parsed, scene, &mut diags);
    }
    passes::check(&parsed, &graph, &mut diags);
    viewport::check(&parsed, &graph, &mut diags);
    history::check(&parsed, &graph, &mut diags);
    history_buffers::check(&parsed, &graph, &mut diags);
    on_change::check(&parsed, &graph, &mut diags);
    bindings::check(&parsed, &graph, shaders, scene, &mut diags);
    buffer_checks::check(&parsed, &graph, scene, shaders, &mut diags);
    buffer_copies::check(&parsed, &graph, &buffers::bytes_of(&parsed, shaders, scene), &mut diags);
    copies::check(&parsed, &graph, &mut diags);
    generate_mips::check(&parsed, &graph, &mut diags);
    vertex::check(&parsed, &graph, scene, shaders, &mut diags);
    light_views::check(&parsed, &graph, scene, &mut diags);
    if diags.has_errors() {
        return (None, diags);
    }
    // Like the schedule, only of a graph whose passes are as meant (light views expanded).
    coverage::check(&parsed, &graph, &parsed.value, &|t| parsed.value.textures[t].known_mips(), &|_| true, &mut diags);
    if diags.has_errors() {
        return (None, diags);
    }
    match schedule::plan(&parsed, &graph, &mut diags) {
        Some(plan) => {
            let (desc, located) = parsed.into_parts();
            graph.desc = desc;
            (Some(Validated { graph, plan, located: std::sync::Arc::new(located) }), diags)
        }
        None => (None, diags),
    }
}

/// What validation gives for a graph without errors.
#[derive(Debug)]
pub struct Validated {
    /// The resolved graph.
    pub graph: Graph,
    /// Its schedule.
    pub plan: Plan,
    /// Where each of its values was written, for checks made later at an output size.
    pub located: std::sync::Arc<Parsed<()>>,
}
