//! `tidegraph view`: the graph in a window, every frame, with hot reload.
//!
//! Mouse drag orbits, the wheel zooms, W A S D Q E fly, Space pauses time, `.` steps it,
//! Tab cycles the texture shown (the output, then every texture of the graph), R resets the
//! camera, F1 hides the overlay, Escape quits. The overlay shows each pass's GPU and CPU
//! time; a failed reload shows its message there, and a red border, while the last good
//! frame keeps running.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::Vec3;
use tidegraph::gpu::{Blitter, GpuContext, RenderOptions};
use tidegraph::reload::{LiveGraph, ReloadOutcome, Watcher, DEFAULT_DEBOUNCE};
use tidegraph::scene::{Camera, Orbit};
use tidegraph::Frame;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use crate::overlay::{Overlay, Readout};
use crate::{EXIT_GPU, EXIT_USAGE};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: crate::GraphArgs,
}

pub fn run(args: Args) -> u8 {
    // Checked before a window opens, so a broken graph is reported in the terminal.
    let (graph, settings) = match args.input.open() {
        Ok((g, c)) => (g, c.settings),
        Err(code) => return code,
    };
    let headless_hint = format!(
        "without a display, render headless instead: tidegraph render --graph {} --out frame.png (add --watch to follow edits)",
        graph.display()
    );
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|x| !x.is_empty()));
    if cfg!(target_os = "linux") && !has_display {
        eprintln!(
            "error: no display to open a window on (neither DISPLAY nor WAYLAND_DISPLAY is set);\n{headless_hint}"
        );
        return EXIT_USAGE;
    }
    let event_loop = match EventLoop::new() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: cannot open a window ({e});\n{headless_hint}");
            return EXIT_USAGE;
        }
    };
    let mut app = App { graph, scene: args.input.scene, settings, state: None, failure: None };
    if let Err(e) = event_loop.run_app(&mut app) {
        eprintln!("error: the window's event loop failed: {e}");
        return EXIT_GPU;
    }
    match app.failure {
        Some(e) => {
            eprintln!("error: {e}");
            EXIT_GPU
        }
        None => 0,
    }
}

struct App {
    graph: PathBuf,
    scene: Option<PathBuf>,
    /// The graph's options, from the project file and `--set`.
    settings: tidegraph::Settings,
    state: Option<State>,
    failure: Option<String>,
}

struct State {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    ctx: GpuContext,
    live: LiveGraph,
    watcher: Watcher,
    blit: Blitter,
    bind: Option<wgpu::BindGroup>,
    shown: usize,
    /// The name of the texture shown, kept by `rebind` (the only place `shown` takes effect).
    shown_name: String,
    orbit: Orbit,
    home: Orbit,
    time: f32,
    paused: bool,
    last: Instant,
    drag: Option<(f64, f64)>,
    cursor: (f64, f64),
    frames: u32,
    title_at: Instant,
    record_ms: f64,
    reported: std::collections::HashSet<String>,
    overlay: Overlay,
    /// Per-pass times, read twice a second (reading GPU times waits for the frame).
    timings: Vec<tidegraph::gpu::PassTiming>,
    gpu_timed: bool,
    fps: f64,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match State::new(event_loop, &self.graph, self.scene.as_deref(), &self.settings) {
            Ok(s) => self.state = Some(s),
            Err(e) => {
                self.failure = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(s) = self.state.as_mut() else { return };
        // Pointer input egui uses (a drag on the overlay) does not also move the camera. Keys
        // always reach the viewer: the overlay has no text field, and egui claims every Tab.
        let on_overlay = s.overlay.on_event(&s.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => s.resize(size.width, size.height),
            WindowEvent::RedrawRequested => s.redraw(),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                if let PhysicalKey::Code(key) = event.physical_key {
                    if key == KeyCode::Escape {
                        event_loop.exit();
                    }
                    s.key(key);
                }
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => {
                s.drag = (state == ElementState::Pressed && !on_overlay).then_some(s.cursor);
            }
            WindowEvent::CursorMoved { position, .. } => {
                s.cursor = (position.x, position.y);
                if let Some((x, y)) = s.drag {
                    s.orbit.drag((position.x - x) as f32, (position.y - y) as f32);
                    s.drag = Some((position.x, position.y));
                }
            }
            WindowEvent::MouseWheel { delta, .. } if !on_overlay => {
                let d = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                s.orbit.zoom(d);
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(s) = &self.state {
            s.window.request_redraw();
        }
    }
}

impl State {
    fn new(
        event_loop: &ActiveEventLoop,
        graph: &std::path::Path,
        scene: Option<&std::path::Path>,
        settings: &tidegraph::Settings,
    ) -> Result<State, String> {
        let attrs = Window::default_attributes()
            .with_title("tidegraph")
            .with_inner_size(winit::dpi::LogicalSize::new(1280, 720));
        let window = Arc::new(event_loop.create_window(attrs).map_err(|e| format!("cannot create a window: {e}"))?);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let surface = instance.create_surface(window.clone()).map_err(|e| format!("cannot create a surface: {e}"))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|e| format!("no adapter can present to this window: {e}"))?;
        let ctx = GpuContext::from_adapter(adapter).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        let caps = surface.get_capabilities(&ctx.adapter);
        let format =
            caps.formats.iter().copied().find(|f| f.is_srgb()).or(caps.formats.first().copied()).ok_or_else(|| {
                format!("the adapter `{}` cannot present to this window (no surface format)", ctx.info.name)
            })?;
        let alpha_mode = caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto);
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: w,
            height: h,
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode,
            view_formats: vec![],
            color_space: Default::default(),
        };
        surface.configure(&ctx.device, &config);
        // Every texture keeps its own memory, so that any of them can be shown.
        let options = RenderOptions { reuse: false, inspectable: true, ..RenderOptions::for_adapter(&ctx.info) };
        let mut live = LiveGraph::with_settings(&ctx, graph, scene, (w, h), options, settings)?;
        let gpu_timed = live.renderer_mut().enable_gpu_timing(&ctx.device, &ctx.queue);
        let overlay = Overlay::new(&window, &ctx.device, format);
        let mut watcher = Watcher::new(DEFAULT_DEBOUNCE)?;
        watcher.watch_files(live.files())?;
        let home = Orbit::from(&live.renderer().compiled().scene.cameras.first().cloned().unwrap_or_default());
        println!("adapter: {}", ctx.describe());
        let blit = Blitter::new(&ctx.device, format);
        let mut s = State {
            window,
            surface,
            config,
            ctx,
            live,
            watcher,
            blit,
            bind: None,
            shown: 0,
            shown_name: String::new(),
            orbit: home.clone(),
            home,
            time: 0.0,
            paused: false,
            last: Instant::now(),
            drag: None,
            cursor: (0.0, 0.0),
            frames: 0,
            title_at: Instant::now(),
            record_ms: 0.0,
            reported: Default::default(),
            overlay,
            timings: Vec::new(),
            gpu_timed,
            fps: 0.0,
        };
        s.rebind();
        Ok(s)
    }

    /// The textures that can be shown: the output first, then the others in file order.
    fn names(&self) -> Vec<String> {
        let g = &self.live.renderer().compiled().graph;
        let output = g.desc.output.clone();
        std::iter::once(output.clone())
            .chain(g.desc.textures.iter().map(|t| t.name.clone()).filter(|n| *n != output))
            .filter(|n| self.live.renderer().texture(n).is_some_and(|t| t.sample_count() == 1))
            .collect()
    }

    fn rebind(&mut self) {
        let names = self.names();
        self.shown %= names.len().max(1);
        self.shown_name = names.get(self.shown).cloned().unwrap_or_default();
        let r = self.live.renderer();
        self.bind = names
            .get(self.shown)
            .and_then(|n| r.texture(n))
            .map(|t| self.blit.bind(&self.ctx.device, t, self.live.error().is_some()));
    }

    fn resize(&mut self, w: u32, h: u32) {
        // Minimised: nothing to draw into until the window comes back.
        if w == 0 || h == 0 {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.ctx.device, &self.config);
        if let Err(e) = self.live.renderer_mut().resize(&self.ctx.device, (w, h)) {
            eprintln!("error: {e}");
        }
        self.rebind();
    }

    fn key(&mut self, key: KeyCode) {
        let step = 0.1 * self.orbit.distance;
        let (forward, right) = self.orbit.axes();
        match key {
            KeyCode::Tab => {
                self.shown += 1;
                self.rebind();
            }
            KeyCode::F1 => self.overlay.visible = !self.overlay.visible,
            KeyCode::Space => self.paused = !self.paused,
            KeyCode::Period if self.paused => self.time += 1.0 / 30.0,
            KeyCode::KeyR => self.orbit = self.home.clone(),
            KeyCode::KeyW => self.orbit.target += forward * step,
            KeyCode::KeyS => self.orbit.target -= forward * step,
            KeyCode::KeyD => self.orbit.target += right * step,
            KeyCode::KeyA => self.orbit.target -= right * step,
            KeyCode::KeyE => self.orbit.target += Vec3::Y * step,
            KeyCode::KeyQ => self.orbit.target -= Vec3::Y * step,
            _ => {}
        }
    }

    /// Rebuilds with the option value the overlay asked for, the others as they were; a
    /// failure keeps the running state and prints why.
    fn set_option(&mut self, name: &str, value: &tidegraph::compose::Value) {
        match self.live.set_option(&self.ctx, name, value) {
            ReloadOutcome::Reloaded { ms, .. } => {
                println!(
                    "options set in {ms:.1} ms: {}",
                    tidegraph::compose::options::describe(&self.live.renderer().compiled().composition.options)
                );
                self.gpu_timed = self.live.renderer_mut().enable_gpu_timing(&self.ctx.device, &self.ctx.queue);
                self.timings.clear();
            }
            ReloadOutcome::Failed { message, .. } => {
                eprintln!("the options could not be set; still showing the last good frame:\n{message}");
            }
        }
        self.rebind();
    }

    /// One frame: reloads what changed, advances the clock, renders and blits into the
    /// window, draws the overlay and presents; the title is updated twice a second.
    fn redraw(&mut self) {
        self.reload_if_changed();
        let now = Instant::now();
        if !self.paused {
            self.time += (now - self.last).as_secs_f32();
        }
        self.last = now;
        if self.config.width == 0 || self.window.is_minimized() == Some(true) {
            return;
        }
        let surface = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.ctx.device, &self.config);
                return;
            }
            _ => return,
        };
        let view = surface.texture.create_view(&Default::default());
        let frame = Frame { time: self.time, camera: Some(self.orbit.camera(&self.home_camera())) };
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        let start = Instant::now();
        self.live.renderer_mut().render(&self.ctx.queue, &mut encoder, &frame, None);
        self.record_ms += start.elapsed().as_secs_f64() * 1e3;
        if let Some(bind) = &self.bind {
            self.blit.draw(&mut encoder, &view, bind);
        }
        self.draw_overlay(&mut encoder, &view);
        self.ctx.queue.submit([encoder.finish()]);
        self.ctx.queue.present(surface);
        if let Some((name, value)) = self.overlay.requested.take() {
            self.set_option(&name, &value);
        }
        self.report_wgpu_errors();
        self.frames += 1;
        self.update_title();
    }

    /// Reloads the graph where a watched file changed, watching the files the reloaded one
    /// reads; a failure keeps the last good frame and says why once.
    fn reload_if_changed(&mut self) {
        let Some(changes) = self.watcher.wait(Duration::ZERO) else { return };
        match self.live.reload(&self.ctx) {
            ReloadOutcome::Reloaded { ms, .. } => {
                let names: Vec<String> = changes.paths.iter().map(|p| p.display().to_string()).collect();
                println!("reloaded {} in {ms:.1} ms", names.join(", "));
                let _ = self.watcher.watch_files(self.live.files());
                self.gpu_timed = self.live.renderer_mut().enable_gpu_timing(&self.ctx.device, &self.ctx.queue);
                self.timings.clear();
            }
            ReloadOutcome::Failed { message, repeated } => {
                if !repeated {
                    eprintln!("reload failed; still showing the last good frame:\n{message}");
                }
            }
        }
        self.rebind();
    }

    /// The overlay: status, timings, the timeline and the options.
    fn draw_overlay(&mut self, encoder: &mut wgpu::CommandEncoder, view: &wgpu::TextureView) {
        let options = self.live.renderer().compiled().composition.options.clone();
        let timeline = crate::timeline::timeline(self.live.renderer().compiled(), &self.timings);
        let readout = Readout {
            status: format!(
                "showing {} | t = {:.1} s{} | {:.0} fps",
                self.shown_name,
                self.time,
                if self.paused { " (paused)" } else { "" },
                self.fps
            ),
            timings: &self.timings,
            gpu_timed: self.gpu_timed,
            error: self.live.error(),
            timeline: &timeline,
            options: &options,
        };
        self.overlay.draw(&self.window, &self.ctx.device, &self.ctx.queue, encoder, view, &readout);
    }

    /// Prints each error wgpu reports, once: a broken state would otherwise repeat it every
    /// frame.
    fn report_wgpu_errors(&mut self) {
        for e in self.ctx.take_uncaptured() {
            if self.reported.insert(e.clone()) {
                eprintln!("warning: wgpu reported: {e}");
            }
        }
    }

    /// Twice a second: the timings and frame rate are read again and the title shows them.
    fn update_title(&mut self) {
        let elapsed = self.title_at.elapsed().as_secs_f64();
        if elapsed > 0.5 {
            self.timings = self.live.renderer().timings(&self.ctx.device);
            self.fps = f64::from(self.frames) / elapsed;
            let passes = self.live.renderer().compiled().plan.order.len();
            let status = if self.live.error().is_some() { " | RELOAD FAILED (see terminal)" } else { "" };
            self.window.set_title(&format!(
            "tidegraph | {} | showing {} (Tab) | t = {:.1} s{} | {:.0} fps | CPU record {:.3} ms for {passes} passes{status}",
            self.live.renderer().compiled().graph.path.display(),
            self.shown_name,
            self.time,
            if self.paused { " paused" } else { "" },
            self.fps,
            self.record_ms / f64::from(self.frames),
        ));
            self.frames = 0;
            self.record_ms = 0.0;
            self.title_at = Instant::now();
        }
    }

    fn home_camera(&self) -> Camera {
        self.live.renderer().compiled().scene.cameras.first().cloned().unwrap_or_default()
    }
}
