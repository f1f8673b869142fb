//! Copies with a buffer end: the fields their kind takes, byte ranges and alignments, and
//! texture ends that can be laid out in a buffer. A texture's extent that needs an output
//! size is checked when the renderer is built, with the same words.

use crate::desc::{BufferCopyError, CopyKind, CopyPassDesc, Fault, GraphDesc, PassDesc, TextureDesc, ViewUse};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

use super::Graph;

/// The diagnostic code of a buffer copy's fault.
pub fn fault_code(f: Fault) -> Code {
    match f {
        Fault::Alignment => Code::BufferCopyAlignment,
        Fault::Range => Code::BufferCopyRange,
        Fault::Region => Code::CopySize,
        Fault::Misuse => Code::BufferCopyMisuse,
    }
}

/// The bytes of one texel of a texture a buffer copy can take, or why it cannot.
pub fn texel_bytes(tex: &TextureDesc) -> Result<u32, String> {
    let f = tex.format.to_wgpu();
    match f.block_copy_size(None) {
        Some(n) if !f.is_depth_stencil_format() => Ok(n),
        _ => Err(format!(
            "`{}` is {:?}: depth and stencil textures are not copied to or from buffers here; draw the depth into a colour texture (`R32Float`) and copy that",
            tex.name, tex.format
        )),
    }
}

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, bytes: &[Option<u64>], diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, pass) in g.passes.iter().enumerate() {
        let PassDesc::Copy(c) = pass else { continue };
        let report = |diags: &mut Diagnostics, e: BufferCopyError| {
            diags.push(parsed.error(
                fault_code(e.fault),
                &format!("passes[{i}].{}", e.field),
                super::copy_described(c, e.message),
            ));
        };
        if let Some(e) = c.field_misuse() {
            report(diags, e);
            continue;
        }
        let size = |name: Option<&str>| name.and_then(|n| graph.buffers.get(n)).and_then(|&b| bytes[b]);
        match c.kind() {
            CopyKind::Textures => {}
            CopyKind::Buffers => {
                // Unknown names and unknown struct sizes are reported elsewhere.
                if let (Some(a), Some(b)) = (size(c.from.buffer()), size(c.to.buffer())) {
                    if let Err(e) = c.byte_range(a, b) {
                        report(diags, e);
                    }
                }
            }
            CopyKind::BufferToTexture | CopyKind::TextureToBuffer => {
                let (texture_end, field) = if c.kind() == CopyKind::BufferToTexture {
                    (&c.to, "to.texture")
                } else {
                    (&c.from, "from.texture")
                };
                let buffer_end = if c.kind() == CopyKind::BufferToTexture { &c.from } else { &c.to };
                let Some(&t) = texture_end.texture().and_then(|n| graph.textures.get(n)) else { continue };
                let tex = &g.textures[t];
                let problem = super::copies::end_problem(graph, t, tex).map(|m| (Code::CopyMisuse, m));
                let problem = problem.or_else(|| texel_bytes(tex).err().map(|m| (Code::BufferCopyMisuse, m)));
                if let Some((code, why)) = problem {
                    diags.push(parsed.error(code, &format!("passes[{i}].{field}"), why));
                    continue;
                }
                let Ok(view) = texture_end.view().resolve(tex, ViewUse::Copy) else { continue };
                let (Some(level), Some(n)) = (super::copies::fixed_extent(tex, view.mips.0), size(buffer_end.buffer()))
                else {
                    continue;
                };
                let block = texel_bytes(tex).unwrap_or(4);
                if let Err(e) = c.texel_rows(level, block, view.layers.1, n) {
                    report(diags, e);
                }
            }
        }
    }
}

/// A buffer copy's error in words, naming the copy (for the device's checks too).
pub fn described(c: &CopyPassDesc, e: &BufferCopyError) -> String {
    super::copy_described(c, e.message.clone())
}
