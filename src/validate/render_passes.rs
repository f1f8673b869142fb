//! A render pass against its render pipeline: its attachments' count, formats, sample counts,
//! resolve targets and sizes, its depth, its draw and its mirrors.

use crate::desc::{
    ColorAttachment, Draw, GraphDesc, RenderPassDesc, RenderPipelineDesc, SizeDesc, TextureDesc, VertexLayout,
    ViewDesc, ViewUse,
};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

/// One render pass and its pipeline.
struct RenderCx<'a> {
    parsed: &'a Parsed<GraphDesc>,
    graph: &'a Graph,
    /// The pass's index.
    i: usize,
    r: &'a RenderPassDesc,
    p: &'a RenderPipelineDesc,
}

/// An attachment's size at its view's mip level, with its colour index (`None` for depth):
/// paths are made only for a message.
type AttachmentSize = ((SizeDesc, u32), Option<usize>);

impl<'a> RenderCx<'a> {
    /// The path of a field of the pass.
    fn at(&self, f: &str) -> String {
        format!("passes[{}].{f}", self.i)
    }

    /// A texture by name, where it exists.
    fn tex(&self, name: &str) -> Option<&'a TextureDesc> {
        self.graph.textures.get(name).map(|&t| &self.parsed.value.textures[t])
    }
}

/// Every check of a render pass against its pipeline, in the order they are reported.
pub(super) fn check_render(
    parsed: &Parsed<GraphDesc>,
    graph: &Graph,
    i: usize,
    r: &RenderPassDesc,
    p: &RenderPipelineDesc,
    diags: &mut Diagnostics,
) {
    let cx = RenderCx { parsed, graph, i, r, p };
    check_attachment_count(&cx, diags);
    let mut sizes: Vec<AttachmentSize> = Vec::new();
    for (j, (c, target)) in r.color.iter().zip(&p.targets).enumerate() {
        let Some(t) = cx.tex(&c.texture) else { continue };
        sizes.push(((t.size, mip(t, &c.view)), Some(j)));
        check_color_attachment(&cx, j, c, target.format, t, diags);
    }
    check_depth(&cx, &mut sizes, diags);
    check_attachment_sizes(&cx, &sizes, diags);
    check_draw_layout(&cx, diags);
    if r.mirror_world.is_some() && r.mirror_camera.is_some() {
        diags.push(parsed.error(
            Code::WrongUse,
            &cx.at("mirror_camera"),
            "mirror the world or the camera, not both (they would cancel out)",
        ));
    }
}

/// An attachment's mip level: its size is its texture's there.
fn mip(t: &TextureDesc, v: &ViewDesc) -> u32 {
    v.resolve(t, ViewUse::Attachment).map_or(0, |v| v.mips.0)
}

/// The pass has one colour attachment per pipeline target.
fn check_attachment_count(cx: &RenderCx, diags: &mut Diagnostics) {
    let (r, p) = (cx.r, cx.p);
    if r.color.len() != p.targets.len() {
        diags.push(cx.parsed.error(
            Code::FormatMismatch,
            &cx.at("color"),
            format!(
                "pass `{}` has {} colour attachment(s) but pipeline `{}` declares {} target(s)",
                r.name,
                r.color.len(),
                p.name,
                p.targets.len()
            ),
        ));
    }
}

/// Colour attachment `j` (texture `t`) has its target's format and the pipeline's sample
/// count, resolves into a fitting texture, and is a colour format every device draws into.
fn check_color_attachment(
    cx: &RenderCx,
    j: usize,
    c: &ColorAttachment,
    target: crate::desc::Format,
    t: &TextureDesc,
    diags: &mut Diagnostics,
) {
    let (parsed, i, p) = (cx.parsed, cx.i, cx.p);
    if t.format != target {
        diags.push(parsed.error(
            Code::FormatMismatch,
            &format!("passes[{i}].color[{j}].texture"),
            format!("`{}` is {:?} but pipeline `{}` writes {:?} to target {j}", t.name, t.format, p.name, target),
        ));
    }
    if t.samples != p.samples {
        diags.push(parsed.error(
            Code::SampleCountMismatch,
            &format!("passes[{i}].color[{j}].texture"),
            format!("`{}` has {} sample(s) but pipeline `{}` renders with {}", t.name, t.samples, p.name, p.samples),
        ));
    }
    if let Some(res) = c.resolve.as_deref().and_then(|n| cx.tex(n)) {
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
            format!("`{}` is {:?}, which not every device can draw into; draw into another format", t.name, t.format),
        ));
    }
}

/// A depth attachment exactly where the pipeline tests depth, of its format and sample
/// count; its size joins `sizes`.
fn check_depth(cx: &RenderCx, sizes: &mut Vec<AttachmentSize>, diags: &mut Diagnostics) {
    let (parsed, r, p) = (cx.parsed, cx.r, cx.p);
    match (&r.depth, &p.depth) {
        (Some(d), Some(state)) => {
            let Some(t) = cx.tex(&d.texture) else { return };
            sizes.push(((t.size, mip(t, &d.view)), None));
            if t.format != state.format {
                diags.push(parsed.error(
                    Code::FormatMismatch,
                    &cx.at("depth.texture"),
                    format!(
                        "`{}` is {:?} but pipeline `{}` tests depth as {:?}",
                        t.name, t.format, p.name, state.format
                    ),
                ));
            }
            if t.samples != p.samples {
                diags.push(parsed.error(
                    Code::SampleCountMismatch,
                    &cx.at("depth.texture"),
                    format!(
                        "`{}` has {} sample(s) but pipeline `{}` renders with {}",
                        t.name, t.samples, p.name, p.samples
                    ),
                ));
            }
        }
        (None, Some(_)) => diags.push(parsed.error(
            Code::DepthMismatch,
            &format!("passes[{}]", cx.i),
            format!("pipeline `{}` tests depth but pass `{}` has no depth attachment", p.name, r.name),
        )),
        (Some(_), None) => diags.push(parsed.error(
            Code::DepthMismatch,
            &cx.at("depth"),
            format!("pass `{}` has a depth attachment but pipeline `{}` declares no depth state", r.name, p.name),
        )),
        (None, None) => {}
    }
}

/// Every attachment is the size of the first.
fn check_attachment_sizes(cx: &RenderCx, sizes: &[AttachmentSize], diags: &mut Diagnostics) {
    let Some((first, _)) = sizes.first() else { return };
    for (s, j) in &sizes[1..] {
        if s != first {
            let path = match j {
                Some(j) => format!("passes[{}].color[{j}].texture", cx.i),
                None => cx.at("depth.texture"),
            };
            diags.push(cx.parsed.error(
                Code::WrongUse,
                &path,
                format!(
                    "the attachments of pass `{}` differ in size ({} and {})",
                    cx.r.name,
                    at_mip(*first),
                    at_mip(*s)
                ),
            ));
        }
    }
}

/// A full-screen draw reads no vertices; drawing objects does.
fn check_draw_layout(cx: &RenderCx, diags: &mut Diagnostics) {
    match (&cx.r.draw, &cx.p.vertex_layout) {
        (Draw::FullScreen, VertexLayout::Mesh | VertexLayout::Attributes(_)) => diags.push(cx.parsed.error(
            Code::WrongUse,
            &cx.at("draw"),
            format!("a full-screen draw has no vertex buffer, but pipeline `{}` reads mesh vertices; give it `vertex_layout: None`", cx.p.name),
        )),
        (Draw::Objects(_), VertexLayout::None) => diags.push(cx.parsed.error(
            Code::WrongUse,
            &cx.at("draw"),
            format!("drawing objects needs mesh vertices, but pipeline `{}` has `vertex_layout: None`", cx.p.name),
        )),
        _ => {}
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
