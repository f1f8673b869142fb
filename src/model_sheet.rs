//! A folder of glTF files as one labelled picture: each file drawn as a scene of its own
//! through a graph (its own cameras and lights, or the defaults a glTF scene gets), one tile
//! each; a file that cannot be drawn gets a dark red tile with its first error's code, so a
//! whole set can be looked at, and its failures found, at once (`tidegraph sheet DIR`).

use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};

use crate::compose::Settings;
use crate::gpu::{Frame, GpuContext, GpuError, RenderOptions, Renderer};

/// The `.gltf` and `.glb` files directly in `dir`, sorted by name.
pub fn gltf_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && crate::scene_file::is_gltf(p))
        .collect();
    files.sort();
    Ok(files)
}

/// One tile: `file` drawn by `graph` at `size`, labelled with the file's name; or, where it
/// does not compile or render, a dark red tile labelled with the first error's code.
pub fn model_tile(
    ctx: &GpuContext,
    graph: &Path,
    file: &Path,
    size: (u32, u32),
    settings: &Settings,
) -> (String, RgbaImage) {
    let name = file.file_name().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned());
    let failed =
        |why: String| (format!("{name}: {why}"), RgbaImage::from_pixel(size.0, size.1, Rgba([90, 16, 16, 255])));
    let compiled = match crate::compile::compile_with(graph, Some(file), settings) {
        Ok(c) => c,
        Err(e) => {
            return failed(e.0.iter().find(|d| !d.code.is_warning()).map_or("error".into(), |d| d.code.to_string()))
        }
    };
    let options = RenderOptions::for_adapter(&ctx.info);
    let frame = Frame { time: 0.0, camera: None };
    let drawn: Result<RgbaImage, GpuError> = Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, options)
        .and_then(|mut r| crate::headless::render_frame(ctx, &mut r, &frame));
    match drawn {
        Ok(img) => (name, img),
        Err(e) => failed(e.to_string().chars().take(24).collect()),
    }
}

/// Every glTF file of `dir` as a tile of one contact sheet, tiles of `tile` pixels.
pub fn model_sheet(
    ctx: &GpuContext,
    graph: &Path,
    dir: &Path,
    tile: (u32, u32),
    settings: &Settings,
) -> std::io::Result<(RgbaImage, usize)> {
    let files = gltf_files(dir)?;
    let tiles: Vec<(String, RgbaImage)> = files.iter().map(|f| model_tile(ctx, graph, f, tile, settings)).collect();
    Ok((crate::contact_sheet::contact_sheet_with(&tiles, tile), tiles.len()))
}
