//! The graph against its WGSL, both ways: every binding the graph provides must be declared by
//! the shader with the same kind, and every binding the shader declares must be provided.

use std::collections::BTreeMap;
use std::path::PathBuf;

use naga::ScalarKind;

use crate::desc::{
    Dimension, Dispatch, Filter, GraphDesc, Input, MaterialBinding, ParamValue, PassDesc, PipelineDesc, SampleType,
    Uniform, ViewDesc, ViewUse,
};
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::shader::{BindingKind, Member, SampleKind, ShaderInfo};

use super::buffers::{binding_problem, bytes_of, BufferBinding};
use super::Graph;

/// What the graph puts at one binding.
#[derive(Clone, Debug)]
enum Provided {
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

    // Reused by every pass: which binding is provided where.
    let mut seen: rustc_hash::FxHashMap<(u32, u32), At> = Default::default();
    for (i, pass) in g.passes.iter().enumerate() {
        let Some(&pi) = pass.pipeline().and_then(|n| graph.pipelines.get(n)) else { continue };
        let Some(shader) = shader_of(pi) else { continue };
        let pipeline = &g.pipelines[pi];
        let mut provided: Vec<((u32, u32), Provided, At)> = Vec::new();
        let mut unresolved: Vec<(u32, u32)> = Vec::new();
        for (j, u) in pipeline.uniforms().iter().enumerate() {
            let at = At::Uniform(pi, j);
            match (u, pass) {
                (Uniform::Frame, _) => provided.push(((0, 0), Provided::Frame, at)),
                (Uniform::Object, PassDesc::Render(_)) => provided.push(((1, 0), Provided::Object, at)),
                (Uniform::Object, _) => {
                    diags.push(parsed.error(
                        Code::WrongUse,
                        &at.to_string(),
                        "compute pipelines draw no objects; `Object` uniforms are for render pipelines",
                    ));
                }
            }
        }
        if let PipelineDesc::Render(r) = pipeline {
            for (j, m) in r.material.iter().enumerate() {
                let at = At::Material(pi, j);
                match m {
                    MaterialBinding::Texture { binding, slot, .. } => {
                        provided.push(((1, *binding), Provided::MaterialTexture(slot.clone()), at))
                    }
                    MaterialBinding::Sampler { binding, sampler } => {
                        if let Some(&s) = graph.samplers.get(sampler) {
                            provided.push(((1, *binding), Provided::MaterialSampler(s), at));
                        }
                    }
                    MaterialBinding::Factors { binding } => {
                        provided.push(((1, *binding), Provided::MaterialFactors, at))
                    }
                    MaterialBinding::TextureSampler { binding, slot } => {
                        provided.push(((1, *binding), Provided::SlotSampler(slot.clone()), at))
                    }
                }
            }
        }
        let mut has_params = false;
        for (j, input) in pass.inputs().iter().enumerate() {
            let at = At::Input(i, j);
            let what = match input {
                Input::Texture { texture, view, .. } => graph
                    .textures
                    .get(texture)
                    .map(|&t| Provided::Texture(t, view_dimension(g, t, view, ViewUse::Sampled))),
                Input::Storage { texture, view, .. } => graph
                    .textures
                    .get(texture)
                    .map(|&t| Provided::Storage(t, view_dimension(g, t, view, ViewUse::Storage))),
                Input::Previous { texture, .. } => graph
                    .textures
                    .get(texture)
                    .map(|&t| Provided::Texture(t, Some(g.textures[t].whole_view().dimension))),
                Input::Sampler { sampler, .. } => graph.samplers.get(sampler).map(|&s| Provided::Sampler(s)),
                Input::Params { .. } => {
                    has_params = true;
                    Some(Provided::Params)
                }
                Input::When { .. } => None,
                Input::StorageBuffer { buffer, .. } => {
                    graph.buffers.get(buffer).map(|&b| Provided::Buffer(BufferBinding::Read(b)))
                }
                Input::StorageBufferReadWrite { buffer, .. } => {
                    graph.buffers.get(buffer).map(|&b| Provided::Buffer(BufferBinding::ReadWrite(b)))
                }
                Input::UniformBuffer { buffer, .. } => {
                    graph.buffers.get(buffer).map(|&b| Provided::Buffer(BufferBinding::Uniform(b)))
                }
                Input::SceneObjects { .. } => Some(Provided::Buffer(BufferBinding::Objects)),
                Input::SceneBatches { .. } => Some(Provided::Buffer(BufferBinding::Batches)),
                Input::SceneInstances { .. } => Some(Provided::Buffer(BufferBinding::Instances)),
                Input::SceneLights { .. } => Some(Provided::Buffer(BufferBinding::Lights)),
                Input::PreviousBuffer { buffer, .. } => {
                    graph.buffers.get(buffer).map(|&b| Provided::Buffer(BufferBinding::Read(b)))
                }
            };
            match what {
                Some(what) => provided.push(((0, input.binding()), what, at)),
                // Naming nothing is its own error; the binding is not missing as well.
                None if !matches!(input, Input::When { .. }) => {
                    unresolved.push((0, input.binding()));
                }
                None => {}
            }
        }
        if !has_params && !pass.params().is_empty() {
            diags.push(parsed.error(
                Code::WrongUse,
                &format!("passes[{i}].params"),
                format!("pass `{}` has params but binds no `Params(binding: N)` block for them", pass.name()),
            ));
        }

        seen.clear();
        for (slot, what, at) in &provided {
            let here = || at.to_string();
            if let Some(first) = seen.insert(*slot, *at) {
                diags.push(
                    parsed
                        .error(
                            Code::DuplicateName,
                            &here(),
                            format!("group {} binding {} is bound twice in pass `{}`", slot.0, slot.1, pass.name()),
                        )
                        .with_note(format!("it is also bound by {first}")),
                );
                continue;
            }
            let Some(decl) = shader.bindings.get(slot) else {
                let declared: Vec<String> = shader
                    .bindings
                    .iter()
                    .filter(|((gr, _), _)| *gr == slot.0)
                    .map(|((_, b), d)| format!("{b} (`{}`)", d.name))
                    .collect();
                let d = parsed.error(
                    Code::BindingNotInShader,
                    &here(),
                    format!(
                        "pass `{}` binds {} at group {} binding {}, but `{}` declares nothing there",
                        pass.name(),
                        describe(what, g),
                        slot.0,
                        slot.1,
                        shader.source.path.display()
                    ),
                );
                diags.push(if declared.is_empty() {
                    d.with_note(format!("the shader declares no bindings in group {}", slot.0))
                } else {
                    d.with_note(format!("group {} of the shader declares bindings {}", slot.0, declared.join(", ")))
                });
                continue;
            };
            let problem = match what {
                Provided::Buffer(b) => binding_problem(*b, &buffer_bytes, &decl.kind),
                _ => kind_problem(what, &decl.kind, g),
            };
            if let Some((code, problem)) = problem {
                diags.push(
                    parsed
                        .error(
                            code,
                            &here(),
                            format!(
                                "pass `{}` binds {} at group {} binding {}, but `{}` declares `{}` there as {}",
                                pass.name(),
                                describe(what, g),
                                slot.0,
                                slot.1,
                                shader.source.path.display(),
                                decl.name,
                                decl.kind.describe()
                            ),
                        )
                        .with_help(problem),
                );
            }
            if let (Provided::Params, BindingKind::Uniform { members, type_name, .. }) = (what, &decl.kind) {
                check_params(parsed, i, pass, members, type_name.as_deref().unwrap_or("?"), diags);
            }
        }
        filtering_samplers(parsed, pass, &shader, &provided, g, diags);
        for (slot, decl) in &shader.bindings {
            if !seen.contains_key(slot) && !unresolved.contains(slot) {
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
                            pass.name(),
                            graph.path.display()
                        ),
                    )
                    .with_note(hint),
                );
            }
        }
        if let (PassDesc::Compute(c), PipelineDesc::Compute(cp)) = (pass, pipeline) {
            if let Dispatch::Cover { workgroup, .. } = &c.dispatch {
                if let Some(e) = shader.entry_points.iter().find(|e| e.name == cp.entry) {
                    if e.workgroup_size[0] != workgroup.0 || e.workgroup_size[1] != workgroup.1 {
                        diags.push(parsed.error(
                            Code::BadValue,
                            &format!("passes[{i}].dispatch.workgroup"),
                            format!(
                                "the dispatch assumes workgroups of {}x{}, but `{}` declares @workgroup_size({}, {}, {})",
                                workgroup.0, workgroup.1, cp.entry, e.workgroup_size[0], e.workgroup_size[1], e.workgroup_size[2]
                            ),
                        ));
                    }
                }
            }
        }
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

/// Why a provided resource does not fit the declaration, if it does not.
fn kind_problem(what: &Provided, kind: &BindingKind, g: &GraphDesc) -> Option<(Code, String)> {
    use BindingKind as K;
    let kind_err = |s: String| Some((Code::BindingKindMismatch, s));
    match (what, kind) {
        (Provided::Frame, K::Uniform { type_name, .. }) if type_name.as_deref() == Some("TgFrame") => None,
        (Provided::Frame, _) => kind_err("declare it `var<uniform> frame: TgFrame`".into()),
        (Provided::Object, K::Uniform { type_name, .. }) if type_name.as_deref() == Some("TgObject") => None,
        (Provided::Object, _) => kind_err("declare it `var<uniform> object: TgObject`".into()),
        (Provided::Texture(t, view), K::Texture { sample, multisampled, dim, arrayed }) => {
            let tex = &g.textures[*t];
            let want = match tex.format.sample_type() {
                SampleType::Depth => SampleKind::Depth,
                SampleType::Uint => SampleKind::Uint,
                SampleType::Sint => SampleKind::Sint,
                SampleType::Filterable | SampleType::Unfilterable => SampleKind::Float,
            };
            let ms = tex.samples > 1;
            let declared = wgsl_dimension(*dim, *arrayed);
            if let Some(view) = view.filter(|v| Some(*v) != declared) {
                Some((
                    Code::ViewDimensionMismatch,
                    format!(
                        "the view is {view:?}: declare it `{}`, or bind a view of the declared dimension with `view: (dimension: ..)`",
                        texture_type(view, want)
                    ),
                ))
            } else if *sample != want || *multisampled != ms {
                let decl = match (want, ms) {
                    (SampleKind::Depth, true) => "texture_depth_multisampled_2d".to_string(),
                    (w, true) => format!("texture_multisampled_2d<{}>", scalar_name(w)),
                    (w, false) => texture_type(view.unwrap_or(Dimension::D2), w),
                };
                if *sample != want {
                    let words = sample_words(want);
                    Some((
                        Code::SampleTypeMismatch,
                        format!("{:?} samples as {words}: declare it `{decl}`", tex.format),
                    ))
                } else {
                    kind_err(format!("declare it `{decl}`"))
                }
            } else {
                None
            }
        }
        (Provided::Texture(..), _) => kind_err("declare a texture there".into()),
        (Provided::Storage(t, view), K::StorageTexture { format, access, dim, arrayed }) => {
            let tex = &g.textures[*t];
            let declared = wgsl_dimension(*dim, *arrayed);
            let Some(want) = tex.format.storage_format() else {
                return Some((Code::StorageMismatch, format!("{:?} cannot be a storage texture", tex.format)));
            };
            let read_write = access.contains(naga::StorageAccess::LOAD | naga::StorageAccess::STORE);
            if let Some(view) = view.filter(|v| Some(*v) != declared) {
                Some((
                    Code::ViewDimensionMismatch,
                    format!("the view is {view:?}: declare it `{}<{}, write>`", storage_type(view), storage_name(want)),
                ))
            } else if want != *format {
                Some((
                    Code::StorageMismatch,
                    format!(
                        "declare it `{}<{}, write>`",
                        storage_type(view.unwrap_or(Dimension::D2)),
                        storage_name(want)
                    ),
                ))
            } else if !access.contains(naga::StorageAccess::STORE) {
                Some((Code::StorageMismatch, "a `Storage` input is written: declare it `write` or `read_write`".into()))
            } else if read_write
                && !matches!(
                    want,
                    naga::StorageFormat::R32Float | naga::StorageFormat::R32Uint | naga::StorageFormat::R32Sint
                )
            {
                Some((
                    Code::StorageMismatch,
                    format!(
                        "WebGPU allows `read_write` storage only for r32float, r32uint and r32sint, not {}",
                        storage_name(want)
                    ),
                ))
            } else {
                None
            }
        }
        (Provided::Storage(..), _) => kind_err("declare a `texture_storage_2d` there".into()),
        (Provided::Sampler(s) | Provided::MaterialSampler(s), K::Sampler { comparison }) => {
            let cmp = g.samplers[*s].compare.is_some();
            if cmp == *comparison {
                None
            } else if cmp {
                kind_err("the graph's sampler compares: declare it `sampler_comparison`".into())
            } else {
                kind_err("the graph's sampler does not compare: declare it `sampler`".into())
            }
        }
        (Provided::Sampler(_) | Provided::MaterialSampler(_), _) => kind_err("declare a `sampler` there".into()),
        (Provided::Params, K::Uniform { type_name, .. })
            if !matches!(type_name.as_deref(), Some("TgFrame") | Some("TgObject")) =>
        {
            None
        }
        (Provided::Params, _) => kind_err("declare a `var<uniform>` of your own parameter struct".into()),
        (Provided::MaterialTexture(_), K::Texture { sample: SampleKind::Float, multisampled: false, .. }) => None,
        (Provided::MaterialTexture(_), _) => kind_err("declare it `texture_2d<f32>`".into()),
        (Provided::MaterialFactors, K::Uniform { type_name, .. }) if type_name.as_deref() == Some("TgMaterial") => None,
        (Provided::MaterialFactors, _) => kind_err("declare it `var<uniform> material: TgMaterial`".into()),
        (Provided::SlotSampler(_), K::Sampler { comparison: false }) => None,
        (Provided::SlotSampler(_), _) => kind_err("declare it `sampler`".into()),
        // Checked by `buffers::binding_problem`, which knows the buffers' sizes.
        (Provided::Buffer(_), _) => None,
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

/// A WGSL declaration's dimension.
fn wgsl_dimension(dim: naga::ImageDimension, arrayed: bool) -> Option<Dimension> {
    use naga::ImageDimension as I;
    Some(match (dim, arrayed) {
        (I::D2, false) => Dimension::D2,
        (I::D2, true) => Dimension::D2Array,
        (I::Cube, false) => Dimension::Cube,
        (I::Cube, true) => Dimension::CubeArray,
        (I::D3, _) => Dimension::D3,
        (I::D1, _) => return None,
    })
}

fn scalar_name(k: SampleKind) -> &'static str {
    match k {
        SampleKind::Uint => "u32",
        SampleKind::Sint => "i32",
        _ => "f32",
    }
}

fn sample_words(k: SampleKind) -> &'static str {
    match k {
        SampleKind::Float => "floats",
        SampleKind::Uint => "unsigned integers",
        SampleKind::Sint => "signed integers",
        SampleKind::Depth => "depth",
    }
}

/// The WGSL type of a sampled texture of a view dimension.
fn texture_type(d: Dimension, sample: SampleKind) -> String {
    let base = match d {
        Dimension::D2 => "2d",
        Dimension::D2Array => "2d_array",
        Dimension::Cube => "cube",
        Dimension::CubeArray => "cube_array",
        Dimension::D3 => "3d",
    };
    match sample {
        SampleKind::Depth => format!("texture_depth_{base}"),
        SampleKind::Float => format!("texture_{base}<f32>"),
        SampleKind::Sint => format!("texture_{base}<i32>"),
        SampleKind::Uint => format!("texture_{base}<u32>"),
    }
}

/// The WGSL type of a storage texture of a view dimension.
fn storage_type(d: Dimension) -> &'static str {
    match d {
        Dimension::D2Array => "texture_storage_2d_array",
        Dimension::D3 => "texture_storage_3d",
        _ => "texture_storage_2d",
    }
}

fn storage_name(f: naga::StorageFormat) -> &'static str {
    match f {
        naga::StorageFormat::Rgba8Unorm => "rgba8unorm",
        naga::StorageFormat::Rgba16Float => "rgba16float",
        naga::StorageFormat::R32Float => "r32float",
        naga::StorageFormat::Rgba32Float => "rgba32float",
        naga::StorageFormat::R32Uint => "r32uint",
        naga::StorageFormat::Rg32Uint => "rg32uint",
        naga::StorageFormat::Rgba32Uint => "rgba32uint",
        naga::StorageFormat::R32Sint => "r32sint",
        naga::StorageFormat::Rgba16Uint => "rgba16uint",
        _ => "?",
    }
}

fn check_params(
    parsed: &Parsed<GraphDesc>,
    i: usize,
    pass: &PassDesc,
    members: &[Member],
    type_name: &str,
    diags: &mut Diagnostics,
) {
    let params = pass.params();
    for m in members {
        let Some(value) = params.get(&m.name) else {
            let d = parsed.error(
                Code::ParamMismatch,
                &format!("passes[{i}].params"),
                format!("`{type_name}` has a member `{}` but pass `{}` gives it no value", m.name, pass.name()),
            );
            diags.push(match did_you_mean(&m.name, params.keys().map(String::as_str)) {
                Some(best) => d.with_help(format!("did you mean to name `{best}` `{}`?", m.name)),
                None => d,
            });
            continue;
        };
        let at = format!("passes[{i}].params.{}", m.name);
        let problem = match (m.shape, value) {
            (None, _) => Some("only scalars and vectors can be parameters".to_string()),
            (Some((ScalarKind::Uint | ScalarKind::Sint, 1)), ParamValue::Bool(_)) => None,
            (Some((ScalarKind::Float, 1)), ParamValue::Number(_)) => None,
            (Some((ScalarKind::Uint, 1)), ParamValue::Number(n))
                if n.fract() == 0.0 && *n >= 0.0 && *n <= u32::MAX as f64 =>
            {
                None
            }
            (Some((ScalarKind::Sint, 1)), ParamValue::Number(n)) if n.fract() == 0.0 && n.abs() <= i32::MAX as f64 => {
                None
            }
            (Some((ScalarKind::Float, n)), ParamValue::Vector(v)) if v.len() == n as usize => None,
            (Some((kind, n)), _) => Some(format!("the shader expects {}", shape_name(kind, n))),
        };
        if let Some(p) = problem {
            diags.push(parsed.error(
                Code::ParamMismatch,
                &at,
                format!("parameter `{}` does not fit `{type_name}.{}`: {p}", m.name, m.name),
            ));
        }
    }
    for name in params.keys() {
        if !members.iter().any(|m| &m.name == name) {
            let d = parsed.error(
                Code::ParamMismatch,
                &format!("passes[{i}].params.{name}@"),
                format!("parameter `{name}` is not a member of the shader's `{type_name}`"),
            );
            diags.push(match did_you_mean(name, members.iter().map(|m| m.name.as_str())) {
                Some(best) => d.with_help(format!("did you mean `{best}`?")),
                None => d,
            });
        }
    }
}

fn shape_name(kind: ScalarKind, n: u8) -> String {
    let s = match kind {
        ScalarKind::Float => "f32",
        ScalarKind::Uint => "u32",
        ScalarKind::Sint => "i32",
        _ => "a scalar",
    };
    if n == 1 {
        format!("a {s} (a number{})", if kind == ScalarKind::Float { "" } else { " or true/false" })
    } else {
        format!("a vec{n}<{s}> (a tuple of {n} numbers)")
    }
}
