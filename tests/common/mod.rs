//! Shared by the integration tests: the GPU (which never passes silently when missing), temp
//! graphs, and image helpers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use tidegraph::gpu::{GpuContext, Image, RenderOptions, Renderer};
use tidegraph::headless::{read_named, render_frame};
use tidegraph::Frame;

/// Set to `1` when building the tests to report GPU tests as skipped instead of failing where
/// no adapter exists: `build.rs` then sets the `tidegraph_skip_gpu` cfg, under which every GPU
/// test carries `#[ignore]` with its reason, and cargo lists it as ignored.
pub const SKIP_ENV: &str = "TIDEGRAPH_SKIP_GPU_TESTS";

/// A shader that draws each object in its material colour, for tests that find objects by
/// their colour.
pub const FLAT_WGSL: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@vertex fn vs_main(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return frame.view_proj * object.world * vec4f(position, 1.0);
}
@fragment fn fs_main() -> @location(0) vec4f { return object.color; }
"#;

/// A graph of one render pass drawing into a `size` Rgba8Unorm target with depth: `shader`
/// (reading positions at location 0, with `Frame` and `Object`), the colour target loaded with
/// `load`, and `draw` as the pass's `draw` and any fields after it.
pub fn draw_graph(shader: &str, size: (u32, u32), load: &str, draw: &str) -> String {
    format!(
        r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed({w}, {h})), (name: "depth", format: Depth32Float, size: Fixed({w}, {h}))],
    pipelines: [Render(name: "p", shader: "{shader}", depth: (format: Depth32Float),
        vertex_layout: Attributes([(semantic: Position, location: 0)]),
        targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object])],
    passes: [Render(name: "draw", pipeline: "p", color: [(texture: "frame", load: {load})], depth: (texture: "depth"), draw: {draw})],
)"#,
        w = size.0,
        h = size.1
    )
}

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shared device. Without an adapter this panics, unless `TIDEGRAPH_SKIP_GPU_TESTS=1`
/// asks to skip (then the GPU tests are ignored; one run anyway with `--ignored` returns
/// early, which is printed).
pub fn gpu() -> Option<&'static GpuContext> {
    static CTX: OnceLock<Result<GpuContext, String>> = OnceLock::new();
    match CTX.get_or_init(|| GpuContext::headless().map_err(|e| e.to_string())) {
        Ok(ctx) => Some(ctx),
        Err(e) if std::env::var(SKIP_ENV).as_deref() == Ok("1") => {
            eprintln!("SKIPPED (no GPU adapter, {SKIP_ENV}=1): {e}");
            None
        }
        Err(e) => {
            panic!("no GPU adapter for a rendering test: {e}\n(set {SKIP_ENV}=1 to report these tests as skipped)")
        }
    }
}

#[macro_export]
macro_rules! gpu_or_skip {
    () => {
        match common::gpu() {
            Some(g) => g,
            None => return,
        }
    };
}

/// Compiles a graph, panicking with its diagnostics if it is invalid.
pub fn compile(graph: &Path, scene: Option<&Path>) -> tidegraph::Compiled {
    tidegraph::compile(graph, scene).unwrap_or_else(|e| panic!("{}: {e}", graph.display()))
}

/// Renders one frame; returns the renderer (to read other textures) and the output. Memory
/// reuse is off so that every intermediate texture can be read; `memory.rs` checks that reuse
/// changes no pixel.
pub fn render(ctx: &GpuContext, graph: &Path, scene: Option<&Path>, size: (u32, u32), time: f32) -> (Renderer, Image) {
    render_with(ctx, compile(graph, scene), size, time, RenderOptions { reuse: false, ..Default::default() })
}

pub fn render_with(
    ctx: &GpuContext,
    compiled: tidegraph::Compiled,
    size: (u32, u32),
    time: f32,
    options: RenderOptions,
) -> (Renderer, Image) {
    let mut r =
        Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, options).unwrap_or_else(|e| panic!("{e}"));
    let img = render_frame(ctx, &mut r, &Frame { time, camera: None }).unwrap_or_else(|e| panic!("{e}"));
    (r, img)
}

pub fn texture(ctx: &GpuContext, r: &Renderer, name: &str) -> Image {
    read_named(ctx, r, name).unwrap_or_else(|e| panic!("{e}"))
}

/// A graph written into a temporary directory, with `{repo}` replaced by this repository's
/// path (so it can reach the shipped shaders and assets).
pub struct TempGraph {
    pub dir: tempfile::TempDir,
    pub path: PathBuf,
}

pub fn temp_files(files: &[(&str, &str)]) -> TempGraph {
    let dir = tempfile::tempdir().unwrap();
    let root = repo().display().to_string();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text.replace("{repo}", &root)).unwrap();
    }
    let path = dir.path().join(files[0].0);
    TempGraph { dir, path }
}

/// A copy of the shipped project: graphs/, shaders/, assets/ and the project file, so that
/// files can be edited or broken where the graphs find them.
pub fn project_copy() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for sub in [
        "graphs",
        "shaders",
        "shaders/modules",
        "assets/scenes",
        "assets/textures",
        "assets/models",
        "assets/models/harbour",
    ] {
        std::fs::create_dir_all(dir.path().join(sub)).unwrap();
        for e in std::fs::read_dir(repo().join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                continue;
            }
            std::fs::copy(&p, dir.path().join(sub).join(p.file_name().unwrap())).unwrap();
        }
    }
    std::fs::copy(repo().join("tidegraph.ron"), dir.path().join("tidegraph.ron")).unwrap();
    dir
}

/// A shipped graph with some text replaced, its relative paths made absolute.
pub fn shipped_variant(graph: &str, edits: &[(&str, &str)]) -> TempGraph {
    let mut text = std::fs::read_to_string(repo().join("graphs").join(graph)).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "`{from}` is not in {graph}");
        text = text.replace(from, to);
    }
    let text = text.replace("\"../", "\"{repo}/");
    temp_files(&[(graph, &text)])
}

/// Pixels that are clearly red.
pub fn red_pixels(img: &Image) -> Vec<(u32, u32)> {
    img.enumerate_pixels()
        .filter(|(_, _, p)| {
            p[0] > 90 && u32::from(p[0]) > 2 * u32::from(p[1]) + 20 && u32::from(p[0]) > 2 * u32::from(p[2]) + 20
        })
        .map(|(x, y, _)| (x, y))
        .collect()
}

pub fn centroid(pixels: &[(u32, u32)]) -> (f32, f32) {
    let n = pixels.len().max(1) as f32;
    let (sx, sy) = pixels.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x as f32, b + y as f32));
    (sx / n, sy / n)
}

pub fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
}

/// Number of distinct colours (to tell a picture from a flat fill).
pub fn distinct_colors(img: &Image) -> usize {
    let mut set = std::collections::HashSet::new();
    for p in img.pixels() {
        set.insert(p.0);
    }
    set.len()
}

/// Base colour, unlit, through the material's own sampler (`base_color` at group 1,
/// bindings 2 and 3), reading positions at location 0 and uv0 at location 3.
pub const UNLIT_WGSL: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
@group(1) @binding(2) var base_map: texture_2d<f32>;
@group(1) @binding(3) var base_sampler: sampler;
struct VsIn { @location(0) position: vec3f, @location(3) uv: vec2f }
struct VsOut { @builtin(position) clip: vec4f, @location(0) uv: vec2f }
@vertex fn vs_main(v: VsIn) -> VsOut {
    return VsOut(frame.view_proj * object.world * vec4f(v.position, 1.0), v.uv);
}
@fragment fn fs_main(in: VsOut) -> @location(0) vec4f {
    return vec4f(textureSample(base_map, base_sampler, in.uv).rgb, 1.0);
}
"#;

/// The pixels' bounds as (min x, min y, max x, max y), pixel edges included.
pub fn pixel_bounds(pixels: &[(u32, u32)]) -> [f32; 4] {
    let f = |s: fn(&(u32, u32)) -> u32, max: bool| {
        let v = pixels.iter().map(s);
        (if max { v.max().unwrap() + 1 } else { v.min().unwrap() }) as f32
    };
    [f(|p| p.0, false), f(|p| p.1, false), f(|p| p.0, true), f(|p| p.1, true)]
}

/// Whether bounds `got` lie inside `want`, give or take `slack` pixels.
pub fn inside(got: [f32; 4], want: [f32; 4], slack: f32) -> bool {
    got[0] >= want[0] - slack && got[1] >= want[1] - slack && got[2] <= want[2] + slack && got[3] <= want[3] + slack
}

/// A device of `shared`'s adapter, features and limits that writes wgpu's API trace into
/// `dir`.
pub fn traced_device(shared: &GpuContext, dir: &Path) -> (wgpu::Device, wgpu::Queue) {
    pollster::block_on(shared.adapter.request_device(&wgpu::DeviceDescriptor {
        required_features: shared.device.features(),
        required_limits: shared.device.limits(),
        trace: wgpu::Trace::Directory(dir.to_path_buf()),
        ..Default::default()
    }))
    .unwrap()
}

/// The actions of the API trace in `dir`, each with its bytes where it is a `WriteBuffer`.
/// Each action starts a line of its own, unindented after the opening bracket's line.
pub fn trace_actions(dir: &Path) -> Vec<(String, u64)> {
    let text = std::fs::read_to_string(dir.join("trace.ron")).unwrap_or_default();
    let mut out: Vec<(String, u64)> = Vec::new();
    for l in text.lines() {
        if !l.starts_with(' ') && !l.starts_with('[') && !l.starts_with(']') && !l.is_empty() {
            out.push((l.split(['(', ' ', '{', ',']).next().unwrap_or("").to_owned(), 0));
        } else if let (Some(last), Some(size)) = (out.last_mut(), l.trim().strip_prefix("size: ")) {
            if last.0 == "WriteBuffer" {
                last.1 = size.trim_end_matches(',').parse().unwrap_or(0);
            }
        }
    }
    out
}
