//! Copy passes on the device: the region resolved at this output size (checked here where
//! validation could not know the sizes), recorded as one texture-to-texture copy.

use super::error::lookup;
use super::renderer::Renderer;
use super::GpuError;
use crate::desc::{mip_extent, CopyPassDesc, ViewUse};
use crate::validate::copy_described;

/// One end of a copy: the physical texture (this parity's copy of a history texture), its mip
/// level, corner and first layer.
pub(super) struct CopyEnd {
    texture: wgpu::Texture,
    mip: u32,
    origin: (u32, u32),
    layer: u32,
}

/// A copy, ready to record.
pub(super) struct CopyOp {
    from: CopyEnd,
    to: CopyEnd,
    /// Width, height and layers.
    extent: (u32, u32, u32),
}

impl Renderer {
    /// A copy pass's ends and region at this output size and parity.
    pub(super) fn copy_op(&self, c: &CopyPassDesc) -> Result<CopyOp, GpuError> {
        let g = &self.compiled.graph;
        let end = |e: &crate::desc::CopyEnd| -> Result<(CopyEnd, (u32, u32), u32), GpuError> {
            let t = lookup(&g.textures, "texture", e.texture())?;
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
        let (from, a, layers) = end(&c.from)?;
        let (to, b, _) = end(&c.to)?;
        let depth = from.texture.format().is_depth_stencil_format();
        let region = c.region(a, b, depth).map_err(|e| GpuError::Shape {
            texture: c.to.texture().to_owned(),
            message: copy_described(c, e.message),
        })?;
        let (from, to) = (CopyEnd { origin: region.from, ..from }, CopyEnd { origin: region.to, ..to });
        Ok(CopyOp { from, to, extent: (region.extent.0, region.extent.1, layers) })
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
    encoder.copy_texture_to_texture(
        info(&op.from),
        info(&op.to),
        wgpu::Extent3d { width: op.extent.0, height: op.extent.1, depth_or_array_layers: op.extent.2 },
    );
}
