//! Rendering without a window: one frame to an image, texture dumps, atomic PNG writes.

use std::path::{Path, PathBuf};

use crate::compile::Compiled;
use crate::gpu::{read_texture, Frame, GpuContext, GpuError, Image, RenderOptions, Renderer};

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

/// Writes every allocated, single-sampled texture of the graph as `DIR/<name>.png` (depth
/// as greyscale). Returns the files written.
pub fn dump_textures(ctx: &GpuContext, renderer: &Renderer, dir: &Path) -> Result<Vec<PathBuf>, DumpError> {
    std::fs::create_dir_all(dir).map_err(|source| DumpError::Io { path: dir.to_path_buf(), source })?;
    let mut written = Vec::new();
    for t in &renderer.compiled().graph.desc.textures {
        let Some(texture) = renderer.texture(&t.name) else { continue };
        if texture.sample_count() != 1 {
            continue;
        }
        let image = read_texture(&ctx.device, &ctx.queue, texture)?;
        let path = dir.join(format!("{}.png", t.name));
        write_png(&path, &image).map_err(|source| DumpError::Io { path: path.clone(), source })?;
        written.push(path);
    }
    Ok(written)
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
