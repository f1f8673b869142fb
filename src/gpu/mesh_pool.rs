//! Every scene mesh in one set of vertex streams and one index buffer, for indirect draws:
//! a batch's arguments name its mesh by `first_index` and `base_vertex`, so consecutive
//! batches that share a pipeline and a material group are one `multi_draw_indexed_indirect`
//! with nothing to rebind between them. Per-mesh buffers stay for the other paths.

use wgpu::util::DeviceExt;

use super::vertex::Stream;
use crate::scene::MeshData;

/// The pooled meshes.
pub(super) struct MeshPool {
    interleaved: wgpu::Buffer,
    tangents: wgpu::Buffer,
    uv1: wgpu::Buffer,
    colors: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
}

/// Where each mesh starts in the pool: (first index, base vertex), in mesh order.
pub fn mesh_offsets(meshes: &[MeshData]) -> Vec<(u32, i32)> {
    let (mut first, mut base) = (0u32, 0i32);
    meshes
        .iter()
        .map(|m| {
            let at = (first, base);
            first += m.indices.len() as u32;
            base += m.vertices.len() as i32;
            at
        })
        .collect()
}

impl MeshPool {
    /// Uploads every mesh, each stream filled as `GpuMesh` fills it where the mesh lacks it
    /// (uv0 for uv1, white colours, zero tangents).
    pub(super) fn new(device: &wgpu::Device, meshes: &[MeshData]) -> MeshPool {
        let (mut interleaved, mut tangents, mut uv1, mut colors, mut indices) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for m in meshes {
            let n = m.vertices.len();
            interleaved.extend_from_slice(&m.vertices);
            if m.tangents.len() == n {
                tangents.extend_from_slice(&m.tangents);
            } else {
                tangents.extend(std::iter::repeat_n([0.0f32; 4], n));
            }
            if m.uv1.len() == n {
                uv1.extend_from_slice(&m.uv1);
            } else {
                uv1.extend(m.vertices.iter().map(|v| v.uv));
            }
            if m.colors.len() == n {
                colors.extend_from_slice(&m.colors);
            } else {
                colors.extend(std::iter::repeat_n([1.0f32; 4], n));
            }
            indices.extend_from_slice(&m.indices);
        }
        let buffer = |label: &str, bytes: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                // wgpu refuses empty vertex buffers.
                contents: if bytes.is_empty() { &[0; 16] } else { bytes },
                usage,
            })
        };
        let v = wgpu::BufferUsages::VERTEX;
        MeshPool {
            interleaved: buffer("pooled vertices", bytemuck::cast_slice(&interleaved), v),
            tangents: buffer("pooled tangents", bytemuck::cast_slice(&tangents), v),
            uv1: buffer("pooled uv1", bytemuck::cast_slice(&uv1), v),
            colors: buffer("pooled colours", bytemuck::cast_slice(&colors), v),
            indices: buffer("pooled indices", bytemuck::cast_slice(&indices), wgpu::BufferUsages::INDEX),
        }
    }

    /// The buffer of one vertex stream.
    pub(super) fn stream(&self, s: Stream) -> &wgpu::Buffer {
        match s {
            Stream::Interleaved => &self.interleaved,
            Stream::Tangent => &self.tangents,
            Stream::Uv1 => &self.uv1,
            Stream::Color => &self.colors,
        }
    }
}
