//! The graph's buffers on the device: one wgpu buffer per slot of the buffer memory plan,
//! usages inferred from how passes bind them, initial contents written where each buffer's
//! lifetime starts, and readback.

use super::renderer::Renderer;
use super::GpuError;
use crate::compile::Compiled;
use crate::desc::{BufferKind, Dispatch, Draw, Input, PassDesc};

/// A graph buffer: the slot's wgpu buffer it lives in and its own bytes.
#[derive(Clone)]
pub(super) struct GpuBuffer {
    pub(super) buffer: wgpu::Buffer,
    pub(super) bytes: u64,
}

/// Every graph buffer, and what each scheduled pass must initialise before it runs.
#[derive(Default)]
pub(super) struct GpuBuffers {
    /// Per graph buffer; `None` where no scheduled pass uses it.
    pub(super) buffers: Vec<Option<GpuBuffer>>,
    /// Per scheduled pass: the transient buffers whose lifetime starts there, with the
    /// buffer holding their file contents (`None`: zero). A shared slot holds another
    /// buffer's contents until then.
    pub(super) inits: Vec<Vec<(usize, Option<wgpu::Buffer>)>>,
}

/// Usages from how the passes bind each buffer; every buffer can be cleared, copied into
/// (initial contents) and read back.
fn usages(compiled: &Compiled) -> Vec<wgpu::BufferUsages> {
    use wgpu::BufferUsages as U;
    let g = &compiled.graph;
    let mut out = vec![U::COPY_DST | U::COPY_SRC; g.desc.buffers.len()];
    let mut add = |name: &str, u: U| {
        if let Some(&b) = g.buffers.get(name) {
            out[b] |= u;
        }
    };
    for pass in &g.desc.passes {
        for i in pass.inputs() {
            match i {
                Input::StorageBuffer { buffer, .. } | Input::StorageBufferReadWrite { buffer, .. } => {
                    add(buffer, U::STORAGE)
                }
                Input::UniformBuffer { buffer, .. } => add(buffer, U::UNIFORM),
                _ => {}
            }
        }
        match pass {
            PassDesc::Render(r) => {
                if let Draw::Indirect { buffer, .. } = &r.draw {
                    add(buffer, U::INDIRECT);
                }
            }
            PassDesc::Compute(c) => {
                if let Dispatch::Indirect { buffer, .. } = &c.dispatch {
                    add(buffer, U::INDIRECT);
                }
            }
            PassDesc::Copy(_) | PassDesc::GenerateMips(_) => {}
        }
    }
    out
}

impl GpuBuffers {
    /// Creates the buffers, refusing any past the device's limits before allocating.
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: &Compiled,
        reuse: bool,
    ) -> Result<GpuBuffers, GpuError> {
        let g = &compiled.graph.desc;
        let limits = device.limits();
        let usage = usages(compiled);
        let memory = compiled.buffer_memory(reuse);
        for (b, desc) in g.buffers.iter().enumerate() {
            let bytes = compiled.buffer_bytes(b);
            let over = |limit: &'static str, max: u64| GpuError::BufferTooLarge {
                buffer: desc.name.clone(),
                bytes,
                limit,
                max,
            };
            if bytes > limits.max_buffer_size {
                return Err(over("max_buffer_size", limits.max_buffer_size));
            }
            if usage[b].contains(wgpu::BufferUsages::STORAGE) && bytes > limits.max_storage_buffer_binding_size {
                return Err(over("max_storage_buffer_binding_size", limits.max_storage_buffer_binding_size));
            }
            if usage[b].contains(wgpu::BufferUsages::UNIFORM) && bytes > limits.max_uniform_buffer_binding_size {
                return Err(over("max_uniform_buffer_binding_size", limits.max_uniform_buffer_binding_size));
            }
        }
        let mut slots: Vec<Option<wgpu::Buffer>> = vec![None; memory.slot_bytes.len()];
        for (s, slot) in slots.iter_mut().enumerate() {
            let members: Vec<usize> = (0..g.buffers.len()).filter(|&b| memory.slot_of[b] == Some(s)).collect();
            let usage = members.iter().fold(wgpu::BufferUsages::empty(), |u, &b| u | usage[b]);
            let label: Vec<&str> = members.iter().map(|&b| g.buffers[b].name.as_str()).collect();
            *slot = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(&label.join("+")),
                // wgpu wants sizes in whole words; validation keeps buffers to them.
                size: memory.slot_bytes[s].max(4).next_multiple_of(4),
                usage,
                mapped_at_creation: false,
            }));
        }
        let mut buffers = Vec::with_capacity(g.buffers.len());
        let mut inits = vec![Vec::new(); compiled.plan.order.len()];
        for (b, desc) in g.buffers.iter().enumerate() {
            let Some(s) = memory.slot_of[b] else {
                buffers.push(None);
                continue;
            };
            let buffer = slots[s].clone().expect("every slot was created");
            let bytes = compiled.buffer_bytes(b);
            let contents = match compiled.buffer_init_path(b) {
                Some(path) => Some(
                    crate::source::read(&path)
                        .map_err(|e| GpuError::Image { path: path.display().to_string(), message: e.to_string() })?,
                ),
                None => None,
            };
            match desc.kind {
                // Written once; wgpu zeroes new buffers.
                BufferKind::Persistent => {
                    if let Some(c) = &contents {
                        queue.write_buffer(&buffer, 0, &padded(c));
                    }
                }
                BufferKind::Transient => {
                    let source = contents.map(|c| {
                        let src = device.create_buffer(&wgpu::BufferDescriptor {
                            label: Some(&format!("{} init", desc.name)),
                            size: bytes.max(4).next_multiple_of(4),
                            usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
                            mapped_at_creation: false,
                        });
                        queue.write_buffer(&src, 0, &padded(&c));
                        src
                    });
                    if let Some(first) = compiled.plan.buffer_lifetimes[b].map(|l| l.first) {
                        inits[first].push((b, source));
                    }
                }
            }
            buffers.push(Some(GpuBuffer { buffer, bytes }));
        }
        Ok(GpuBuffers { buffers, inits })
    }

    /// Before scheduled pass `k`: the transient buffers first used there get their initial
    /// contents.
    pub(super) fn init_before(&self, encoder: &mut wgpu::CommandEncoder, k: usize) {
        for (b, source) in &self.inits[k] {
            let Some(gb) = &self.buffers[*b] else { continue };
            let size = gb.bytes.next_multiple_of(4);
            match source {
                Some(src) => encoder.copy_buffer_to_buffer(src, 0, &gb.buffer, 0, size),
                None => encoder.clear_buffer(&gb.buffer, 0, Some(size)),
            }
        }
    }
}

/// File contents padded to whole words, as `write_buffer` wants.
fn padded(c: &[u8]) -> Vec<u8> {
    let mut v = c.to_vec();
    v.resize(c.len().next_multiple_of(4), 0);
    v
}

impl Renderer {
    /// A graph buffer's contents at the end of the last submitted frame (waits for the
    /// device). `None` for an unknown buffer or one no scheduled pass uses; a buffer that
    /// shares its slot may hold another's contents.
    pub fn read_buffer(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        name: &str,
    ) -> Result<Option<Vec<u8>>, GpuError> {
        let Some(&b) = self.compiled.graph.buffers.get(name) else { return Ok(None) };
        let Some(gb) = &self.buffers.buffers[b] else { return Ok(None) };
        let size = gb.bytes.next_multiple_of(4).max(4);
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("buffer readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&gb.buffer, 0, &staging, 0, size);
        queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(super::error::wait_failed("waiting for a buffer readback"))?;
        rx.recv()
            .map_err(|e| GpuError::Readback(name.to_owned(), e.to_string()))?
            .map_err(|e| GpuError::Wait { what: "mapping a buffer readback".into(), source: Box::new(e) })?;
        let data = staging
            .slice(..)
            .get_mapped_range()
            .map_err(|e| GpuError::Wait { what: "reading a buffer readback".into(), source: Box::new(e) })?;
        Ok(Some(data[..gb.bytes as usize].to_vec()))
    }

    /// Graph buffer `b` and its bytes, for bind groups and indirect calls.
    pub(super) fn graph_buffer(&self, name: &str) -> Result<&GpuBuffer, GpuError> {
        let b = super::error::lookup(&self.compiled.graph.buffers, "buffer", name)?;
        self.buffers.buffers[b]
            .as_ref()
            .ok_or_else(|| GpuError::NotInGraph { kind: "scheduled buffer", name: name.to_owned() })
    }
}
