//! Rendering without a window: one frame to an image, texture dumps, atomic PNG writes.

use std::path::{Path, PathBuf};

use crate::compile::Compiled;
use crate::gpu::{read_texture, read_texture_at, Frame, GpuContext, GpuError, Image, Level, RenderOptions, Renderer};

/// Realizes `compiled` at `size`, renders one frame and reads the output back.
pub fn render_image(
    ctx: &GpuContext,
    compiled: Compiled,
    size: (u32, u32),
    frame: &Frame,
    options: RenderOptions,
) -> Result<(Renderer, Image), GpuError> {
    let mut renderer = Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, options)?;
    let image = render_frame(ctx, &mut renderer, frame)?;
    Ok((renderer, image))
}

/// Renders one frame with an existing renderer and reads the output back.
pub fn render_frame(ctx: &GpuContext, renderer: &mut Renderer, frame: &Frame) -> Result<Image, GpuError> {
    crate::gpu::scoped(&ctx.device, "rendering a frame", || {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(&ctx.queue, &mut encoder, frame, None);
        ctx.queue.submit([encoder.finish()]);
        Ok(())
    })?;
    let output = &renderer.compiled().graph.desc.output;
    let texture = renderer
        .texture(output)
        .ok_or_else(|| GpuError::Readback(output.clone(), "the output texture is not allocated".into()))?;
    read_texture(&ctx.device, &ctx.queue, texture)
}

/// Reads back one graph texture by name.
pub fn read_named(ctx: &GpuContext, renderer: &Renderer, name: &str) -> Result<Image, GpuError> {
    let texture = renderer
        .texture(name)
        .ok_or_else(|| GpuError::Readback(name.to_owned(), "no such allocated texture".into()))?;
    read_texture(&ctx.device, &ctx.queue, texture)
}

/// What a dump wrote, and the textures it could not write, with why.
#[derive(Debug, Default)]
pub struct Dump {
    /// The files written.
    pub written: Vec<PathBuf>,
    /// Textures left out: their name and why (multisampled, shared memory, a format that
    /// cannot be read back).
    pub skipped: Vec<(String, String)>,
}

/// Writes every allocated texture of the graph as `DIR/<name>.png` (depth as greyscale); a
/// texture of several mip levels or layers as one file per level and layer,
/// `<name>.mip<M>.png`, `<name>.layer<L>.png`, or `<name>.mip<M>.layer<L>.png` when it has
/// both (cube faces and the depth slices of a 3D texture count as layers); and all of them,
/// labelled, as `DIR/contact_sheet.png` (see [`crate::contact_sheet`]). A texture that
/// cannot be read is listed in [`Dump::skipped`] and the others still written; only a file
/// that cannot be written is an error.
pub fn dump_textures(ctx: &GpuContext, renderer: &Renderer, dir: &Path) -> Result<Dump, DumpError> {
    std::fs::create_dir_all(dir).map_err(|source| DumpError::Io { path: dir.to_path_buf(), source })?;
    let mut dump = Dump::default();
    let mut tiles = Vec::new();
    for t in &renderer.compiled().graph.desc.textures {
        let Some(texture) = renderer.texture(&t.name) else {
            dump.skipped.push((t.name.clone(), "not allocated, or shares its memory with another texture".into()));
            continue;
        };
        if texture.sample_count() != 1 {
            dump.skipped.push((t.name.clone(), "multisampled: dump its resolve target".into()));
            continue;
        }
        for (level, suffix) in levels(texture) {
            let image = match read_texture_at(&ctx.device, &ctx.queue, texture, level) {
                Ok(i) => i,
                Err(e) => {
                    dump.skipped.push((format!("{}{suffix}", t.name), e.to_string()));
                    continue;
                }
            };
            let path = dir.join(format!("{}{suffix}.png", t.name));
            write_png(&path, &image).map_err(|source| DumpError::Io { path: path.clone(), source })?;
            dump.written.push(path);
            tiles.push((format!("{}{suffix}", t.name), image));
        }
    }
    let path = dir.join("contact_sheet.png");
    write_png(&path, &crate::contact_sheet::contact_sheet(&tiles))
        .map_err(|source| DumpError::Io { path: path.clone(), source })?;
    dump.written.push(path);
    Ok(dump)
}

/// Every mip level of every layer of a texture, with its file name suffix.
pub fn levels(texture: &wgpu::Texture) -> Vec<(Level, String)> {
    let mips = texture.mip_level_count();
    let is_3d = texture.dimension() == wgpu::TextureDimension::D3;
    let mut out = Vec::new();
    for mip in 0..mips {
        let layers =
            if is_3d { (texture.depth_or_array_layers() >> mip).max(1) } else { texture.depth_or_array_layers() };
        let layered = texture.depth_or_array_layers() > 1;
        for layer in 0..layers {
            let suffix = match (mips > 1, layered) {
                (false, false) => String::new(),
                (true, false) => format!(".mip{mip}"),
                (false, true) => format!(".layer{layer}"),
                (true, true) => format!(".mip{mip}.layer{layer}"),
            };
            out.push((Level { mip, layer }, suffix));
        }
    }
    out
}

/// A failed dump.
#[derive(Debug, thiserror::Error)]
pub enum DumpError {
    /// Reading a texture back failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// Writing a file failed.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Writes a PNG atomically: to a temporary file beside it, then renamed over it, so the file
/// on disk is always a whole image.
pub fn write_png(path: &Path, image: &Image) -> std::io::Result<()> {
    let mut bytes = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).map_err(std::io::Error::other)?;
    write_atomic(path, &bytes)
}

/// Writes bytes atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
