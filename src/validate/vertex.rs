//! Vertex input and stage interfaces, without a GPU: a pipeline's declared attributes against
//! its WGSL vertex inputs (location, type), its vertex outputs against its fragment inputs
//! (location, type, interpolation), and every drawn mesh against the attributes its pipeline
//! reads. What wgpu would refuse at render time is refused here, located.

use std::collections::BTreeMap;
use std::path::PathBuf;

use naga::ScalarKind;

use super::Graph;
use crate::desc::{Draw, GraphDesc, PassDesc, PipelineDesc, RenderPipelineDesc, Semantic, VertexLayout};
use crate::diag::{Code, Diagnostic, Diagnostics, Location};
use crate::load::Parsed;
use crate::scene::Scene;
use crate::shader::{ShaderInfo, StageIo};

pub(super) fn check(
    parsed: &Parsed<GraphDesc>,
    graph: &Graph,
    scene: Option<&Scene>,
    shaders: &BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>>,
    diags: &mut Diagnostics,
) {
    let g = &parsed.value;
    for (pi, p) in g.pipelines.iter().enumerate() {
        let PipelineDesc::Render(r) = p else { continue };
        let Some(Ok(shader)) = graph.shader_paths.get(pi).and_then(|path| shaders.get(path)) else { continue };
        layout(parsed, pi, r, shader, diags);
        interface(r, shader, diags);
    }
    let Some(scene) = scene else { return };
    for (i, pass) in g.passes.iter().enumerate() {
        let PassDesc::Render(rp) = pass else { continue };
        let Draw::Objects(sel) = &rp.draw else { continue };
        let Some(&pi) = graph.pipelines.get(&rp.pipeline) else { continue };
        let PipelineDesc::Render(r) = &g.pipelines[pi] else { continue };
        let wanted = r.vertex_layout.attributes();
        for o in scene.drawn(sel, r.topology) {
            let obj = &scene.objects[o];
            let mesh = &scene.meshes[obj.mesh];
            if let Some(a) = wanted.iter().find(|a| scene.lacks(obj, a.semantic)) {
                diags.push(
                    parsed
                        .error(
                            Code::MissingAttribute,
                            &format!("passes[{i}].draw"),
                            format!(
                                "object `{}` has no `{}` attribute, which pipeline `{}` reads at location {}",
                                obj.name,
                                a.semantic.name(),
                                r.name,
                                a.location
                            ),
                        )
                        .with_note(match a.semantic {
                            Semantic::Uv0 | Semantic::Uv1 => format!(
                                "its material `{}` samples a texture with that coordinate set, and mesh `{}` has none to give",
                                scene.materials[obj.material].name, mesh.name
                            ),
                            _ => format!("mesh `{}` cannot generate it", mesh.name),
                        }),
                );
                break;
            }
        }
    }
}

fn describe(shape: Option<(ScalarKind, u8)>) -> String {
    match shape {
        Some((k, 1)) => scalar(k).to_owned(),
        Some((k, n)) => format!("vec{n}<{}>", scalar(k)),
        None => "a type that cannot be a vertex input".into(),
    }
}

fn scalar(k: ScalarKind) -> &'static str {
    match k {
        ScalarKind::Float => "f32",
        ScalarKind::Sint => "i32",
        ScalarKind::Uint => "u32",
        _ => "bool",
    }
}

/// The declared attributes against the vertex entry point's inputs.
fn layout(parsed: &Parsed<GraphDesc>, pi: usize, r: &RenderPipelineDesc, shader: &ShaderInfo, diags: &mut Diagnostics) {
    let Some(entry) = shader.entry_points.iter().find(|e| e.name == r.vertex && e.stage == naga::ShaderStage::Vertex)
    else {
        return;
    };
    let attrs = r.vertex_layout.attributes();
    let at = format!("pipelines[{pi}].vertex_layout");
    for (k, a) in attrs.iter().enumerate() {
        if attrs[..k].iter().any(|b| b.location == a.location) {
            diags.push(parsed.error(
                Code::BadValue,
                &format!("{at}[{k}]"),
                format!("two attributes of pipeline `{}` at location {}", r.name, a.location),
            ));
        }
    }
    for input in &entry.inputs {
        match attrs.iter().find(|a| a.location == input.location) {
            None => {
                let layout = match &r.vertex_layout {
                    VertexLayout::None => "`vertex_layout: None` feeds none".to_owned(),
                    VertexLayout::Mesh => {
                        "`vertex_layout: Mesh` feeds locations 0 (position), 1 (normal) and 2 (uv0)".to_owned()
                    }
                    VertexLayout::Attributes(_) => "its `vertex_layout` does not declare it".to_owned(),
                };
                diags.push(
                    parsed
                        .error(
                            Code::VertexInputMismatch,
                            &at,
                            format!(
                                "`{}` reads vertex input `{}` at location {}, but pipeline `{}` gives nothing there: {layout}",
                                r.vertex, input.name, input.location, r.name
                            ),
                        )
                        .with_note(input_note(shader, input)),
                );
            }
            Some(a) => {
                let want = Some((ScalarKind::Float, a.semantic.components()));
                if input.shape != want {
                    diags.push(
                        parsed
                            .error(
                                Code::VertexInputMismatch,
                                &at,
                                format!(
                                    "`{}` reads location {} (`{}`) as {}, but `{}` is {}",
                                    r.vertex,
                                    input.location,
                                    input.name,
                                    describe(input.shape),
                                    a.semantic.name(),
                                    describe(want)
                                ),
                            )
                            .with_note(input_note(shader, input)),
                    );
                }
            }
        }
    }
}

fn input_note(shader: &ShaderInfo, io: &StageIo) -> String {
    let (file, loc) = shader.place(io.offset);
    format!("declared at {}:{}:{}", file.path.display(), loc.line, loc.col)
}

/// The vertex stage's outputs against the fragment stage's inputs, located in the WGSL.
fn interface(r: &RenderPipelineDesc, shader: &ShaderInfo, diags: &mut Diagnostics) {
    let find = |name: &str, stage| shader.entry_points.iter().find(|e| e.name == name && e.stage == stage);
    let (Some(vs), Some(fs)) = (
        find(&r.vertex, naga::ShaderStage::Vertex),
        r.fragment.as_deref().and_then(|f| find(f, naga::ShaderStage::Fragment)),
    ) else {
        return;
    };
    for input in &fs.inputs {
        let problem = match vs.outputs.iter().find(|o| o.location == input.location) {
            None => format!("`{}` outputs nothing at location {}", vs.name, input.location),
            Some(o) if o.shape != input.shape => {
                format!("`{}` outputs {} there (`{}`)", vs.name, describe(o.shape), o.name)
            }
            Some(o) if o.interpolation != input.interpolation || o.sampling != input.sampling => format!(
                "`{}` outputs it with {:?} {:?} interpolation, the fragment stage reads {:?} {:?}",
                vs.name, o.interpolation, o.sampling, input.interpolation, input.sampling
            ),
            Some(_) => continue,
        };
        let (file, loc) = shader.place(input.offset);
        diags.push(Diagnostic::at(
            Code::StageInterfaceMismatch,
            file,
            Location { len: 1, ..loc },
            format!(
                "pipeline `{}`: fragment input `{}` at location {} ({}) does not match the vertex stage: {problem}",
                r.name,
                input.name,
                input.location,
                describe(input.shape)
            ),
        ));
    }
}
