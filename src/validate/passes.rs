//! Passes against their pipelines and textures: formats, sample counts, depth, sizes, values.

use crate::desc::{
    Blend, Dispatch, GraphDesc, Input, PassDesc, PipelineDesc, RenderPipelineDesc, SizeDesc, TextureDesc, TextureKind,
};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::render_passes::check_render;
use super::Graph;

/// The largest texture edge any adapter offers; adapters' own limits are checked again on the
/// device, before anything is allocated.
pub const MAX_EDGE: u32 = 32768;
/// The largest workgroup count per dimension WebGPU allows.
const MAX_WORKGROUPS: u32 = 65535;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, t) in g.textures.iter().enumerate() {
        check_texture(parsed, i, t, diags);
    }
    for (i, p) in g.pipelines.iter().enumerate() {
        if let PipelineDesc::Render(p) = p {
            check_targets(parsed, i, p, diags);
        }
    }
    for (i, pass) in g.passes.iter().enumerate() {
        let Some(&pi) = pass.pipeline().and_then(|n| graph.pipelines.get(n)) else { continue };
        let pipeline = &g.pipelines[pi];
        let at = |f: &str| format!("passes[{i}].{f}");
        match (pass, pipeline) {
            (PassDesc::Render(r), PipelineDesc::Render(p)) => {
                check_render(parsed, graph, i, r, p, diags);
            }
            (PassDesc::Compute(c), PipelineDesc::Compute(_)) => check_dispatch(parsed, graph, i, &c.dispatch, diags),
            (PassDesc::Render(_), PipelineDesc::Compute(_)) => diags.push(parsed.error(
                Code::WrongUse,
                &at("pipeline"),
                format!("render pass `{}` uses compute pipeline `{}`", pass.name(), pipeline.name()),
            )),
            (PassDesc::Compute(_), PipelineDesc::Render(_)) => diags.push(parsed.error(
                Code::WrongUse,
                &at("pipeline"),
                format!("compute pass `{}` uses render pipeline `{}`", pass.name(), pipeline.name()),
            )),
            // Built-in passes have no pipeline (`copies.rs` and `generate_mips.rs` check them).
            (PassDesc::Copy(_) | PassDesc::GenerateMips(_), _) => {}
        }
        check_storage_inputs(parsed, graph, i, pass, diags);
    }
}

/// A compute pass's dispatch: a fixed count within WebGPU's limits, or a covered mip level
/// that exists and a workgroup of at least one invocation.
fn check_dispatch(parsed: &Parsed<GraphDesc>, graph: &Graph, i: usize, dispatch: &Dispatch, diags: &mut Diagnostics) {
    let at = |f: &str| format!("passes[{i}].{f}");
    match dispatch {
        Dispatch::Fixed(x, y, z) => {
            if [x, y, z].iter().any(|&&n| n == 0 || n > MAX_WORKGROUPS) {
                diags.push(parsed.error(
                    Code::BadValue,
                    &at("dispatch"),
                    format!(
                        "dispatch ({x}, {y}, {z}) must be between 1 and {MAX_WORKGROUPS} workgroups in each dimension"
                    ),
                ));
            }
        }
        // Checked with the buffers (`buffer_checks::check`).
        Dispatch::Indirect { .. } => {}
        Dispatch::Cover { workgroup, mip, texture } => {
            let mips = graph.textures.get(texture).and_then(|&t| parsed.value.textures[t].known_mips());
            if let Some(n) = mips.filter(|&n| *mip >= n) {
                diags.push(parsed.error(
                    Code::ViewOutOfRange,
                    &at("dispatch.mip"),
                    format!("`{texture}` has {n} mip level(s); the dispatch covers level {mip}"),
                ));
            }
            if workgroup.0 == 0 || workgroup.1 == 0 {
                diags.push(parsed.error(
                    Code::BadValue,
                    &at("dispatch.workgroup"),
                    "workgroup size must be at least 1",
                ));
            }
        }
    }
}

/// Storage texture inputs belong to compute passes, and their textures can be storage
/// textures (a storable format, one sample).
fn check_storage_inputs(parsed: &Parsed<GraphDesc>, graph: &Graph, i: usize, pass: &PassDesc, diags: &mut Diagnostics) {
    if let PassDesc::Render(r) = pass {
        for (j, input) in r.inputs.iter().enumerate() {
            if let Input::Storage { .. } = input {
                diags.push(parsed.error(
                    Code::WrongUse,
                    &format!("passes[{i}].inputs[{j}]"),
                    "storage textures are written by compute passes; a render pass writes through `color` and `depth`",
                ));
            }
        }
    }
    for (j, input) in pass.inputs().iter().enumerate() {
        let Input::Storage { texture, .. } = input else { continue };
        let Some(&t) = graph.textures.get(texture) else { continue };
        let tex = &parsed.value.textures[t];
        if tex.format.storage_format().is_none() || tex.samples != 1 {
            diags.push(parsed.error(
                Code::WrongUse,
                &format!("passes[{i}].inputs[{j}].texture"),
                format!("`{}` ({:?}, {} samples) cannot be a storage texture; use Rgba8Unorm, Rgba16Float, R32Float, Rgba32Float, R32Uint, Rg32Uint, Rgba32Uint, R32Sint or Rgba16Uint with 1 sample", tex.name, tex.format, tex.samples),
            ));
        }
    }
}

/// A render pipeline's colour targets within the limits every WebGPU adapter has (wgpu's
/// defaults): how many, and how many bytes per sample all of them take, counted as WebGPU
/// counts them (each target aligned to its component size).
fn check_targets(parsed: &Parsed<GraphDesc>, i: usize, p: &RenderPipelineDesc, diags: &mut Diagnostics) {
    let limits = wgpu::Limits::default();
    let at = format!("pipelines[{i}].targets");
    if p.targets.len() > limits.max_color_attachments as usize {
        diags.push(parsed.error(
            Code::OverLimit,
            &at,
            format!(
                "pipeline `{}` has {} colour targets; at most {} are allowed",
                p.name,
                p.targets.len(),
                limits.max_color_attachments
            ),
        ));
        return;
    }
    for (j, t) in p.targets.iter().enumerate() {
        if t.blend != Blend::Replace
            && !t.format.guaranteed().flags.contains(wgpu::TextureFormatFeatureFlags::BLENDABLE)
        {
            diags.push(parsed.error(
                Code::WrongUse,
                &format!("pipelines[{i}].targets[{j}].blend"),
                format!(
                    "pipeline `{}` blends into {:?}, which cannot be blended; use `blend: Replace`",
                    p.name, t.format
                ),
            ));
        }
    }
    let mut bytes = 0u32;
    for t in &p.targets {
        let f = t.format.to_wgpu();
        let (Some(cost), Some(align)) = (f.target_pixel_byte_cost(), f.target_component_alignment()) else {
            continue; // depth formats as colour targets are refused elsewhere
        };
        bytes = bytes.div_ceil(align) * align + cost;
    }
    if bytes > limits.max_color_attachment_bytes_per_sample {
        diags.push(parsed.error(
            Code::OverLimit,
            &at,
            format!(
                "pipeline `{}`'s colour targets take {bytes} bytes per sample; at most {} are allowed (use fewer or smaller formats)",
                p.name, limits.max_color_attachment_bytes_per_sample
            ),
        ));
    }
}

fn check_texture(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, diags: &mut Diagnostics) {
    super::shapes::check_shape(parsed, i, t, diags);
    // WebGPU guarantees 1 and 4 for every multisampled format; other counts are adapter
    // specific, and validation speaks for every adapter.
    if ![1, 4].contains(&t.samples) {
        diags.push(parsed.error(
            Code::BadValue,
            &format!("textures[{i}].samples"),
            format!(
                "texture `{}` has {} samples; expected 1 or 4 (the counts every WebGPU adapter supports)",
                t.name, t.samples
            ),
        ));
    }
    check_texture_size(parsed, i, t, diags);
    if let TextureKind::Image(file) = &t.kind {
        check_image_texture(parsed, i, t, file, diags);
    }
    if [2, 4, 8].contains(&t.samples) && !t.format.guaranteed().flags.sample_count_supported(t.samples) {
        diags.push(parsed.error(
            Code::BadValue,
            &format!("textures[{i}].samples"),
            format!("format {:?} does not support multisampling", t.format),
        ));
    }
}

/// A fixed size is neither zero nor beyond any adapter; a scale is above 0 and at most 16.
fn check_texture_size(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, diags: &mut Diagnostics) {
    match t.size {
        SizeDesc::Fixed(w, h) if w == 0 || h == 0 => {
            diags.push(parsed.error(
                Code::BadValue,
                &format!("textures[{i}].size"),
                format!("texture `{}` has a zero size ({w}x{h})", t.name),
            ));
        }
        SizeDesc::Fixed(w, h) if w > MAX_EDGE || h > MAX_EDGE => {
            diags.push(parsed.error(
                Code::OverLimit,
                &format!("textures[{i}].size"),
                format!(
                    "texture `{}` is {w}x{h}, larger than the maximum texture dimension {MAX_EDGE} of any adapter",
                    t.name
                ),
            ));
        }
        SizeDesc::Scale(s) if !(s > 0.0 && s <= 16.0) => {
            diags.push(parsed.error(
                Code::BadValue,
                &format!("textures[{i}].size"),
                format!("texture `{}` has scale {s}; expected more than 0 and at most 16", t.name),
            ));
        }
        _ => {}
    }
}

/// An image texture's file exists, its format is one an image converts to, and it has one
/// sample.
fn check_image_texture(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, file: &str, diags: &mut Diagnostics) {
    let p = crate::load::resolve(&parsed.source.path, file);
    if !crate::source::is_file(&p) {
        diags.push(parsed.error(
            Code::MissingFile,
            &format!("textures[{i}].kind"),
            format!("image `{}` does not exist", p.display()),
        ));
    }
    if !t.format.holds_images() {
        diags.push(parsed.error(
            Code::WrongUse,
            &format!("textures[{i}].format"),
            format!(
                "image texture `{}` is {:?}, which no image file converts to; use a colour format that is not an integer format or Rg11b10Ufloat",
                t.name, t.format
            ),
        ));
    }
    if t.samples != 1 {
        diags.push(parsed.error(
            Code::WrongUse,
            &format!("textures[{i}].samples"),
            format!("image texture `{}` has {} samples; images have 1", t.name, t.samples),
        ));
    }
}
