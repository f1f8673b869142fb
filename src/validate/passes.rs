//! Passes against their pipelines and textures: formats, sample counts, depth, sizes, values.

use crate::desc::{
    Blend, Dispatch, Draw, GraphDesc, PassDesc, PipelineDesc, RenderPipelineDesc, SizeDesc, TextureDesc, TextureKind,
    VertexLayout, ViewDesc, ViewUse,
};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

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
            (PassDesc::Compute(c), PipelineDesc::Compute(_)) => match &c.dispatch {
                Dispatch::Fixed(x, y, z) => {
                    if [x, y, z].iter().any(|&&n| n == 0 || n > MAX_WORKGROUPS) {
                        diags.push(parsed.error(
                            Code::BadValue,
                            &at("dispatch"),
                            format!("dispatch ({x}, {y}, {z}) must be between 1 and {MAX_WORKGROUPS} workgroups in each dimension"),
                        ));
                    }
                }
                // Checked with the buffers (`buffers::check`).
                Dispatch::Indirect { .. } => {}
                Dispatch::Cover { workgroup, mip, texture } => {
                    let mips = graph.textures.get(texture).and_then(|&t| g.textures[t].known_mips());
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
            },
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
        if let PassDesc::Render(r) = pass {
            for (j, input) in r.inputs.iter().enumerate() {
                if let crate::desc::Input::Storage { .. } = input {
                    diags.push(parsed.error(
                        Code::WrongUse,
                        &format!("passes[{i}].inputs[{j}]"),
                        "storage textures are written by compute passes; a render pass writes through `color` and `depth`",
                    ));
                }
            }
        }
        for (j, input) in pass.inputs().iter().enumerate() {
            if let crate::desc::Input::Storage { texture, .. } = input {
                if let Some(&t) = graph.textures.get(texture) {
                    let tex = &g.textures[t];
                    if tex.format.storage_format().is_none() || tex.samples != 1 {
                        diags.push(parsed.error(
                            Code::WrongUse,
                            &format!("passes[{i}].inputs[{j}].texture"),
                            format!("`{}` ({:?}, {} samples) cannot be a storage texture; use Rgba8Unorm, Rgba16Float, R32Float, Rgba32Float, R32Uint, Rg32Uint, Rgba32Uint, R32Sint or Rgba16Uint with 1 sample", tex.name, tex.format, tex.samples),
                        ));
                    }
                }
            }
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
    if let TextureKind::Image(file) = &t.kind {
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
    if [2, 4, 8].contains(&t.samples) && !t.format.guaranteed().flags.sample_count_supported(t.samples) {
        diags.push(parsed.error(
            Code::BadValue,
            &format!("textures[{i}].samples"),
            format!("format {:?} does not support multisampling", t.format),
        ));
    }
}

/// A size description at a mip level, for messages.
fn at_mip((size, mip): (SizeDesc, u32)) -> String {
    if mip == 0 {
        format!("{size:?}")
    } else {
        format!("{size:?} at mip {mip}")
    }
}

fn check_render(
    parsed: &Parsed<GraphDesc>,
    graph: &Graph,
    i: usize,
    r: &crate::desc::RenderPassDesc,
    p: &RenderPipelineDesc,
    diags: &mut Diagnostics,
) {
    let g = &parsed.value;
    let at = |f: &str| format!("passes[{i}].{f}");
    let tex = |name: &str| graph.textures.get(name).map(|&t| &g.textures[t]);
    if r.color.len() != p.targets.len() {
        diags.push(parsed.error(
            Code::FormatMismatch,
            &at("color"),
            format!(
                "pass `{}` has {} colour attachment(s) but pipeline `{}` declares {} target(s)",
                r.name,
                r.color.len(),
                p.name,
                p.targets.len()
            ),
        ));
    }
    // An attachment's size is its texture's at the view's mip level.
    let mip = |t: &TextureDesc, v: &ViewDesc| v.resolve(t, ViewUse::Attachment).map_or(0, |v| v.mips.0);
    // Each attachment's size, with its colour index (`None` for depth): paths are made only
    // for a message.
    let mut sizes: Vec<((SizeDesc, u32), Option<usize>)> = Vec::new();
    for (j, (c, target)) in r.color.iter().zip(&p.targets).enumerate() {
        let Some(t) = tex(&c.texture) else { continue };
        sizes.push(((t.size, mip(t, &c.view)), Some(j)));
        if t.format != target.format {
            diags.push(parsed.error(
                Code::FormatMismatch,
                &format!("passes[{i}].color[{j}].texture"),
                format!(
                    "`{}` is {:?} but pipeline `{}` writes {:?} to target {j}",
                    t.name, t.format, p.name, target.format
                ),
            ));
        }
        if t.samples != p.samples {
            diags.push(parsed.error(
                Code::SampleCountMismatch,
                &format!("passes[{i}].color[{j}].texture"),
                format!(
                    "`{}` has {} sample(s) but pipeline `{}` renders with {}",
                    t.name, t.samples, p.name, p.samples
                ),
            ));
        }
        if let Some(res) = c.resolve.as_deref().and_then(tex) {
            if res.samples != 1 || t.samples == 1 || res.format != t.format || res.size != t.size {
                diags.push(parsed.error(
                    Code::SampleCountMismatch,
                    &format!("passes[{i}].color[{j}].resolve"),
                    format!("`{}` resolves into `{}`: the attachment must be multisampled and the resolve target single-sampled, of the same format and size", t.name, res.name),
                ));
            }
        }
        if t.format.is_depth() {
            diags.push(parsed.error(
                Code::FormatMismatch,
                &format!("passes[{i}].color[{j}].texture"),
                format!("`{}` is a depth format; put it in `depth`", t.name),
            ));
        } else if !t.format.guaranteed().allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT) {
            diags.push(parsed.error(
                Code::WrongUse,
                &format!("passes[{i}].color[{j}].texture"),
                format!(
                    "`{}` is {:?}, which not every device can draw into; draw into another format",
                    t.name, t.format
                ),
            ));
        }
    }
    match (&r.depth, &p.depth) {
        (Some(d), Some(state)) => {
            if let Some(t) = tex(&d.texture) {
                sizes.push(((t.size, mip(t, &d.view)), None));
                if t.format != state.format {
                    diags.push(parsed.error(
                        Code::FormatMismatch,
                        &at("depth.texture"),
                        format!(
                            "`{}` is {:?} but pipeline `{}` tests depth as {:?}",
                            t.name, t.format, p.name, state.format
                        ),
                    ));
                }
                if t.samples != p.samples {
                    diags.push(parsed.error(
                        Code::SampleCountMismatch,
                        &at("depth.texture"),
                        format!(
                            "`{}` has {} sample(s) but pipeline `{}` renders with {}",
                            t.name, t.samples, p.name, p.samples
                        ),
                    ));
                }
            }
        }
        (None, Some(_)) => diags.push(parsed.error(
            Code::DepthMismatch,
            &format!("passes[{i}]"),
            format!("pipeline `{}` tests depth but pass `{}` has no depth attachment", p.name, r.name),
        )),
        (Some(_), None) => diags.push(parsed.error(
            Code::DepthMismatch,
            &at("depth"),
            format!("pass `{}` has a depth attachment but pipeline `{}` declares no depth state", r.name, p.name),
        )),
        (None, None) => {}
    }
    if let Some((first, _)) = sizes.first() {
        for (s, j) in &sizes[1..] {
            if s != first {
                let path = match j {
                    Some(j) => format!("passes[{i}].color[{j}].texture"),
                    None => at("depth.texture"),
                };
                diags.push(parsed.error(
                    Code::WrongUse,
                    &path,
                    format!(
                        "the attachments of pass `{}` differ in size ({} and {})",
                        r.name,
                        at_mip(*first),
                        at_mip(*s)
                    ),
                ));
            }
        }
    }
    match (&r.draw, &p.vertex_layout) {
        (Draw::FullScreen, VertexLayout::Mesh | VertexLayout::Attributes(_)) => diags.push(parsed.error(
            Code::WrongUse,
            &at("draw"),
            format!("a full-screen draw has no vertex buffer, but pipeline `{}` reads mesh vertices; give it `vertex_layout: None`", p.name),
        )),
        (Draw::Objects(_), VertexLayout::None) => diags.push(parsed.error(
            Code::WrongUse,
            &at("draw"),
            format!("drawing objects needs mesh vertices, but pipeline `{}` has `vertex_layout: None`", p.name),
        )),
        _ => {}
    }
    if r.mirror_world.is_some() && r.mirror_camera.is_some() {
        diags.push(parsed.error(
            Code::WrongUse,
            &at("mirror_camera"),
            "mirror the world or the camera, not both (they would cancel out)",
        ));
    }
}
