//! The web viewer's entry point (wasm-bindgen): a graph loaded by URL, its files fetched over
//! HTTP, rendered into a canvas through WebGPU with an orbit camera and the time running.
//! Reloads fetch every file again and rebuild beside the running state, which keeps drawing
//! on failure. Messages are the native ones, with paths relative to the base URL.

mod fetch;

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use wasm_bindgen::prelude::*;

use crate::compile::{compile, Compiled};
use crate::gpu::{Blitter, Frame, GpuContext, RenderOptions, Renderer};
use crate::scene::Orbit;
use crate::source::MemorySource;

/// The viewer the page drives: it calls [`Viewer::frame`] every animation frame and forwards
/// input.
#[wasm_bindgen]
pub struct Viewer(Rc<RefCell<State>>);

struct State {
    /// Kept: in the browser, the device is lost when its instance goes.
    _instance: wgpu::Instance,
    ctx: GpuContext,
    /// `None` for a page that only reads frames back: headless Chromium without a GPU
    /// cannot present a WebGPU canvas (its swap chain's shared images are missing).
    surface: Option<wgpu::Surface<'static>>,
    config: wgpu::SurfaceConfiguration,
    /// The canvas is configured in a plain format and drawn through an sRGB view of it.
    view_format: wgpu::TextureFormat,
    blit: Blitter,
    bind: Option<wgpu::BindGroup>,
    graph: PathBuf,
    base: String,
    source: Rc<MemorySource>,
    renderer: Option<Renderer>,
    /// The last load's or reload's failure, while the files are still broken.
    error: Option<String>,
    /// Errors the device reported outside error scopes: every one seen, and those the page
    /// has not taken yet (each is said once).
    gpu_seen: Vec<String>,
    gpu_errors: Vec<String>,
    shown: usize,
    shown_name: String,
    /// `None` until the user moves: the scene's own camera, exactly as `render` draws it.
    orbit: Option<Orbit>,
    time: f32,
    paused: bool,
    last_ms: Option<f64>,
}

/// Opens WebGPU on `canvas` and loads `graph` (a path relative to `base`, the URL the graph's
/// paths resolve against). With `present` false nothing is drawn into the canvas (its size is
/// still the output's), for pages that only read frames back. Fails only when there is no
/// WebGPU or no device; a graph that does not load gives a viewer whose [`Viewer::error`]
/// holds the diagnostics.
#[wasm_bindgen]
pub async fn start(
    canvas: web_sys::HtmlCanvasElement,
    graph: String,
    base: String,
    present: bool,
) -> Result<Viewer, JsValue> {
    if !wgpu::util::is_browser_webgpu_supported().await {
        return Err(JsValue::from_str(
            "this browser has no WebGPU (navigator.gpu is missing or gives no adapter); Chromium needs --enable-unsafe-webgpu on Linux",
        ));
    }
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::BROWSER_WEBGPU;
    let instance = wgpu::Instance::new(desc);
    let (width, height) = (canvas.width().max(1), canvas.height().max(1));
    let surface = match present {
        true => Some(
            instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
                .map_err(|e| JsValue::from_str(&format!("cannot draw into the canvas: {e}")))?,
        ),
        false => None,
    };
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions { compatible_surface: surface.as_ref(), ..Default::default() })
        .await
        .map_err(|e| JsValue::from_str(&format!("no WebGPU adapter: {e}")))?;
    let ctx = GpuContext::open(adapter).await.map_err(|e| JsValue::from_str(&e.to_string()))?;
    let caps = surface.as_ref().map(|s| s.get_capabilities(&ctx.adapter)).unwrap_or_default();
    let format = match &surface {
        Some(_) => caps.formats.first().copied().ok_or_else(|| JsValue::from_str("the canvas offers no format"))?,
        None => wgpu::TextureFormat::Rgba8Unorm,
    };
    let view_format = format.add_srgb_suffix();
    let config = wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        width,
        height,
        present_mode: wgpu::PresentMode::Fifo,
        desired_maximum_frame_latency: 2,
        alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
        view_formats: if view_format == format { vec![] } else { vec![view_format] },
        color_space: Default::default(),
    };
    if let Some(surface) = &surface {
        surface.configure(&ctx.device, &config);
    }
    web_sys::console::log_1(&format!("tidegraph: adapter {}", ctx.describe()).into());
    let blit = Blitter::new(&ctx.device, view_format);
    let state = State {
        _instance: instance,
        ctx,
        surface,
        config,
        view_format,
        blit,
        bind: None,
        graph: crate::source::normalize(Path::new(&graph)),
        base,
        source: Rc::new(MemorySource::default()),
        renderer: None,
        error: None,
        gpu_seen: Vec::new(),
        gpu_errors: Vec::new(),
        shown: 0,
        shown_name: String::new(),
        orbit: None,
        time: 0.0,
        paused: false,
        last_ms: None,
    };
    let viewer = Viewer(Rc::new(RefCell::new(state)));
    viewer.load(None).await;
    Ok(viewer)
}

#[wasm_bindgen]
impl Viewer {
    /// Fetches every file again and, where any changed (or the last load failed), compiles and
    /// rebuilds beside the running state; a failure keeps it. Resolves to whether a new state
    /// is running.
    pub async fn reload(&self) -> bool {
        let (old, base) = {
            let s = self.0.borrow();
            (s.source.clone(), s.base.clone())
        };
        let fresh = Rc::new(MemorySource::default());
        fetch::fetch_all(&fresh, &base, &old.paths()).await;
        let changed = old.paths().iter().any(|p| old.get(p) != fresh.get(p));
        let failing = self.0.borrow().error.is_some();
        if !changed && !failing {
            return false;
        }
        self.load(Some(fresh)).await
    }

    /// Advances the clock to `now_ms` (the page's animation time) and draws a frame.
    pub fn frame(&self, now_ms: f64) {
        let mut s = self.0.borrow_mut();
        if let Some(last) = s.last_ms {
            if !s.paused {
                s.time += ((now_ms - last) / 1000.0).max(0.0) as f32;
            }
        }
        s.last_ms = Some(now_ms);
        s.draw();
    }

    /// Shows the next texture of the graph (the output first); returns its name.
    pub fn next_texture(&self) -> String {
        let mut s = self.0.borrow_mut();
        s.shown += 1;
        s.rebind();
        s.shown_name.clone()
    }

    /// Orbits by a mouse drag of `dx`, `dy` pixels.
    pub fn drag(&self, dx: f32, dy: f32) {
        let mut s = self.0.borrow_mut();
        let home = s.home_camera();
        s.orbit.get_or_insert_with(|| Orbit::from(&home)).drag(dx, dy);
    }

    /// Zooms by wheel lines (positive: closer).
    pub fn zoom(&self, lines: f32) {
        let mut s = self.0.borrow_mut();
        let home = s.home_camera();
        s.orbit.get_or_insert_with(|| Orbit::from(&home)).zoom(lines);
    }

    /// Back to the scene's camera.
    pub fn reset_camera(&self) {
        self.0.borrow_mut().orbit = None;
    }

    /// Pauses or resumes the clock.
    pub fn set_paused(&self, paused: bool) {
        self.0.borrow_mut().paused = paused;
    }

    /// Sets the clock, in seconds.
    pub fn set_time(&self, seconds: f32) {
        self.0.borrow_mut().time = seconds;
    }

    /// Resizes the canvas's drawing and the graph's output.
    pub fn resize(&self, width: u32, height: u32) {
        let mut s = self.0.borrow_mut();
        let (w, h) = (width.max(1), height.max(1));
        s.config.width = w;
        s.config.height = h;
        if let Some(surface) = &s.surface {
            surface.configure(&s.ctx.device, &s.config);
        }
        let State { renderer, ctx, error, .. } = &mut *s;
        if let Some(r) = renderer {
            if let Err(e) = r.resize(&ctx.device, (w, h)) {
                *error = Some(e.to_string());
            }
        }
        s.rebind();
    }

    /// The diagnostics of the last failed load or reload, while the files are broken.
    pub fn error(&self) -> Option<String> {
        self.0.borrow().error.clone()
    }

    /// Errors the device reported since the last call (each once).
    pub fn take_gpu_errors(&self) -> Vec<String> {
        std::mem::take(&mut self.0.borrow_mut().gpu_errors)
    }

    /// Whether a graph is running.
    pub fn running(&self) -> bool {
        self.0.borrow().renderer.is_some()
    }

    /// One line: what is shown, the time, and the adapter.
    pub fn status(&self) -> String {
        let s = self.0.borrow();
        format!(
            "{} | showing {} (Tab) | t = {:.1} s{} | {}",
            s.graph.display(),
            if s.shown_name.is_empty() { "nothing" } else { &s.shown_name },
            s.time,
            if s.paused { " (paused)" } else { "" },
            s.ctx.describe()
        )
    }

    /// The adapter's name, type and backend, and the optional features tidegraph uses that it
    /// lacks (what degrades without them).
    pub fn adapter(&self) -> String {
        let s = self.0.borrow();
        let features = s.ctx.device.features();
        let mut line = s.ctx.describe();
        if !features.contains(wgpu::Features::CLIP_DISTANCES) {
            line.push_str("; no `clip-distances`: clip planes use the shaders' discard fallback");
        }
        if !features.contains(wgpu::Features::TIMESTAMP_QUERY) {
            line.push_str("; no `timestamp-query`: no GPU timings");
        }
        line
    }

    /// Every file the running graph was built from, as URLs.
    pub fn files(&self) -> Vec<String> {
        let s = self.0.borrow();
        s.source.paths().iter().map(|p| fetch::url_of(&s.base, p)).collect()
    }

    /// Reads the graph's output texture back as 8-bit RGBA, as `tidegraph render` writes it:
    /// `{ width, height, rgba }`.
    pub async fn read_output(&self) -> Result<JsValue, JsValue> {
        let (device, queue, texture) = {
            let s = self.0.borrow();
            let r = s.renderer.as_ref().ok_or_else(|| JsValue::from_str("no graph is running"))?;
            let output = &r.compiled().graph.desc.output;
            let texture = r.texture(output).ok_or_else(|| JsValue::from_str("the output texture is not allocated"))?;
            (s.ctx.device.clone(), s.ctx.queue.clone(), texture.clone())
        };
        let image = crate::gpu::read_colour_texture(&device, &queue, &texture).await.map_err(|e| {
            // The device's own account of why, where it gave one.
            let said = self.0.borrow().ctx.take_uncaptured();
            JsValue::from_str(&std::iter::once(e.to_string()).chain(said).collect::<Vec<_>>().join("; wgpu reported: "))
        })?;
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"width".into(), &image.width().into())?;
        js_sys::Reflect::set(&out, &"height".into(), &image.height().into())?;
        js_sys::Reflect::set(&out, &"rgba".into(), &js_sys::Uint8Array::from(image.as_raw().as_slice()).into())?;
        Ok(out.into())
    }
}

impl Viewer {
    /// Fetches what the graph names into `fresh` (a new source; `None` for the first load),
    /// compiles and builds, and swaps the new state in on success.
    async fn load(&self, fresh: Option<Rc<MemorySource>>) -> bool {
        let (source, base, graph) = {
            let s = self.0.borrow();
            (fresh.unwrap_or_else(|| s.source.clone()), s.base.clone(), s.graph.clone())
        };
        let state = self.0.clone();
        let result = fetch::until_complete(&source, &base, || {
            let s = state.borrow();
            let compiled = compile(&graph, None).map_err(|d| d.to_string())?;
            missing_features(&compiled, &s.ctx)?;
            match &s.renderer {
                Some(previous) => previous.rebuild(&s.ctx.device, &s.ctx.queue, compiled),
                None => {
                    let size = (s.config.width, s.config.height);
                    // Every texture keeps its own memory and is sampleable, so any can be shown.
                    let options =
                        RenderOptions { reuse: false, inspectable: true, ..RenderOptions::for_adapter(&s.ctx.info) };
                    Renderer::with_options(&s.ctx.device, &s.ctx.queue, compiled, size, options)
                }
            }
            .map_err(|e| e.to_string())
        })
        .await;
        let mut s = self.0.borrow_mut();
        let ok = match result {
            Ok(renderer) => {
                s.renderer = Some(renderer);
                s.source = source;
                s.error = None;
                true
            }
            Err(message) => {
                web_sys::console::error_1(&message.clone().into());
                s.error = Some(message);
                false
            }
        };
        s.rebind();
        ok
    }
}

/// The device features the graph's texture formats need and the adapter lacks, named as
/// WebGPU names them.
fn missing_features(compiled: &Compiled, ctx: &GpuContext) -> Result<(), String> {
    let have = ctx.device.features();
    let mut lacking = Vec::new();
    for t in &compiled.graph.desc.textures {
        let need = t.format.to_wgpu().required_features();
        if !have.contains(need) {
            let names: Vec<String> =
                (need - have).iter_names().map(|(n, _)| n.to_lowercase().replace('_', "-")).collect();
            lacking.push(format!("texture `{}` ({:?}) needs `{}`", t.name, t.format, names.join("`, `")));
        }
    }
    if lacking.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{}: error: the adapter `{}` lacks features the graph needs: {}",
        compiled.graph.path.display(),
        ctx.info.name,
        lacking.join("; ")
    ))
}

impl State {
    fn home_camera(&self) -> crate::scene::Camera {
        self.renderer.as_ref().and_then(|r| r.compiled().scene.cameras.first().cloned()).unwrap_or_default()
    }

    /// The textures that can be shown: the output first, then the others in file order.
    fn names(&self) -> Vec<String> {
        let Some(r) = &self.renderer else { return Vec::new() };
        let g = &r.compiled().graph;
        let output = g.desc.output.clone();
        std::iter::once(output.clone())
            .chain(g.desc.textures.iter().map(|t| t.name.clone()).filter(|n| *n != output))
            .filter(|n| r.texture(n).is_some_and(|t| t.sample_count() == 1))
            .collect()
    }

    fn rebind(&mut self) {
        let names = self.names();
        self.shown %= names.len().max(1);
        self.shown_name = names.get(self.shown).cloned().unwrap_or_default();
        let alarm = self.error.is_some();
        self.bind = match &self.renderer {
            Some(r) => {
                names.get(self.shown).and_then(|n| r.texture(n)).map(|t| self.blit.bind(&self.ctx.device, t, alarm))
            }
            None => None,
        };
    }

    fn draw(&mut self) {
        let Some(renderer) = self.renderer.as_mut() else { return };
        let target = match &self.surface {
            Some(surface) => match surface.get_current_texture() {
                wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some(t),
                wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                    surface.configure(&self.ctx.device, &self.config);
                    return;
                }
                _ => return,
            },
            None => None,
        };
        let camera = self.orbit.as_ref().map(|o| {
            let base = renderer.compiled().scene.cameras.first().cloned().unwrap_or_default();
            o.camera(&base)
        });
        let frame = Frame { time: self.time, camera };
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        renderer.render(&self.ctx.queue, &mut encoder, &frame, None);
        let view = target.as_ref().map(|t| {
            t.texture.create_view(&wgpu::TextureViewDescriptor { format: Some(self.view_format), ..Default::default() })
        });
        if let (Some(bind), Some(view)) = (&self.bind, &view) {
            self.blit.draw(&mut encoder, view, bind);
        }
        self.ctx.queue.submit([encoder.finish()]);
        if let Some(t) = target {
            self.ctx.queue.present(t);
        }
        for e in self.ctx.take_uncaptured() {
            if !self.gpu_seen.contains(&e) {
                web_sys::console::error_1(&format!("wgpu reported: {e}").into());
                self.gpu_seen.push(e.clone());
                self.gpu_errors.push(e);
            }
        }
    }
}
