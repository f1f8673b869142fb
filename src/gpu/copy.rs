//! Copy passes on the device: the region resolved at this output size (checked here where
//! validation could not know the sizes), recorded as one copy: texture to texture, buffer to
//! buffer, or between a buffer and a texture.

use super::error::lookup;
use super::renderer::Renderer;
use super::GpuError;
use crate::desc::{mip_extent, CopyKind, CopyPassDesc, ViewUse};
use crate::validate::{buffer_copy_described, copy_described, texel_bytes};

/// One end of a copy: the physical texture (this parity's copy of a history texture), its mip
/// level, corner and first layer.
pub(super) struct CopyEnd {
    texture: wgpu::Texture,
    mip: u32,
    origin: (u32, u32),
    layer: u32,
}

/// A copy, ready to record.
pub(super) enum CopyOp {
    /// Texture to texture: width, height and layers.
    Textures { from: CopyEnd, to: CopyEnd, extent: (u32, u32, u32) },
    /// Buffer to buffer: the source and its offset, the destination and its offset, bytes.
    Buffers { from: (wgpu::Buffer, u64), to: (wgpu::Buffer, u64), bytes: u64 },
    /// Between a buffer and a texture, `to_texture` saying which way.
    Rows {
        buffer: wgpu::Buffer,
        layout: wgpu::TexelCopyBufferLayout,
        texture: CopyEnd,
        extent: (u32, u32, u32),
        to_texture: bool,
    },
}

impl Renderer {
    /// A copy pass's ends and region at this output size and parity.
    pub(super) fn copy_op(&self, c: &CopyPassDesc) -> Result<CopyOp, GpuError> {
        let g = &self.compiled.graph;
        let end = |e: &crate::desc::CopyEnd| -> Result<(CopyEnd, (u32, u32), u32), GpuError> {
            let t = lookup(&g.textures, "texture", e.name())?;
            let tex = &g.desc.textures[t];
            let shape = |message: String| GpuError::Shape { texture: tex.name.clone(), message };
            let view = e.view().resolve(tex, ViewUse::Copy).map_err(|v| shape(v.message))?;
            let texture = self.physical(t).ok_or_else(|| shape("it has no texture at this size".into()))?;
            if view.mips.0 >= texture.mip_level_count() {
                return Err(shape(copy_described(
                    c,
                    format!(
                        "it copies mip level {}, but at this output size it has {}",
                        view.mips.0,
                        texture.mip_level_count()
                    ),
                )));
            }
            let extent = mip_extent(self.texture_size(t), view.mips.0);
            let end = CopyEnd { texture, mip: view.mips.0, origin: e.origin(), layer: view.layers.0 };
            Ok((end, extent, view.layers.1))
        };
        let buffer = |e: &crate::desc::CopyEnd| -> Result<(wgpu::Buffer, u64), GpuError> {
            let b = self.graph_buffer(e.name())?;
            Ok((b.buffer.clone(), b.bytes))
        };
        let shape = |e: crate::desc::BufferCopyError| GpuError::Shape {
            texture: c.to.name().to_owned(),
            message: buffer_copy_described(c, &e),
        };
        match c.kind() {
            CopyKind::Textures => {
                let (from, a, layers) = end(&c.from)?;
                let (to, b, _) = end(&c.to)?;
                let depth = from.texture.format().is_depth_stencil_format();
                let region = c.region(a, b, depth).map_err(|e| GpuError::Shape {
                    texture: c.to.name().to_owned(),
                    message: copy_described(c, e.message),
                })?;
                let (from, to) = (CopyEnd { origin: region.from, ..from }, CopyEnd { origin: region.to, ..to });
                Ok(CopyOp::Textures { from, to, extent: (region.extent.0, region.extent.1, layers) })
            }
            CopyKind::Buffers => {
                let ((from, a), (to, b)) = (buffer(&c.from)?, buffer(&c.to)?);
                let r = c.byte_range(a, b).map_err(shape)?;
                Ok(CopyOp::Buffers { from: (from, r.from), to: (to, r.to), bytes: r.bytes })
            }
            kind => {
                let to_texture = kind == CopyKind::BufferToTexture;
                let (texture_end, buffer_end) = if to_texture { (&c.to, &c.from) } else { (&c.from, &c.to) };
                let (texture, level, layers) = end(texture_end)?;
                let t = lookup(&self.compiled.graph.textures, "texture", texture_end.name())?;
                let block = texel_bytes(&self.compiled.graph.desc.textures[t])
                    .map_err(|m| GpuError::Shape { texture: texture_end.name().to_owned(), message: m })?;
                let (buffer, bytes) = buffer(buffer_end)?;
                let rows = c.texel_rows(level, block, layers, bytes).map_err(shape)?;
                let layout = wgpu::TexelCopyBufferLayout {
                    offset: rows.offset,
                    bytes_per_row: Some(rows.bytes_per_row),
                    rows_per_image: Some(rows.rows_per_image),
                };
                let texture = CopyEnd { origin: rows.region.from, ..texture };
                let extent = (rows.region.extent.0, rows.region.extent.1, layers);
                Ok(CopyOp::Rows { buffer, layout, texture, extent, to_texture })
            }
        }
    }

    /// Logical texture `t`'s physical texture: this parity's copy of a history texture, the
    /// memory slot's texture, or an image.
    fn physical(&self, t: usize) -> Option<wgpu::Texture> {
        if let Some(copies) = self.history.get(t).and_then(Option::as_ref) {
            return Some(copies[self.parity].texture.clone());
        }
        self.textures[t].as_ref().or(self.images[t].as_ref()).map(|x| x.texture.clone())
    }
}

/// Records a copy.
pub(super) fn record_copy(encoder: &mut wgpu::CommandEncoder, op: &CopyOp) {
    fn info(e: &CopyEnd) -> wgpu::TexelCopyTextureInfo<'_> {
        wgpu::TexelCopyTextureInfo {
            texture: &e.texture,
            mip_level: e.mip,
            origin: wgpu::Origin3d { x: e.origin.0, y: e.origin.1, z: e.layer },
            aspect: wgpu::TextureAspect::All,
        }
    }
    let size = |e: (u32, u32, u32)| wgpu::Extent3d { width: e.0, height: e.1, depth_or_array_layers: e.2 };
    match op {
        CopyOp::Textures { from, to, extent } => encoder.copy_texture_to_texture(info(from), info(to), size(*extent)),
        CopyOp::Buffers { from, to, bytes } => encoder.copy_buffer_to_buffer(&from.0, from.1, &to.0, to.1, *bytes),
        CopyOp::Rows { buffer, layout, texture, extent, to_texture } => {
            let b = wgpu::TexelCopyBufferInfo { buffer, layout: *layout };
            if *to_texture {
                encoder.copy_buffer_to_texture(b, info(texture), size(*extent));
            } else {
                encoder.copy_texture_to_buffer(info(texture), b, size(*extent));
            }
        }
    }
}
