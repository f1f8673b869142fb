//! Buffers: names, their place in the schedule, their sizes and bindings against the WGSL
//! (the checks of sizes, limits, indirect arguments and initial contents are in
//! `buffer_checks.rs`).
//!
//! Buffers are scheduled as resources after the textures (resource `textures + b`), by the
//! same rules: a reader follows the writers, read-write passes are loads that other edges
//! or `after` must order. Every buffer has defined contents at the start of a frame (its
//! `init`, zero by default), so a read-write pass needs no clearing pass before it.

use std::collections::BTreeMap;
use std::path::PathBuf;

use smallvec::SmallVec;

use super::{Graph, Names};
use crate::buffers::{buffer_bytes, struct_size};
use crate::desc::{BufferInit, BufferKind, Dispatch, Draw, GraphDesc, Input, PassDesc};
use crate::diag::{Code, Diagnostics};
use crate::layouts::{BATCH_BYTES, INSTANCE_BYTES, LIGHT_BYTES};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::plan::{PassNode, Residency, TextureNode, Use, WriteMode};
use crate::scene::Scene;
use crate::shader::{BindingKind, ShaderInfo};

/// The buffers one pass reads and writes (read-write bindings are writes).
#[derive(Clone, Debug, Default)]
pub struct BufferUses {
    /// Buffers read: read-only storage, uniform, indirect arguments.
    pub reads: SmallVec<[usize; 2]>,
    /// Buffers read and written.
    pub writes: SmallVec<[usize; 2]>,
}

/// How a pass binds a buffer, for the checks against the WGSL.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum BufferBinding {
    Read(usize),
    ReadWrite(usize),
    Uniform(usize),
    Objects,
    Batches,
    Instances,
    Lights,
}

/// Buffer names, and what every pass reads and writes of them.
pub(super) fn resolve(
    parsed: &Parsed<GraphDesc>,
    diags: &mut Diagnostics,
) -> (Names, Vec<TextureNode>, Vec<BufferUses>) {
    let g = &parsed.value;
    let names = buffer_table(parsed, diags);
    let uses: Vec<BufferUses> =
        g.passes.iter().enumerate().map(|(i, pass)| pass_uses(parsed, &names, i, pass, diags)).collect();
    let nodes = buffer_nodes(g, &uses);
    (names, nodes, uses)
}

/// Buffer name to index, reporting duplicates at the later one.
fn buffer_table(parsed: &Parsed<GraphDesc>, diags: &mut Diagnostics) -> Names {
    let g = &parsed.value;
    let mut names = Names::with_capacity(g.buffers.len());
    for (i, b) in g.buffers.iter().enumerate() {
        if let Some(first) = names.push(&b.name) {
            diags.push(
                parsed
                    .error(
                        Code::DuplicateName,
                        &format!("buffers[{i}].name"),
                        format!("`{}` is defined twice in `buffers`", b.name),
                    )
                    .with_note(format!("the first definition is buffers[{first}]")),
            );
        }
    }
    names
}

/// The index of buffer `name`, or an unknown-name error at `at()` suggesting the nearest.
fn find_buffer(
    parsed: &Parsed<GraphDesc>,
    names: &Names,
    diags: &mut Diagnostics,
    name: &str,
    at: &dyn Fn() -> String,
) -> Option<usize> {
    let found = names.get(name).copied();
    if found.is_none() {
        let d = parsed.error(Code::UnknownName, &at(), format!("unknown buffer `{name}`"));
        diags.push(match did_you_mean(name, names.keys()) {
            Some(best) => d.with_help(format!("did you mean `{best}`?")),
            None if names.is_empty() => d.with_help("the graph declares no buffers"),
            None => d,
        });
    }
    found
}

/// The buffers pass `i` reads and writes: through its inputs, its indirect arguments, and
/// (a copy) its ends.
fn pass_uses(
    parsed: &Parsed<GraphDesc>,
    names: &Names,
    i: usize,
    pass: &PassDesc,
    diags: &mut Diagnostics,
) -> BufferUses {
    let find =
        |diags: &mut Diagnostics, name: &str, at: &dyn Fn() -> String| find_buffer(parsed, names, diags, name, at);
    let mut u = BufferUses::default();
    for (j, input) in pass.inputs().iter().enumerate() {
        let at = || format!("passes[{i}].inputs[{j}].buffer");
        match input {
            Input::StorageBuffer { buffer, .. } | Input::UniformBuffer { buffer, .. } => {
                u.reads.extend(find(diags, buffer, &at));
            }
            Input::StorageBufferReadWrite { buffer, .. } => u.writes.extend(find(diags, buffer, &at)),
            // Last frame's copy: it orders nothing this frame.
            Input::PreviousBuffer { buffer, .. } => {
                find(diags, buffer, &at);
            }
            _ => {}
        }
    }
    let indirect = match pass {
        PassDesc::Render(r) => match &r.draw {
            Draw::Indirect { buffer, .. } => Some((buffer, "draw.buffer")),
            _ => None,
        },
        PassDesc::Compute(c) => match &c.dispatch {
            Dispatch::Indirect { buffer, .. } => Some((buffer, "dispatch.buffer")),
            _ => None,
        },
        PassDesc::Copy(_) | PassDesc::GenerateMips(_) => None,
    };
    if let Some((buffer, field)) = indirect {
        u.reads.extend(find(diags, buffer, &|| format!("passes[{i}].{field}")));
    }
    // A copy reads its source buffer and writes its destination's bytes (keeping the rest).
    if let PassDesc::Copy(c) = pass {
        if let Some(b) = c.from.buffer() {
            u.reads.extend(find(diags, b, &|| format!("passes[{i}].from.buffer")));
        }
        if let Some(b) = c.to.buffer() {
            u.writes.extend(find(diags, b, &|| format!("passes[{i}].to.buffer")));
        }
    }
    u
}

/// Each buffer's residency for the scheduler. A file's contents that no pass writes are
/// read-only data, as an image is.
fn buffer_nodes(g: &GraphDesc, uses: &[BufferUses]) -> Vec<TextureNode> {
    (0..g.buffers.len())
        .map(|b| {
            let written = uses.iter().any(|u| u.writes.contains(&b));
            let data = matches!(g.buffers[b].init, BufferInit::File(_)) && !written;
            let residency = match g.buffers[b].kind {
                BufferKind::History => Residency::HistoryBuffer,
                _ if data => Residency::Image,
                BufferKind::Persistent => Residency::Persistent,
                BufferKind::Transient => Residency::Initialized,
            };
            TextureNode { residency }
        })
        .collect()
}

/// The scheduler's view of textures and buffers together: buffer `b` is resource
/// `textures + b`, and a read-write binding is a load (it keeps what was there).
pub(super) fn merged(graph: &Graph) -> (Vec<TextureNode>, Vec<PassNode>) {
    let n = graph.texture_nodes.len();
    let mut nodes = graph.texture_nodes.clone();
    nodes.extend_from_slice(&graph.buffer_nodes);
    let passes = graph
        .pass_nodes
        .iter()
        .zip(&graph.buffer_uses)
        .map(|(p, u)| {
            let mut p = p.clone();
            p.reads.extend(u.reads.iter().map(|&b| Use::from(n + b)));
            p.writes.extend(u.writes.iter().map(|&b| (Use::from(n + b), WriteMode::Load)));
            p
        })
        .collect();
    (nodes, passes)
}

/// Every buffer's bytes (`None` where its struct is unknown).
pub(super) fn bytes_of(
    parsed: &Parsed<GraphDesc>,
    shaders: &BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>>,
    scene: Option<&Scene>,
) -> Vec<Option<u64>> {
    let loaded = || shaders.values().filter_map(|s| s.as_ref().ok());
    let (objects, lights) = scene.map_or((0, 0), |s| (s.objects.len() as u64, s.lights.len() as u64));
    parsed.value.buffers.iter().map(|d| buffer_bytes(d, |s| struct_size(loaded(), s), objects, lights)).collect()
}

/// What the pass binds, for messages.
pub(super) fn describe(what: BufferBinding, g: &GraphDesc) -> String {
    match what {
        BufferBinding::Read(b) => format!("buffer `{}` for reading", g.buffers[b].name),
        BufferBinding::ReadWrite(b) => format!("buffer `{}` for reading and writing", g.buffers[b].name),
        BufferBinding::Uniform(b) => format!("buffer `{}` as uniforms", g.buffers[b].name),
        BufferBinding::Objects => "the scene's objects (array<TgInstance>)".into(),
        BufferBinding::Batches => "the scene's batches (array<TgBatch>)".into(),
        BufferBinding::Instances => "the drawn objects' indices (array<u32>)".into(),
        BufferBinding::Lights => "the scene's lights (array<TgLight>)".into(),
    }
}

/// Why a buffer binding does not fit the declaration: access, address space, size.
pub(super) fn binding_problem(
    what: BufferBinding,
    bytes: &[Option<u64>],
    decl: &BindingKind,
) -> Option<(Code, String)> {
    let limits = wgpu::Limits::default();
    let (size, stride, read_write, uniform) = match decl {
        BindingKind::StorageBuffer { size, stride, read_write, .. } => {
            (u64::from(*size), u64::from(*stride), *read_write, false)
        }
        BindingKind::Uniform { size, .. } => (u64::from(*size), 0, false, true),
        _ => {
            return Some((Code::BindingKindMismatch, "declare a `var<storage>` or `var<uniform>` buffer there".into()))
        }
    };
    let builtin = |each: u64, ty: &str| {
        if uniform || read_write || stride != each || size != 0 {
            Some((Code::BufferAccess, format!("declare it `var<storage, read> name: array<{ty}>`")))
        } else {
            None
        }
    };
    let b = match what {
        BufferBinding::Objects => return builtin(INSTANCE_BYTES, "TgInstance"),
        BufferBinding::Batches => return builtin(BATCH_BYTES, "TgBatch"),
        BufferBinding::Instances => return builtin(4, "u32"),
        BufferBinding::Lights => return builtin(LIGHT_BYTES, "TgLight"),
        BufferBinding::Read(b) | BufferBinding::ReadWrite(b) | BufferBinding::Uniform(b) => b,
    };
    let access = match (what, uniform, read_write) {
        (BufferBinding::Uniform(_), false, _) => Some("the graph binds it as `UniformBuffer`: declare it `var<uniform>`, or bind it as `StorageBuffer`"),
        (BufferBinding::Read(_) | BufferBinding::ReadWrite(_), true, _) => Some("the WGSL declares a uniform buffer: bind it as `UniformBuffer`"),
        (BufferBinding::Read(_), _, true) => Some("the WGSL declares it `read_write`, but the graph only reads it: bind it as `StorageBufferReadWrite`, or declare it `var<storage, read>`"),
        (BufferBinding::ReadWrite(_), _, false) => Some("the graph writes it through `StorageBufferReadWrite`, but the WGSL declares it read-only: declare it `var<storage, read_write>`, or bind it as `StorageBuffer`"),
        _ => None,
    };
    if let Some(a) = access {
        return Some((Code::BufferAccess, a.into()));
    }
    // Zero and oversized buffers are reported with the buffer itself.
    let n = bytes.get(b).copied().flatten().filter(|&n| n > 0 && n <= limits.max_buffer_size)?;
    let need = size + stride;
    if n < need {
        let what = match (size, stride) {
            (0, s) => format!("one {s}-byte element"),
            (f, 0) => format!("{f} bytes"),
            (f, s) => format!("{f} bytes and one {s}-byte element"),
        };
        return Some((Code::BufferTooSmall, format!("the buffer has {n} bytes; the WGSL type needs at least {what}")));
    }
    if stride > 0 && (n - size) % stride != 0 {
        return Some((
            Code::BufferTooSmall,
            if size == 0 {
                format!("the buffer's {n} bytes are not a whole number of {stride}-byte elements")
            } else {
                format!("the buffer's {n} bytes are not {size} plus a whole number of {stride}-byte elements")
            },
        ));
    }
    let max = if uniform { limits.max_uniform_buffer_binding_size } else { limits.max_storage_buffer_binding_size };
    if n > max {
        let limit = if uniform { "max_uniform_buffer_binding_size" } else { "max_storage_buffer_binding_size" };
        return Some((
            Code::BufferOverLimit,
            format!("the buffer has {n} bytes, more than `{limit}` ({max}) that every WebGPU adapter allows"),
        ));
    }
    None
}

/// The path of the place where a pass uses buffer `b`.
pub(super) fn use_path(g: &GraphDesc, pass: usize, b: usize) -> String {
    let name = &g.buffers[b].name;
    let p = &g.passes[pass];
    let found = p.inputs().iter().position(|i| match i {
        Input::StorageBuffer { buffer, .. }
        | Input::StorageBufferReadWrite { buffer, .. }
        | Input::UniformBuffer { buffer, .. } => buffer == name,
        _ => false,
    });
    match (found, p) {
        (Some(j), _) => format!("passes[{pass}].inputs[{j}].buffer"),
        (None, PassDesc::Render(_)) => format!("passes[{pass}].draw.buffer"),
        (None, PassDesc::Compute(_)) => format!("passes[{pass}].dispatch.buffer"),
        (None, PassDesc::Copy(c)) if c.to.buffer() == Some(name) => format!("passes[{pass}].to.buffer"),
        (None, PassDesc::Copy(c)) if c.from.buffer() == Some(name) => format!("passes[{pass}].from.buffer"),
        (None, PassDesc::Copy(_) | PassDesc::GenerateMips(_)) => format!("passes[{pass}].name"),
    }
}
