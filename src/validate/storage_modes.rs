//! How much of its view a storage-texture write covers, from the shader's access and the
//! pass's dispatch: the whole view (a write-only binding dispatched over all of it), a part
//! (a dispatch that may not reach every texel, a fragment shader's writes), or a
//! read-modify-write (`read_write` access). The scheduler orders the last two as loads, and
//! memory reuse keeps a texture that only parts are written of out of shared memory, so the
//! texels no pass writes never hold another texture's contents.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::desc::{
    mip_extent, Dimension, Dispatch, GraphDesc, PassDesc, PipelineDesc, SizeDesc, TextureDesc, ViewDesc, ViewUse,
};
use crate::diag::Diagnostics;
use crate::plan::WriteMode;
use crate::shader::{BindingKind, ShaderInfo};

/// What the scheduler needs of a graph's shaders to judge storage writes.
pub(super) struct StorageModes<'a> {
    pub desc: &'a GraphDesc,
    pub shader_paths: &'a [PathBuf],
    pub shaders: &'a BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>>,
}

impl StorageModes<'_> {
    /// The write mode of pass `p`'s storage input at `binding` (group 0) into `tex`'s `view`.
    /// Without the shader (not loaded, or another error already reported), a whole write.
    pub fn mode(&self, p: usize, binding: u32, tex: &TextureDesc, view: &ViewDesc) -> WriteMode {
        let pass = &self.desc.passes[p];
        let Some((index, pipeline)) =
            pass.pipeline().and_then(|name| self.desc.pipelines.iter().enumerate().find(|(_, q)| q.name() == name))
        else {
            return WriteMode::Clear;
        };
        let Some(Ok(shader)) = self.shader_paths.get(index).and_then(|s| self.shaders.get(s)) else {
            return WriteMode::Clear;
        };
        match shader.bindings.get(&(0, binding)).map(|b| &b.kind) {
            Some(BindingKind::StorageTexture { access, .. }) if access.contains(naga::StorageAccess::LOAD) => {
                WriteMode::Load
            }
            Some(BindingKind::StorageTexture { .. }) => match (pass, pipeline) {
                (PassDesc::Compute(c), PipelineDesc::Compute(cp)) => {
                    let workgroup = shader.entry_points.iter().find(|e| e.name == cp.entry).map(|e| e.workgroup_size);
                    covers(&c.dispatch, workgroup, tex, view)
                }
                // A fragment shader writes where fragments are.
                _ => WriteMode::Partial,
            },
            _ => WriteMode::Clear,
        }
    }
}

/// Whether a dispatch reaches every texel of one level of one layer of `tex`.
fn covers(dispatch: &Dispatch, workgroup: Option<[u32; 3]>, tex: &TextureDesc, view: &ViewDesc) -> WriteMode {
    let Ok(v) = view.resolve(tex, ViewUse::Storage) else { return WriteMode::Clear };
    let flat = v.layers.1 == 1 && tex.dimension != Dimension::D3;
    let whole = match dispatch {
        Dispatch::Cover { texture, mip, .. } => flat && *texture == tex.name && *mip == v.mips.0,
        Dispatch::Fixed(x, y, z) => match (tex.size, workgroup) {
            (SizeDesc::Fixed(w, h), Some([gx, gy, gz])) => {
                let (ew, eh) = mip_extent((w, h), v.mips.0);
                let depth = if tex.dimension == Dimension::D3 { tex.layer_count() } else { v.layers.1 };
                let reach = |n: u32, g: u32| u64::from(n) * u64::from(g);
                reach(*x, gx) >= u64::from(ew) && reach(*y, gy) >= u64::from(eh) && reach(*z, gz) >= u64::from(depth)
            }
            _ => false,
        },
        Dispatch::Indirect { .. } => false,
    };
    if whole {
        WriteMode::Clear
    } else {
        WriteMode::Partial
    }
}
