//! What the scheduled passes draw of the scene, by their pipelines' topologies: a triangle
//! pipeline draws no points or lines, so a glTF file's points and lines that no pass draws
//! are reported (located at their primitive) rather than left out silently.

use crate::desc::{Draw, PassDesc, PipelineDesc, Topology};
use crate::diag::Diagnostics;
use crate::plan::Plan;
use crate::scene::Scene;
use crate::validate::Graph;

/// The topology of the pipeline a pass draws with (`TriangleList` for passes without one).
pub fn topology_of(graph: &Graph, pass: &PassDesc) -> Topology {
    let Some(&pi) = pass.pipeline().and_then(|p| graph.pipelines.get(p)) else { return Topology::TriangleList };
    match &graph.desc.pipelines[pi] {
        PipelineDesc::Render(r) => r.topology,
        PipelineDesc::Compute(_) => Topology::TriangleList,
    }
}

/// The warnings of meshes that carry one (points and lines) and that no scheduled pass
/// draws: by objects of a topology that can draw them, or indirectly (every batch).
pub fn undrawn(graph: &Graph, plan: &Plan, scene: &Scene) -> Diagnostics {
    let mut drawn = vec![false; scene.meshes.len()];
    for &p in &plan.order {
        let PassDesc::Render(r) = &graph.desc.passes[p] else { continue };
        match &r.draw {
            Draw::Objects(sel) => {
                for o in scene.drawn(sel, topology_of(graph, &graph.desc.passes[p])) {
                    drawn[scene.objects[o].mesh] = true;
                }
            }
            Draw::Indirect { .. } => drawn.iter_mut().for_each(|d| *d = true),
            Draw::FullScreen => {}
        }
    }
    all_of(scene, |m| !drawn[m])
}

/// Every mesh's warning where `keep(mesh)`, each once, for meshes some object uses.
pub fn all_of(scene: &Scene, keep: impl Fn(usize) -> bool) -> Diagnostics {
    let mut used = vec![false; scene.meshes.len()];
    for o in &scene.objects {
        used[o.mesh] = true;
    }
    let found = scene
        .meshes
        .iter()
        .enumerate()
        .filter(|&(m, _)| used[m] && keep(m))
        .filter_map(|(_, mesh)| mesh.undrawn_warning.clone());
    Diagnostics(found.collect())
}
