//! An application that owns its world: the harbour graph drawn in a window (or headless),
//! with buoys the application adds from code and bobs on the swell every frame by its own
//! clock, taking one away and putting another in now and then, and a lamp it switches. The
//! graph file knows none of it: the buoys are objects tagged `solid`, which its passes draw,
//! reflect and shadow as they do the scene's own.
//!
//!     cargo run --release --example harbour_app
//!     cargo run --release --example harbour_app -- --headless --frames 30 --time 2 --out app.png
//!
//! In the window: B adds a buoy, X takes the last away, L switches the lamp, C cycles the
//! scene's cameras. Headless, the graph's clock is held at `--time` (the water and the
//! keyframes stand still) while the application's clock runs 1/30 s a frame from
//! `--app-time S` (0), so that only the buoys move from frame to frame. `--buoys N` sets how
//! many (8; 0 draws the harbour as its files have it).

use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};
use tidegraph::gpu::{Blitter, GpuContext, RenderOptions, Renderer};
use tidegraph::scene::{Light, MeshData};
use tidegraph::world::{LightId, LightSpec, ObjectId, ObjectSpec, WorldError};
use tidegraph::{Frame, World};

/// What the application keeps of the world it changes.
struct Harbour {
    buoy_mesh: tidegraph::world::MeshId,
    buoy_material: tidegraph::world::MaterialId,
    buoys: Vec<ObjectId>,
    lamp: LightId,
    swaps: usize,
}

/// Where buoy `i` of `n` floats at `time`: on a ring in the harbour, riding the swell.
fn buoy_at(i: usize, n: usize, time: f32) -> Mat4 {
    let a = i as f32 / n as f32 * std::f32::consts::TAU;
    let bob = (time * 1.7 + i as f32).sin() * 0.08;
    let tilt = Quat::from_rotation_z((time * 1.3 + i as f32 * 0.7).sin() * 0.15);
    Mat4::from_scale_rotation_translation(Vec3::splat(0.35), tilt, Vec3::new(a.cos() * 3.0 + 1.0, bob, a.sin() * 2.0))
}

impl Harbour {
    /// Adds `n` buoys (a sphere made here, a bright material made from the scene's first)
    /// and a lamp.
    fn new(world: &mut World, n: usize) -> Result<Harbour, WorldError> {
        let shape = tidegraph::desc::Shape::Sphere { radius: 1.0, segments: 24, rings: 12 };
        let buoy_mesh = world.add_mesh(MeshData::generate("buoy", &shape));
        let mut paint = world.scene().materials[0].clone();
        paint.name = "buoy_paint".into();
        paint.textures.clear();
        paint.texture_info.clear();
        paint.color = [1.0, 0.0, 1.0, 1.0];
        paint.pbr.base_color = [1.0, 0.0, 1.0, 1.0];
        paint.pbr.emissive = [0.5, 0.0, 0.5];
        let buoy_material = world.add_material(paint);
        let buoys = (0..n)
            .map(|i| world.add_object(Self::spec(buoy_mesh, buoy_material, i, n, 0.0)))
            .collect::<Result<_, _>>()?;
        let light = Light::Point { position: Vec3::new(1.0, 2.0, 1.0), color: Vec3::new(4.0, 3.0, 2.0), range: 8.0 };
        let lamp = world.add_light(LightSpec::new(light).named("lamp"))?;
        Ok(Harbour { buoy_mesh, buoy_material, buoys, lamp, swaps: 0 })
    }

    fn spec(
        mesh: tidegraph::world::MeshId,
        material: tidegraph::world::MaterialId,
        i: usize,
        n: usize,
        t: f32,
    ) -> ObjectSpec {
        ObjectSpec::new(mesh, material).named(format!("buoy{i}")).at(buoy_at(i, n, t)).tagged(["solid"])
    }

    /// Another buoy on the ring.
    fn spawn(&mut self, world: &mut World, time: f32) -> Result<(), WorldError> {
        let (i, n) = (self.buoys.len(), self.buoys.len() + 1);
        self.buoys.push(world.add_object(Self::spec(self.buoy_mesh, self.buoy_material, i, n, time))?);
        Ok(())
    }

    /// The last buoy taken away.
    fn sink(&mut self, world: &mut World) -> Result<(), WorldError> {
        self.buoys.pop().map_or(Ok(()), |b| world.remove_object(b))
    }

    /// The lamp on or off.
    fn switch_lamp(&mut self, world: &mut World) -> Result<(), WorldError> {
        let (_, on) = world.light(self.lamp)?;
        world.set_light_enabled(self.lamp, !on)
    }

    /// The application's frame at its own `time`: every buoy moves, and once a second one
    /// buoy is taken out and a new one put in its place.
    fn update(&mut self, world: &mut World, time: f32) -> Result<(), WorldError> {
        let n = self.buoys.len();
        if n > 0 && (time as usize) > self.swaps {
            let i = self.swaps % n;
            world.remove_object(self.buoys[i])?;
            self.buoys[i] = world.add_object(Self::spec(self.buoy_mesh, self.buoy_material, i, n, time))?;
            self.swaps += 1;
        }
        for (i, &b) in self.buoys.iter().enumerate() {
            world.set_transform(b, buoy_at(i, n, time))?;
        }
        Ok(())
    }
}

struct Options {
    headless: bool,
    frames: usize,
    time: f32,
    out: String,
    buoys: usize,
    /// Where the application's clock starts.
    app_time: f32,
}

fn options() -> Result<Options, String> {
    let mut o =
        Options { headless: false, frames: 30, time: 2.0, out: "harbour_app.png".into(), buoys: 8, app_time: 0.0 };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--headless" => o.headless = true,
            "--frames" => o.frames = value()?.parse().map_err(|e| format!("--frames: {e}"))?,
            "--time" => o.time = value()?.parse().map_err(|e| format!("--time: {e}"))?,
            "--out" => o.out = value()?,
            "--buoys" => o.buoys = value()?.parse().map_err(|e| format!("--buoys: {e}"))?,
            "--app-time" => o.app_time = value()?.parse().map_err(|e| format!("--app-time: {e}"))?,
            other => {
                return Err(format!(
                    "unknown argument `{other}` (--headless, --frames N, --time T, --app-time S, --out F, --buoys N)"
                ))
            }
        }
    }
    Ok(o)
}

fn harbour_renderer(ctx: &GpuContext, size: (u32, u32)) -> Result<Renderer, String> {
    let graph = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs/harbour.ron");
    let compiled = tidegraph::compile(&graph, None).map_err(|e| e.to_string())?;
    Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, RenderOptions::default()).map_err(|e| e.to_string())
}

/// `frames` frames of the application's clock (1/30 s each) with the graph's held at
/// `time`, the last written to `out`.
fn headless(o: &Options) -> Result<(), String> {
    let ctx = GpuContext::headless().map_err(|e| e.to_string())?;
    let mut r = harbour_renderer(&ctx, (320, 180))?;
    let mut app = Harbour::new(r.world_mut(), o.buoys).map_err(|e| e.to_string())?;
    let mut last = None;
    for f in 1..=o.frames.max(1) {
        app.update(r.world_mut(), o.app_time + f as f32 / 30.0).map_err(|e| e.to_string())?;
        let frame = Frame { time: o.time, camera: None };
        last = Some(tidegraph::headless::render_frame(&ctx, &mut r, &frame).map_err(|e| e.to_string())?);
    }
    if let Some(e) = r.world_error() {
        return Err(format!("the world's last changes were not drawn: {e}"));
    }
    last.expect("one frame at least").save(&o.out).map_err(|e| format!("{}: {e}", o.out))?;
    let said = format!("{} buoys, {} swapped, {} frames at t = {} s", o.buoys, app.swaps, o.frames, o.time);
    println!("{said} on {}: wrote {}", ctx.describe(), o.out);
    Ok(())
}

fn main() {
    let result = options().and_then(|o| if o.headless { headless(&o) } else { window::run(o) });
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

/// The same application in a window: the graph's output blitted to the swapchain.
mod window {
    use super::*;
    use winit::application::ApplicationHandler;
    use winit::event::{ElementState, WindowEvent};
    use winit::event_loop::{ActiveEventLoop, EventLoop};
    use winit::keyboard::{KeyCode, PhysicalKey};
    use winit::window::{Window, WindowId};

    struct Running {
        window: Arc<Window>,
        surface: wgpu::Surface<'static>,
        ctx: GpuContext,
        renderer: Renderer,
        app: Harbour,
        blit: Blitter,
        bind: wgpu::BindGroup,
        start: std::time::Instant,
        /// The scene camera shown (C cycles).
        camera: usize,
    }

    struct App {
        buoys: usize,
        running: Option<Running>,
        failure: Option<String>,
    }

    pub(super) fn run(o: Options) -> Result<(), String> {
        let event_loop = EventLoop::new().map_err(|e| format!("cannot open a window ({e}); try --headless"))?;
        let mut app = App { buoys: o.buoys, running: None, failure: None };
        event_loop.run_app(&mut app).map_err(|e| e.to_string())?;
        app.failure.map_or(Ok(()), Err)
    }

    impl App {
        fn start(&self, event_loop: &ActiveEventLoop) -> Result<Running, String> {
            let attrs = Window::default_attributes()
                .with_title("harbour app")
                .with_resizable(false)
                .with_inner_size(winit::dpi::LogicalSize::new(960, 540));
            let window = Arc::new(event_loop.create_window(attrs).map_err(|e| e.to_string())?);
            let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
            let surface = instance.create_surface(window.clone()).map_err(|e| e.to_string())?;
            let options = wgpu::RequestAdapterOptions { compatible_surface: Some(&surface), ..Default::default() };
            let adapter = pollster::block_on(instance.request_adapter(&options)).map_err(|e| e.to_string())?;
            let ctx = GpuContext::from_adapter(adapter).map_err(|e| e.to_string())?;
            let size = window.inner_size();
            let (w, h) = (size.width.max(1), size.height.max(1));
            let mut config =
                surface.get_default_config(&ctx.adapter, w, h).ok_or("the window cannot be presented to")?;
            config.format = config.format.add_srgb_suffix();
            surface.configure(&ctx.device, &config);
            let mut renderer = harbour_renderer(&ctx, (w, h))?;
            let app = Harbour::new(renderer.world_mut(), self.buoys).map_err(|e| e.to_string())?;
            let blit = Blitter::new(&ctx.device, config.format);
            let output = renderer.compiled().graph.desc.output.clone();
            let bind = blit.bind(&ctx.device, renderer.texture(&output).ok_or("the graph has no output")?, false);
            Ok(Running { window, surface, ctx, renderer, app, blit, bind, start: std::time::Instant::now(), camera: 0 })
        }
    }

    impl Running {
        fn redraw(&mut self) -> Result<(), String> {
            let time = self.start.elapsed().as_secs_f32();
            self.app.update(self.renderer.world_mut(), time).map_err(|e| e.to_string())?;
            let wgpu::CurrentSurfaceTexture::Success(frame) = self.surface.get_current_texture() else { return Ok(()) };
            let view = frame.texture.create_view(&Default::default());
            let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
            let camera = self.renderer.world().scene().cameras.get(self.camera).cloned();
            self.renderer.render(&self.ctx.queue, &mut encoder, &Frame { time, camera }, None);
            self.blit.draw(&mut encoder, &view, &self.bind);
            self.ctx.queue.submit([encoder.finish()]);
            self.ctx.queue.present(frame);
            Ok(())
        }

        fn key(&mut self, key: KeyCode) -> Result<(), WorldError> {
            let (world, time) = (self.renderer.world_mut(), self.start.elapsed().as_secs_f32());
            match key {
                KeyCode::KeyB => self.app.spawn(world, time),
                KeyCode::KeyX => self.app.sink(world),
                KeyCode::KeyL => self.app.switch_lamp(world),
                KeyCode::KeyC => {
                    self.camera = (self.camera + 1) % world.scene().cameras.len().max(1);
                    Ok(())
                }
                _ => Ok(()),
            }
        }
    }

    impl ApplicationHandler for App {
        fn resumed(&mut self, event_loop: &ActiveEventLoop) {
            if self.running.is_none() {
                match self.start(event_loop) {
                    Ok(r) => self.running = Some(r),
                    Err(e) => {
                        self.failure = Some(e);
                        event_loop.exit();
                    }
                }
            }
        }

        fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
            let Some(r) = self.running.as_mut() else { return };
            match event {
                WindowEvent::CloseRequested => event_loop.exit(),
                WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                    if let PhysicalKey::Code(key) = event.physical_key {
                        if let Err(e) = r.key(key) {
                            eprintln!("error: {e}");
                        }
                    }
                }
                WindowEvent::RedrawRequested => {
                    if let Err(e) = r.redraw() {
                        self.failure = Some(e);
                        event_loop.exit();
                    }
                }
                _ => {}
            }
        }

        fn about_to_wait(&mut self, _: &ActiveEventLoop) {
            if let Some(r) = &self.running {
                r.window.request_redraw();
            }
        }
    }
}
