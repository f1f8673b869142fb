//! Vertex buffers from a pipeline's declared attributes: position, normal and uv0 live
//! interleaved in one buffer (the `Mesh` layout, unchanged), the others in a buffer each.

use smallvec::SmallVec;

use crate::desc::{Semantic, VertexLayout};

/// One vertex buffer slot's source in a mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stream {
    /// Position, normal, uv0 (32 bytes a vertex).
    Interleaved,
    /// Tangents (16 bytes).
    Tangent,
    /// Second texture coordinates (8 bytes).
    Uv1,
    /// Colours (16 bytes).
    Color,
}

fn stream_of(s: Semantic) -> (Stream, u64) {
    match s {
        Semantic::Position => (Stream::Interleaved, 0),
        Semantic::Normal => (Stream::Interleaved, 12),
        Semantic::Uv0 => (Stream::Interleaved, 24),
        Semantic::Tangent => (Stream::Tangent, 0),
        Semantic::Uv1 => (Stream::Uv1, 0),
        Semantic::Color => (Stream::Color, 0),
    }
}

fn stride(s: Stream) -> u64 {
    match s {
        Stream::Interleaved => 32,
        Stream::Tangent | Stream::Color => 16,
        Stream::Uv1 => 8,
    }
}

fn format(s: Semantic) -> wgpu::VertexFormat {
    match s.components() {
        2 => wgpu::VertexFormat::Float32x2,
        3 => wgpu::VertexFormat::Float32x3,
        _ => wgpu::VertexFormat::Float32x4,
    }
}

/// Per vertex buffer slot, its stream and its attributes.
pub type Slots = SmallVec<[(Stream, SmallVec<[wgpu::VertexAttribute; 3]>); 4]>;

/// The slots a layout reads, in slot order.
pub fn slots(layout: &VertexLayout) -> Slots {
    let mut out: Slots = SmallVec::new();
    for a in layout.attributes() {
        let (stream, offset) = stream_of(a.semantic);
        let attr = wgpu::VertexAttribute { format: format(a.semantic), offset, shader_location: a.location };
        match out.iter_mut().find(|(s, _)| *s == stream) {
            Some((_, attrs)) => attrs.push(attr),
            None => out.push((stream, smallvec::smallvec![attr])),
        }
    }
    out
}

/// The wgpu buffer layouts of `slots`.
pub fn buffer_layouts(slots: &Slots) -> Vec<Option<wgpu::VertexBufferLayout<'_>>> {
    slots
        .iter()
        .map(|(stream, attrs)| {
            Some(wgpu::VertexBufferLayout {
                array_stride: stride(*stream),
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: attrs,
            })
        })
        .collect()
}
