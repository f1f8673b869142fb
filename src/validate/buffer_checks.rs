//! The graph's buffers checked against the limits and against the passes that use them:
//! sizes, initial contents, indirect arguments, and where scene inputs may be bound.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::buffers::bytes_of;
use super::Graph;
use crate::buffers::{batches, struct_size};
use crate::desc::{BufferDesc, BufferInit, BufferSize, Dispatch, Draw, GraphDesc, Input, PassDesc, Uniform};
use crate::diag::{Code, Diagnostics};
use crate::layouts::{DISPATCH_ARGS_BYTES, DRAW_ARGS_BYTES};
use crate::load::{resolve as resolve_path, Parsed};
use crate::scene::Scene;
use crate::shader::ShaderInfo;

/// What every buffer check reads.
struct BufferCx<'a> {
    parsed: &'a Parsed<GraphDesc>,
    graph: &'a Graph,
    scene: Option<&'a Scene>,
    /// Every buffer's bytes (`None` where its struct is unknown).
    bytes: &'a [Option<u64>],
}

/// Sizes, limits, indirect arguments, initial contents and scene inputs.
pub(super) fn check(
    parsed: &Parsed<GraphDesc>,
    graph: &Graph,
    scene: Option<&Scene>,
    shaders: &BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>>,
    diags: &mut Diagnostics,
) {
    let g = &parsed.value;
    let loaded: Vec<&ShaderInfo> = shaders.values().filter_map(|s| s.as_ref().ok()).collect();
    let bytes = bytes_of(parsed, shaders, scene);
    let cx = BufferCx { parsed, graph, scene, bytes: &bytes };
    for (b, desc) in g.buffers.iter().enumerate() {
        if !check_struct_known(&cx, &loaded, b, desc, diags) {
            continue;
        }
        let Some(n) = bytes[b] else { continue };
        check_byte_count(&cx, b, desc, n, diags);
        if let BufferInit::File(f) = &desc.init {
            check_init_file(&cx, b, desc, f, n, diags);
        }
    }
    for (i, pass) in g.passes.iter().enumerate() {
        check_indirect(&cx, i, pass, diags);
        check_scene_instances(&cx, i, pass, diags);
        if let PassDesc::Render(r) = pass {
            check_batched_uniforms(&cx, i, r, diags);
        }
    }
}

/// A buffer counted in a struct names one a shader of the graph declares (where any
/// loaded); returns whether the buffer's size is known to the other checks.
fn check_struct_known(
    cx: &BufferCx,
    loaded: &[&ShaderInfo],
    b: usize,
    desc: &BufferDesc,
    diags: &mut Diagnostics,
) -> bool {
    let Some(s) = desc.size.struct_name() else { return true };
    if struct_size(loaded.iter().copied(), s).is_some() || loaded.is_empty() {
        return true;
    }
    diags.push(
        cx.parsed
            .error(
                Code::BufferSize,
                &format!("buffers[{b}].size"),
                format!("buffer `{}` counts struct `{s}`, but no shader of the graph declares it", desc.name),
            )
            .with_help("declare the struct in a shader the graph uses, or give the size in `Bytes(n)`"),
    );
    false
}

/// A buffer's `n` bytes are not zero (unless counted per object or light of a scene that has
/// some), are whole 4-byte words, and are within `max_buffer_size`.
fn check_byte_count(cx: &BufferCx, b: usize, desc: &BufferDesc, n: u64, diags: &mut Diagnostics) {
    let (parsed, scene) = (cx.parsed, cx.scene);
    let limits = wgpu::Limits::default();
    let (objects, lights) = scene.map_or((0, 0), |s| (s.objects.len() as u64, s.lights.len() as u64));
    let at = format!("buffers[{b}].size");
    let counted = matches!(desc.size, BufferSize::PerObject(_) | BufferSize::PerLight(_));
    let empty_scene = counted && scene.is_some() && (objects == 0 || lights == 0);
    if n == 0 && (!counted || empty_scene) {
        diags.push(parsed.error(Code::BufferSize, &at, format!("buffer `{}` has zero bytes", desc.name)));
    } else if !n.is_multiple_of(4) {
        diags.push(parsed.error(
            Code::BufferSize,
            &at,
            format!(
                "buffer `{}` has {n} bytes, not a whole number of 4-byte words (what wgpu clears and copies)",
                desc.name
            ),
        ));
    } else if n > limits.max_buffer_size {
        diags.push(parsed.error(
            Code::BufferOverLimit,
            &at,
            format!(
                "buffer `{}` is {n} bytes, more than `max_buffer_size` ({} bytes), the largest buffer every WebGPU adapter allows",
                desc.name, limits.max_buffer_size
            ),
        ));
    }
}

/// A buffer's `init` file can be read and fits its `n` bytes.
fn check_init_file(cx: &BufferCx, b: usize, desc: &BufferDesc, f: &str, n: u64, diags: &mut Diagnostics) {
    let parsed = cx.parsed;
    let path = resolve_path(&parsed.source.path, f);
    // Through the file source, so that the web build sees fetched bytes.
    match crate::source::read(&path) {
        Err(e) => diags.push(parsed.error(
            Code::MissingFile,
            &format!("buffers[{b}].init"),
            format!("cannot read `{}`: {e}", path.display()),
        )),
        Ok(bytes) if bytes.len() as u64 > n => diags.push(parsed.error(
            Code::BufferInitFile,
            &format!("buffers[{b}].init"),
            format!("`{}` has {} bytes, more than buffer `{}`'s {n}", path.display(), bytes.len(), desc.name),
        )),
        Ok(_) => {}
    }
}

/// An indirect draw's or dispatch's buffer is written by some pass, and holds the
/// arguments at a 4-byte aligned offset.
fn check_indirect(cx: &BufferCx, i: usize, pass: &PassDesc, diags: &mut Diagnostics) {
    let (parsed, graph) = (cx.parsed, cx.graph);
    let indirect = match pass {
        PassDesc::Render(r) => match &r.draw {
            Draw::Indirect { buffer, offset } => {
                let count = cx.scene.map_or(0, |s| batches(s, 0..s.objects.len()).len() as u64);
                Some((buffer, *offset, DRAW_ARGS_BYTES * count.max(1), "draw"))
            }
            _ => None,
        },
        PassDesc::Compute(c) => match &c.dispatch {
            Dispatch::Indirect { buffer, offset } => Some((buffer, *offset, DISPATCH_ARGS_BYTES, "dispatch")),
            _ => None,
        },
        PassDesc::Copy(_) | PassDesc::GenerateMips(_) => None,
    };
    let Some((name, offset, need, field)) = indirect else { return };
    let Some(&b) = graph.buffers.get(name) else { return };
    if !graph.buffer_uses.iter().any(|u| u.writes.contains(&b)) {
        diags.push(
            parsed
                .error(
                    Code::IndirectNotWritten,
                    &format!("passes[{i}].{field}.buffer"),
                    format!(
                        "pass `{}` takes its {field} arguments from buffer `{name}`, but no pass writes it",
                        pass.name()
                    ),
                )
                .with_help("bind it to the pass that computes the arguments as `StorageBufferReadWrite`"),
        );
    }
    if offset % 4 != 0 {
        diags.push(parsed.error(
            Code::BufferUse,
            &format!("passes[{i}].{field}.offset"),
            format!("indirect arguments start at a multiple of 4 bytes, not {offset}"),
        ));
    } else if let Some(n) = cx.bytes[b].filter(|&n| n < offset.saturating_add(need)) {
        diags.push(parsed.error(
            Code::BufferUse,
            &format!("passes[{i}].{field}.buffer"),
            format!("pass `{}` reads {need} bytes of {field} arguments at offset {offset} from buffer `{name}`, which has {n}", pass.name()),
        ));
    }
}

/// `SceneInstances` is bound only by render passes that draw objects.
fn check_scene_instances(cx: &BufferCx, i: usize, pass: &PassDesc, diags: &mut Diagnostics) {
    for (j, input) in pass.inputs().iter().enumerate() {
        let misplaced = match (input, pass) {
            (Input::SceneInstances { .. }, PassDesc::Render(r)) if !matches!(r.draw, Draw::Objects(_)) => {
                Some("`SceneInstances` lists the objects a pass draws with `draw: Objects(..)`")
            }
            (Input::SceneInstances { .. }, PassDesc::Compute(_)) => {
                Some("`SceneInstances` lists the objects a render pass draws; compute passes draw none")
            }
            _ => None,
        };
        if let Some(m) = misplaced {
            diags.push(cx.parsed.error(Code::BufferUse, &format!("passes[{i}].inputs[{j}]"), m));
        }
    }
}

/// Batched draws (instanced or indirect) have no per-object uniform block to point at.
fn check_batched_uniforms(cx: &BufferCx, i: usize, r: &crate::desc::RenderPassDesc, diags: &mut Diagnostics) {
    let g = &cx.parsed.value;
    let instanced = r.inputs.iter().any(|i| matches!(i, Input::SceneInstances { .. }));
    let batched = instanced || matches!(r.draw, Draw::Indirect { .. });
    let pipeline = cx.graph.pipelines.get(&r.pipeline).map(|&p| &g.pipelines[p]);
    if batched && pipeline.is_some_and(|p| p.uniforms().contains(&Uniform::Object)) {
        diags.push(
            cx.parsed
                .error(
                    Code::BufferUse,
                    &format!("passes[{i}].pipeline"),
                    format!("pass `{}` draws per batch, but its pipeline `{}` binds per-object `Object` uniforms", r.name, r.pipeline),
                )
                .with_help("read each object from `SceneObjects` by `instance_index`, and leave `Object` out of the pipeline's `uniforms`"),
        );
    }
}
