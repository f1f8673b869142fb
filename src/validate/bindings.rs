//! The graph against its WGSL, both ways: every binding the graph provides must be declared by
//! the shader with the same kind, and every binding the shader declares must be provided.

use std::collections::BTreeMap;
use std::path::PathBuf;

use rustc_hash::FxHashMap;

use crate::desc::{
    Dimension, Dispatch, Filter, GraphDesc, Input, MaterialBinding, PassDesc, PipelineDesc, SampleType, Uniform,
    ViewDesc, ViewUse,
};
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::shader::{BindingKind, ShaderBinding, ShaderInfo};

use super::binding_kinds::kind_problem;
use super::buffers::{binding_problem, bytes_of, BufferBinding};
use super::params::check_params;
use super::Graph;

/// What the graph puts at one binding.
#[derive(Clone, Debug)]
pub(super) enum Provided {
    Frame,
    Object,
    /// A texture and the dimension its view is seen as (`None` where the view was refused).
    Texture(usize, Option<Dimension>),
    /// A storage texture and its view's dimension.
    Storage(usize, Option<Dimension>),
    Sampler(usize),
    Params,
    MaterialTexture(String),
    MaterialSampler(usize),
    MaterialFactors,
    SlotSampler(String),
    /// A graph buffer or a scene buffer.
    Buffer(BufferBinding),
}

/// A group and binding number.
type Slot = (u32, u32);

/// One pass and what it is checked against: its pipeline, that pipeline's shader (as its
/// entry points see it) and the buffers' sizes.
struct PassCx<'a> {
    parsed: &'a Parsed<GraphDesc>,
    graph: &'a Graph,
    buffer_bytes: &'a [Option<u64>],
    /// The pass's index.
    i: usize,
    pass: &'a PassDesc,
    /// The pipeline's index.
    pi: usize,
    pipeline: &'a PipelineDesc,
    shader: &'a ShaderInfo,
}

/// What a pass binds, gathered from its pipeline's uniforms and material and its inputs.
#[derive(Default)]
struct Bound {
    provided: Vec<(Slot, Provided, At)>,
    /// Bindings whose input names nothing: their own error, not missing as well.
    unresolved: Vec<Slot>,
    /// Whether an input binds a `Params` block.
    has_params: bool,
}

pub(super) fn check(
    parsed: &Parsed<GraphDesc>,
    graph: &Graph,
    shaders: &BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>>,
    scene: Option<&crate::scene::Scene>,
    diags: &mut Diagnostics,
) {
    let g = &parsed.value;
    let buffer_bytes = bytes_of(parsed, shaders, scene);
    // Each pipeline sees the bindings its own entry points use.
    let shader_of = |pi: usize| {
        let shader = shaders.get(&graph.shader_paths[pi]).and_then(|r| r.as_ref().ok())?;
        Some(shader.for_entries(&g.pipelines[pi].entry_points()))
    };
    for (pi, p) in g.pipelines.iter().enumerate() {
        let Some(shader) = shader_of(pi) else { continue };
        check_entry_points(parsed, graph, pi, p, &shader, diags);
    }

    // Reused by every pass: which binding is provided where.
    let mut seen: FxHashMap<Slot, At> = Default::default();
    for (i, pass) in g.passes.iter().enumerate() {
        let Some(&pi) = pass.pipeline().and_then(|n| graph.pipelines.get(n)) else { continue };
        let Some(shader) = shader_of(pi) else { continue };
        let cx = PassCx {
            parsed,
            graph,
            buffer_bytes: &buffer_bytes,
            i,
            pass,
            pi,
            pipeline: &g.pipelines[pi],
            shader: &shader,
        };
        check_pass(&cx, &mut seen, diags);
    }
}

/// Every entry point a pipeline names exists in its shader, at the stage it is named for.
fn check_entry_points(
    parsed: &Parsed<GraphDesc>,
    graph: &Graph,
    pi: usize,
    p: &PipelineDesc,
    shader: &ShaderInfo,
    diags: &mut Diagnostics,
) {
    let entries: Vec<(&str, naga::ShaderStage, String)> = match p {
        PipelineDesc::Render(r) => {
            let mut v = vec![(r.vertex.as_str(), naga::ShaderStage::Vertex, format!("pipelines[{pi}].vertex"))];
            if let Some(f) = &r.fragment {
                v.push((f.as_str(), naga::ShaderStage::Fragment, format!("pipelines[{pi}].fragment")));
            }
            v
        }
        PipelineDesc::Compute(c) => {
            vec![(c.entry.as_str(), naga::ShaderStage::Compute, format!("pipelines[{pi}].entry"))]
        }
    };
    for (name, stage, at) in entries {
        if !shader.entry_points.iter().any(|e| e.name == name && e.stage == stage) {
            let same_stage = shader.entry_points.iter().filter(|e| e.stage == stage).map(|e| e.name.as_str());
            let d = parsed.error(
                Code::MissingEntryPoint,
                &at,
                format!("`{}` has no {stage:?} entry point `{name}`", graph.shader_paths[pi].display()),
            );
            diags.push(match did_you_mean(name, same_stage) {
                Some(best) => d.with_help(format!("did you mean `{best}`?")),
                None => d,
            });
        }
    }
}

/// One pass against its shader: what it binds, then each binding provided, then each
/// binding declared, then its workgroup size.
fn check_pass(cx: &PassCx, seen: &mut FxHashMap<Slot, At>, diags: &mut Diagnostics) {
    let mut bound = Bound::default();
    uniform_bindings(cx, &mut bound, diags);
    material_bindings(cx, &mut bound);
    input_bindings(cx, &mut bound);
    check_params_bound(cx, bound.has_params, diags);

    seen.clear();
    for (slot, what, at) in &bound.provided {
        check_provided(cx, seen, *slot, what, *at, diags);
    }
    filtering_samplers(cx.parsed, cx.pass, cx.shader, &bound.provided, &cx.parsed.value, diags);
    check_declared_provided(cx, seen, &bound.unresolved, diags);
    check_workgroup_size(cx, diags);
}

/// The pipeline's `uniforms`: the frame's at group 0, the object's at group 1 (render
/// pipelines only: a compute pipeline draws no objects).
fn uniform_bindings(cx: &PassCx, bound: &mut Bound, diags: &mut Diagnostics) {
    for (j, u) in cx.pipeline.uniforms().iter().enumerate() {
        let at = At::Uniform(cx.pi, j);
        match (u, cx.pass) {
            (Uniform::Frame, _) => bound.provided.push(((0, 0), Provided::Frame, at)),
            (Uniform::Object, PassDesc::Render(_)) => bound.provided.push(((1, 0), Provided::Object, at)),
            (Uniform::Object, _) => {
                diags.push(cx.parsed.error(
                    Code::WrongUse,
                    &at.to_string(),
                    "compute pipelines draw no objects; `Object` uniforms are for render pipelines",
                ));
            }
        }
    }
}

/// A render pipeline's `material`: its textures, samplers and factors at group 1.
fn material_bindings(cx: &PassCx, bound: &mut Bound) {
    let PipelineDesc::Render(r) = cx.pipeline else { return };
    for (j, m) in r.material.iter().enumerate() {
        let at = At::Material(cx.pi, j);
        match m {
            MaterialBinding::Texture { binding, slot, .. } => {
                bound.provided.push(((1, *binding), Provided::MaterialTexture(slot.clone()), at))
            }
            MaterialBinding::Sampler { binding, sampler } => {
                if let Some(&s) = cx.graph.samplers.get(sampler) {
                    bound.provided.push(((1, *binding), Provided::MaterialSampler(s), at));
                }
            }
            MaterialBinding::Factors { binding } => bound.provided.push(((1, *binding), Provided::MaterialFactors, at)),
            MaterialBinding::TextureSampler { binding, slot } => {
                bound.provided.push(((1, *binding), Provided::SlotSampler(slot.clone()), at))
            }
        }
    }
}

/// The pass's `inputs` at group 0; an input naming nothing is noted as unresolved.
fn input_bindings(cx: &PassCx, bound: &mut Bound) {
    for (j, input) in cx.pass.inputs().iter().enumerate() {
        let at = At::Input(cx.i, j);
        if matches!(input, Input::Params { .. }) {
            bound.has_params = true;
        }
        match input_provides(cx, input) {
            Some(what) => bound.provided.push(((0, input.binding()), what, at)),
            // Naming nothing is its own error; the binding is not missing as well.
            None if !matches!(input, Input::When { .. }) => {
                bound.unresolved.push((0, input.binding()));
            }
            None => {}
        }
    }
}

/// What one input puts at its binding, where what it names exists.
fn input_provides(cx: &PassCx, input: &Input) -> Option<Provided> {
    let (g, graph) = (&cx.parsed.value, cx.graph);
    let buffer = |b: &String, f: fn(usize) -> BufferBinding| graph.buffers.get(b).map(|&b| Provided::Buffer(f(b)));
    match input {
        Input::Texture { texture, view, .. } => {
            graph.textures.get(texture).map(|&t| Provided::Texture(t, view_dimension(g, t, view, ViewUse::Sampled)))
        }
        Input::Storage { texture, view, .. } => {
            graph.textures.get(texture).map(|&t| Provided::Storage(t, view_dimension(g, t, view, ViewUse::Storage)))
        }
        Input::Previous { texture, .. } => {
            graph.textures.get(texture).map(|&t| Provided::Texture(t, Some(g.textures[t].whole_view().dimension)))
        }
        Input::Sampler { sampler, .. } => graph.samplers.get(sampler).map(|&s| Provided::Sampler(s)),
        Input::Params { .. } => Some(Provided::Params),
        Input::When { .. } => None,
        Input::StorageBuffer { buffer: b, .. } => buffer(b, BufferBinding::Read),
        Input::StorageBufferReadWrite { buffer: b, .. } => buffer(b, BufferBinding::ReadWrite),
        Input::UniformBuffer { buffer: b, .. } => buffer(b, BufferBinding::Uniform),
        Input::SceneObjects { .. } => Some(Provided::Buffer(BufferBinding::Objects)),
        Input::SceneBatches { .. } => Some(Provided::Buffer(BufferBinding::Batches)),
        Input::SceneInstances { .. } => Some(Provided::Buffer(BufferBinding::Instances)),
        Input::SceneLights { .. } => Some(Provided::Buffer(BufferBinding::Lights)),
        Input::PreviousBuffer { buffer: b, .. } => buffer(b, BufferBinding::Read),
    }
}

/// A pass with `params` binds a `Params` block to carry them.
fn check_params_bound(cx: &PassCx, has_params: bool, diags: &mut Diagnostics) {
    if !has_params && !cx.pass.params().is_empty() {
        diags.push(cx.parsed.error(
            Code::WrongUse,
            &format!("passes[{}].params", cx.i),
            format!("pass `{}` has params but binds no `Params(binding: N)` block for them", cx.pass.name()),
        ));
    }
}

/// One provided binding: bound once, declared by the shader, of the declared kind, and (for
/// a parameter block) with values that fit its members.
fn check_provided(
    cx: &PassCx,
    seen: &mut FxHashMap<Slot, At>,
    slot: Slot,
    what: &Provided,
    at: At,
    diags: &mut Diagnostics,
) {
    if let Some(first) = seen.insert(slot, at) {
        diags.push(
            cx.parsed
                .error(
                    Code::DuplicateName,
                    &at.to_string(),
                    format!("group {} binding {} is bound twice in pass `{}`", slot.0, slot.1, cx.pass.name()),
                )
                .with_note(format!("it is also bound by {first}")),
        );
        return;
    }
    let Some(decl) = cx.shader.bindings.get(&slot) else {
        diags.push(not_in_shader(cx, slot, what, at));
        return;
    };
    check_binding_kind(cx, slot, what, at, decl, diags);
    if let (Provided::Params, BindingKind::Uniform { members, type_name, .. }) = (what, &decl.kind) {
        check_params(cx.parsed, cx.i, cx.pass, members, type_name.as_deref().unwrap_or("?"), diags);
    }
}

/// The error for a binding the shader does not declare, noting what its group does declare.
fn not_in_shader(cx: &PassCx, slot: Slot, what: &Provided, at: At) -> Diagnostic {
    let shader = cx.shader;
    let declared: Vec<String> = shader
        .bindings
        .iter()
        .filter(|((gr, _), _)| *gr == slot.0)
        .map(|((_, b), d)| format!("{b} (`{}`)", d.name))
        .collect();
    let d = cx.parsed.error(
        Code::BindingNotInShader,
        &at.to_string(),
        format!(
            "pass `{}` binds {} at group {} binding {}, but `{}` declares nothing there",
            cx.pass.name(),
            describe(what, &cx.parsed.value),
            slot.0,
            slot.1,
            shader.source.path.display()
        ),
    );
    if declared.is_empty() {
        d.with_note(format!("the shader declares no bindings in group {}", slot.0))
    } else {
        d.with_note(format!("group {} of the shader declares bindings {}", slot.0, declared.join(", ")))
    }
}

/// What is provided fits the kind the shader declares (buffers also by size and layout).
fn check_binding_kind(cx: &PassCx, slot: Slot, what: &Provided, at: At, decl: &ShaderBinding, diags: &mut Diagnostics) {
    let g = &cx.parsed.value;
    let problem = match what {
        Provided::Buffer(b) => binding_problem(*b, cx.buffer_bytes, &decl.kind),
        _ => kind_problem(what, &decl.kind, g),
    };
    let Some((code, problem)) = problem else { return };
    diags.push(
        cx.parsed
            .error(
                code,
                &at.to_string(),
                format!(
                    "pass `{}` binds {} at group {} binding {}, but `{}` declares `{}` there as {}",
                    cx.pass.name(),
                    describe(what, g),
                    slot.0,
                    slot.1,
                    cx.shader.source.path.display(),
                    decl.name,
                    decl.kind.describe()
                ),
            )
            .with_help(problem),
    );
}

/// Every binding the shader declares is provided by the pass (located in the shader, with a
/// hint at what would provide it).
fn check_declared_provided(cx: &PassCx, seen: &FxHashMap<Slot, At>, unresolved: &[Slot], diags: &mut Diagnostics) {
    let shader = cx.shader;
    for (slot, decl) in &shader.bindings {
        if seen.contains_key(slot) || unresolved.contains(slot) {
            continue;
        }
        let hint = match slot {
            (0, 0) => "add `Frame` to the pipeline's `uniforms`".to_string(),
            (1, 0) => "add `Object` to the pipeline's `uniforms`".to_string(),
            (1, b) => format!("add a `Texture(binding: {b}, slot: ...)` or `Sampler(binding: {b}, sampler: ...)` to the pipeline's `material`"),
            (0, b) => format!("add an input with `binding: {b}` to the pass"),
            (g, _) => format!("tidegraph binds groups 0 (pass) and 1 (object) only, not group {g}"),
        };
        let (file, at) = shader.place(decl.offset);
        diags.push(
            Diagnostic::at(
                Code::BindingNotProvided,
                file,
                at,
                format!(
                    "`{}` (group {}, binding {}) is declared here as {}, but pass `{}` in `{}` provides nothing there",
                    decl.name,
                    slot.0,
                    slot.1,
                    decl.kind.describe(),
                    cx.pass.name(),
                    cx.graph.path.display()
                ),
            )
            .with_note(hint),
        );
    }
}

/// A compute pass that covers a size assumes the workgroup size its entry point declares.
fn check_workgroup_size(cx: &PassCx, diags: &mut Diagnostics) {
    let (PassDesc::Compute(c), PipelineDesc::Compute(cp)) = (cx.pass, cx.pipeline) else { return };
    let Dispatch::Cover { workgroup, .. } = &c.dispatch else { return };
    let Some(e) = cx.shader.entry_points.iter().find(|e| e.name == cp.entry) else { return };
    if e.workgroup_size[0] != workgroup.0 || e.workgroup_size[1] != workgroup.1 {
        diags.push(cx.parsed.error(
            Code::BadValue,
            &format!("passes[{}].dispatch.workgroup", cx.i),
            format!(
                "the dispatch assumes workgroups of {}x{}, but `{}` declares @workgroup_size({}, {}, {})",
                workgroup.0, workgroup.1, cp.entry, e.workgroup_size[0], e.workgroup_size[1], e.workgroup_size[2]
            ),
        ));
    }
}

/// Where a provided binding was written, made a path (`passes[3].inputs[1]`) only when a
/// message needs it: most passes have none.
#[derive(Clone, Copy, Debug)]
enum At {
    Uniform(usize, usize),
    Material(usize, usize),
    Input(usize, usize),
}

impl std::fmt::Display for At {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            At::Uniform(p, j) => write!(f, "pipelines[{p}].uniforms[{j}]"),
            At::Material(p, j) => write!(f, "pipelines[{p}].material[{j}]"),
            At::Input(i, j) => write!(f, "passes[{i}].inputs[{j}]"),
        }
    }
}

/// A filtering sampler must not sample a texture that cannot be filtered (R32Float,
/// Rgba32Float): found from the shader's sampling calls, located at the sampler's input.
fn filtering_samplers(
    parsed: &Parsed<GraphDesc>,
    pass: &PassDesc,
    shader: &ShaderInfo,
    provided: &[((u32, u32), Provided, At)],
    g: &GraphDesc,
    diags: &mut Diagnostics,
) {
    let at = |slot: (u32, u32)| provided.iter().find(|p| p.0 == slot);
    for &(ts, ss) in &shader.sampled_with {
        let (Some((_, Provided::Texture(t, _), _)), Some((_, Provided::Sampler(s), sampler_at))) = (at(ts), at(ss))
        else {
            continue;
        };
        let (tex, sampler) = (&g.textures[*t], &g.samplers[*s]);
        if tex.format.sample_type() == SampleType::Unfilterable
            && sampler.filter == Filter::Linear
            && sampler.compare.is_none()
        {
            diags.push(
                parsed
                    .error(
                        Code::FilteringSampler,
                        &sampler_at.to_string(),
                        format!(
                            "pass `{}` samples texture `{}` ({:?}) with filtering sampler `{}`, but {:?} cannot be filtered",
                            pass.name(),
                            tex.name,
                            tex.format,
                            sampler.name,
                            tex.format
                        ),
                    )
                    .with_help("give the sampler `filter: Nearest`, or read the texture with `textureLoad`"),
            );
        }
    }
}

fn describe(what: &Provided, g: &GraphDesc) -> String {
    match what {
        Provided::Frame => "the frame uniforms (TgFrame)".into(),
        Provided::Object => "the object uniforms (TgObject)".into(),
        Provided::Texture(t, d) => {
            format!("texture `{}` ({:?}{})", g.textures[*t].name, g.textures[*t].format, dim_note(*d))
        }
        Provided::Storage(t, d) => {
            format!("storage texture `{}` ({:?}{})", g.textures[*t].name, g.textures[*t].format, dim_note(*d))
        }
        Provided::Sampler(s) | Provided::MaterialSampler(s) => format!("sampler `{}`", g.samplers[*s].name),
        Provided::Params => "its parameter block".into(),
        Provided::MaterialTexture(slot) => format!("the material's `{slot}` texture"),
        Provided::MaterialFactors => "the material factors (TgMaterial)".into(),
        Provided::SlotSampler(slot) => format!("the sampler of the material's `{slot}` texture"),
        Provided::Buffer(b) => super::buffers::describe(*b, g),
    }
}

/// The dimension a view is seen as, where its description resolves (errors are reported
/// where the graph is built).
fn view_dimension(g: &GraphDesc, t: usize, view: &ViewDesc, usage: ViewUse) -> Option<Dimension> {
    view.resolve(&g.textures[t], usage).ok().map(|v| v.dimension)
}

fn dim_note(d: Option<Dimension>) -> String {
    match d {
        Some(Dimension::D2) | None => String::new(),
        Some(d) => format!(", a {d:?} view"),
    }
}
