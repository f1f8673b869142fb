//! The viewer's overlay, drawn with egui over the frame: each pass's GPU and CPU time and the
//! frame's, the graph's options as controls, and the full text of a failed reload (the frame
//! underneath keeps running).

use std::sync::Arc;

use tidegraph::compose::{Kind, OptionState, Value};
use tidegraph::gpu::PassTiming;
use winit::window::Window;

/// What the overlay shows.
pub struct Readout<'a> {
    /// The graph file, the texture shown, the time and the frame rate.
    pub status: String,
    /// The last per-pass times (schedule order), GPU where the adapter has timestamps.
    pub timings: &'a [PassTiming],
    /// Whether the adapter has timestamp queries.
    pub gpu_timed: bool,
    /// The last failed reload's message, if the current state is not the latest edit.
    pub error: Option<&'a str>,
    /// The graph's options with their current values.
    pub options: &'a [OptionState],
    /// The schedule with its textures' lifetimes and the passes' GPU times.
    pub timeline: &'a crate::timeline::Timeline,
}

pub struct Overlay {
    ctx: egui::Context,
    input: egui_winit::State,
    renderer: egui_wgpu::Renderer,
    /// Toggled with F1.
    pub visible: bool,
    /// The option a control changed and its value, until the viewer applies it.
    pub requested: Option<(String, Value)>,
}

impl Overlay {
    pub fn new(window: &Arc<Window>, device: &wgpu::Device, format: wgpu::TextureFormat) -> Overlay {
        let ctx = egui::Context::default();
        let input = egui_winit::State::new(ctx.clone(), egui::ViewportId::ROOT, window, None, None, None);
        let renderer = egui_wgpu::Renderer::new(device, format, egui_wgpu::RendererOptions::default());
        Overlay { ctx, input, renderer, visible: true, requested: None }
    }

    /// Passes a window event to egui; true if egui used it (a drag on the overlay).
    pub fn on_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        self.visible && self.input.on_window_event(window, event).consumed
    }

    /// Records the overlay into `view`, after the frame.
    pub fn draw(
        &mut self,
        window: &Window,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        readout: &Readout<'_>,
    ) {
        if !self.visible && readout.error.is_none() {
            return;
        }
        let raw = self.input.take_egui_input(window);
        let visible = self.visible;
        let mut requested = None;
        let out = self.ctx.run_pass(raw, |ctx| {
            if visible {
                timings_window(ctx, readout);
                requested = options_window(ctx, readout.options);
                timeline_window(ctx, readout.timeline);
            }
            if let Some(message) = readout.error {
                error_window(ctx, message);
            }
        });
        if requested.is_some() {
            self.requested = requested;
        }
        self.input.handle_platform_output(window, out.platform_output);
        let jobs = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        let size = window.inner_size();
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.width, size.height],
            pixels_per_point: out.pixels_per_point,
        };
        for (id, deltas) in &out.textures_delta.set {
            for delta in deltas {
                self.renderer.update_texture(device, queue, *id, delta);
            }
        }
        let extra = self.renderer.update_buffers(device, queue, encoder, &jobs, &screen);
        if !extra.is_empty() {
            queue.submit(extra);
        }
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("overlay"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                })],
                ..Default::default()
            });
            self.renderer.render(&mut pass.forget_lifetime(), &jobs, &screen);
        }
        for id in &out.textures_delta.free {
            self.renderer.free_texture(id);
        }
    }
}

fn timings_window(ctx: &egui::Context, r: &Readout<'_>) {
    egui::Window::new("tidegraph").default_pos([12.0, 12.0]).resizable(false).show(ctx, |ui| {
        ui.label(&r.status);
        ui.separator();
        egui::Grid::new("timings").striped(true).num_columns(3).show(ui, |ui| {
            ui.strong("pass");
            ui.strong("GPU ms");
            ui.strong("CPU us");
            ui.end_row();
            // Right-aligned by padding, in a fixed-width font.
            let number = |ui: &mut egui::Ui, text: String| {
                ui.monospace(format!("{text:>9}"));
            };
            for p in r.timings {
                ui.label(&p.name);
                number(ui, p.gpu_ms.map_or("-".into(), |g| format!("{g:.3}")));
                number(ui, format!("{:.1}", p.cpu_us));
                ui.end_row();
            }
            let gpu: Option<f64> = r.timings.iter().map(|p| p.gpu_ms).sum();
            ui.strong("frame");
            number(ui, gpu.map_or("-".into(), |g| format!("{g:.3}")));
            number(ui, format!("{:.1}", r.timings.iter().map(|p| p.cpu_us).sum::<f64>()));
            ui.end_row();
        });
        if !r.gpu_timed {
            ui.label("this adapter has no timestamp queries: CPU times only");
        }
        ui.small("F1 hides this; Tab cycles the texture shown");
    });
}

/// The passes in order, a column each, and a bar per texture from its first use to its last,
/// its uses marked.
fn timeline_window(ctx: &egui::Context, t: &crate::timeline::Timeline) {
    const CELL: f32 = 14.0;
    egui::Window::new("timeline").default_pos([420.0, 12.0]).default_open(false).show(ctx, |ui| {
        egui::Grid::new("timeline_passes").num_columns(3).show(ui, |ui| {
            for (i, p) in t.passes.iter().enumerate() {
                ui.monospace(format!("{i:>2}"));
                ui.label(&p.name);
                ui.monospace(p.gpu_ms.map_or("-".into(), |g| format!("{g:>7.3} ms")));
                ui.end_row();
            }
        });
        ui.separator();
        let n = t.passes.len().max(1) as f32;
        egui::Grid::new("timeline_bars").num_columns(2).show(ui, |ui| {
            for b in &t.bars {
                ui.monospace(&b.texture);
                let (rect, _) = ui.allocate_exact_size(egui::vec2(n * CELL, CELL * 0.8), egui::Sense::hover());
                let cell = |pos: usize| {
                    let x = rect.left() + pos as f32 * CELL;
                    egui::Rect::from_min_max(egui::pos2(x, rect.top()), egui::pos2(x + CELL - 1.0, rect.bottom()))
                };
                let painter = ui.painter();
                painter.rect_filled(cell(b.first).union(cell(b.last)), 2.0, egui::Color32::from_gray(70));
                for &u in &b.used {
                    painter.rect_filled(cell(u).shrink(2.0), 1.0, egui::Color32::from_rgb(110, 170, 255));
                }
                ui.end_row();
            }
        });
        ui.small("a column per pass in order; bars: alive, marks: used");
    });
}

/// A control per option; the option changed and its new value, if one was.
fn options_window(ctx: &egui::Context, options: &[OptionState]) -> Option<(String, Value)> {
    if options.is_empty() {
        return None;
    }
    let mut changed: Option<(usize, Value)> = None;
    egui::Window::new("options").default_pos([12.0, 420.0]).resizable(false).show(ctx, |ui| {
        for (i, o) in options.iter().enumerate() {
            let name = o.decl.name.as_str();
            match (&o.decl.kind, &o.value) {
                (Kind::Bool, Value::Bool(b)) => {
                    let mut v = *b;
                    if ui.checkbox(&mut v, name).on_hover_text(&o.decl.doc).changed() {
                        changed = Some((i, Value::Bool(v)));
                    }
                }
                (Kind::Choice(values), Value::Text(t)) => {
                    let mut v = t.clone();
                    egui::ComboBox::from_label(name).selected_text(v.clone()).show_ui(ui, |ui| {
                        for c in values {
                            ui.selectable_value(&mut v, c.clone(), c.as_str());
                        }
                    });
                    if &v != t {
                        changed = Some((i, Value::Text(v)));
                    }
                }
                (Kind::Number { min, max }, Value::Number(n)) => {
                    let mut v = *n;
                    let slider = ui.add(egui::Slider::new(&mut v, *min..=*max).text(name));
                    // Applied when the drag ends: each value is a rebuild.
                    if slider.drag_stopped() || (slider.changed() && !slider.dragged()) {
                        changed = Some((i, Value::Number(v)));
                    }
                }
                _ => {}
            }
        }
        ui.small("each change rebuilds the graph, keeping pipelines and persistent textures");
    });
    let (i, v) = changed?;
    Some((options[i].decl.name.clone(), v))
}

fn error_window(ctx: &egui::Context, message: &str) {
    egui::Window::new("reload failed: still showing the last good frame")
        .default_pos([12.0, 260.0])
        .default_width(720.0)
        .show(ctx, |ui| {
            egui::ScrollArea::vertical().max_height(360.0).show(ui, |ui| {
                ui.label(egui::RichText::new(message).monospace().color(egui::Color32::from_rgb(255, 140, 120)));
            });
        });
}
