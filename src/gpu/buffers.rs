//! The graph's buffers on the device: one wgpu buffer per slot of the buffer memory plan,
//! usages inferred from how passes bind them, initial contents written where each buffer's
//! lifetime starts, and readback.

use super::renderer::Renderer;
use super::GpuError;
use crate::buffers::BufferMemory;
use crate::compile::Compiled;
use crate::desc::{BufferKind, Dispatch, Draw, Input, PassDesc};

/// A graph buffer: the slot's wgpu buffer it lives in and its own bytes.
#[derive(Clone)]
pub(super) struct GpuBuffer {
    pub(super) buffer: wgpu::Buffer,
    pub(super) bytes: u64,
}

/// A history buffer's second copy (the first is in `buffers`), and its initial contents
/// (`None`: zero), written into both copies where there is no previous frame.
pub(super) struct HistoryBuffer {
    other: GpuBuffer,
    init: Option<wgpu::Buffer>,
}

/// Every graph buffer, and what each scheduled pass must initialise before it runs.
#[derive(Default)]
pub(super) struct GpuBuffers {
    /// Per graph buffer; `None` where no scheduled pass uses it. A history buffer's copy 0.
    pub(super) buffers: Vec<Option<GpuBuffer>>,
    /// Per graph buffer: a history buffer's copy 1.
    history: Vec<Option<HistoryBuffer>>,
    /// Per scheduled pass: the transient buffers whose lifetime starts there, with the
    /// buffer holding their file contents (`None`: zero). A shared slot holds another
    /// buffer's contents until then.
    pub(super) inits: Vec<Vec<(usize, Option<wgpu::Buffer>)>>,
    /// Per graph buffer: what its contents were made from (description, bytes, usage and
    /// initial contents), for a rebuild to keep a persistent or history buffer that agrees.
    keys: Vec<Option<KeepKey>>,
    /// Whether every history buffer was kept from the previous renderer (or there are none).
    pub(super) history_kept: bool,
    /// Per graph buffer: whether this build made it (rather than keeping the previous one's).
    created: Vec<bool>,
}

/// What a kept buffer must agree in: kind, bytes, usages and a hash of its initial contents.
#[derive(Clone, Debug, PartialEq, Eq)]
struct KeepKey {
    name: String,
    kind: BufferKind,
    bytes: u64,
    usage: wgpu::BufferUsages,
    init: u64,
}

/// The buffers a rebuild may keep: the previous renderer's, and the parity its next frame
/// would have written.
pub(super) struct Previous<'a> {
    pub(super) buffers: &'a GpuBuffers,
    pub(super) parity: usize,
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
                Input::StorageBuffer { buffer, .. }
                | Input::StorageBufferReadWrite { buffer, .. }
                | Input::PreviousBuffer { buffer, .. } => add(buffer, U::STORAGE),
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

/// A hash of initial contents, so that a changed file is not taken for the same buffer.
fn contents_hash(c: Option<&[u8]>) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    c.hash(&mut h);
    h.finish()
}

/// A kept persistent or history buffer: its copy 0 and, for a history buffer, its copy 1.
type Kept = (GpuBuffer, Option<GpuBuffer>);

impl GpuBuffers {
    /// Creates the buffers, refusing any past the device's limits before allocating. A
    /// persistent or history buffer that `previous` has with the same name, kind, bytes,
    /// usages and initial contents is kept with what it holds.
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: &Compiled,
        reuse: bool,
        previous: Option<Previous<'_>>,
    ) -> Result<GpuBuffers, GpuError> {
        let g = &compiled.graph.desc;
        let usage = usages(compiled);
        let memory = compiled.buffer_memory(reuse);
        check_limits(&device.limits(), compiled, &usage)?;
        let contents = read_contents(compiled)?;
        let keys: Vec<Option<KeepKey>> = (0..g.buffers.len())
            .map(|b| {
                memory.slot_of[b].map(|_| KeepKey {
                    name: g.buffers[b].name.clone(),
                    kind: g.buffers[b].kind,
                    bytes: compiled.buffer_bytes(b),
                    usage: usage[b],
                    init: contents_hash(contents[b].as_deref()),
                })
            })
            .collect();
        let kept: Vec<Option<Kept>> = keys.iter().map(|k| kept_buffer(k.as_ref(), previous.as_ref())).collect();
        let slots = create_slots(device, compiled, &memory, &usage, &kept);
        let mut buffers = Vec::with_capacity(g.buffers.len());
        let mut history = Vec::with_capacity(g.buffers.len());
        let mut inits = vec![Vec::new(); compiled.plan.order.len()];
        let mut history_kept = true;
        for (b, desc) in g.buffers.iter().enumerate() {
            history.push(None);
            let Some(s) = memory.slot_of[b] else {
                buffers.push(None);
                continue;
            };
            let buffer = slots[s].clone().expect("every slot was created");
            let bytes = compiled.buffer_bytes(b);
            match desc.kind {
                // Written once; wgpu zeroes new buffers.
                BufferKind::Persistent => {
                    if let (Some(c), None) = (&contents[b], &kept[b]) {
                        queue.write_buffer(&buffer, 0, &padded(c));
                    }
                }
                // Both copies get the initial contents where there is no previous frame.
                BufferKind::History => {
                    history_kept &= kept[b].is_some();
                    let other = match kept[b].as_ref().and_then(|k| k.1.clone()) {
                        Some(o) => o.buffer,
                        None => device.create_buffer(&wgpu::BufferDescriptor {
                            label: Some(&format!("{} (other copy)", desc.name)),
                            size: bytes.max(4).next_multiple_of(4),
                            usage: buffer.usage(),
                            mapped_at_creation: false,
                        }),
                    };
                    let init = init_source(device, queue, desc, bytes, &contents[b]);
                    history[b] = Some(HistoryBuffer { other: GpuBuffer { buffer: other, bytes }, init });
                }
                BufferKind::Transient => {
                    let source = init_source(device, queue, desc, bytes, &contents[b]);
                    if let Some(first) = compiled.plan.buffer_lifetimes[b].map(|l| l.first) {
                        inits[first].push((b, source));
                    }
                }
            }
            buffers.push(Some(GpuBuffer { buffer, bytes }));
        }
        let created = kept.iter().map(Option::is_none).collect();
        Ok(GpuBuffers { buffers, history, inits, keys, history_kept, created })
    }

    /// Whether this build made graph buffer `b` rather than keeping the previous one's.
    pub(super) fn created(&self, b: usize) -> bool {
        self.created.get(b).copied().unwrap_or(true)
    }

    /// Whether the graph has a history buffer in use.
    pub(super) fn has_history(&self) -> bool {
        self.history.iter().any(Option::is_some)
    }

    /// Buffer `b` as passes of a frame of `parity` write it: a history buffer's copy of that
    /// parity.
    pub(super) fn current(&self, b: usize, parity: usize) -> Option<&GpuBuffer> {
        match (&self.history[b], parity) {
            (Some(h), 1) => Some(&h.other),
            _ => self.buffers[b].as_ref(),
        }
    }

    /// A history buffer's copy that a frame of `parity` reads as last frame's.
    pub(super) fn previous(&self, b: usize, parity: usize) -> Option<&GpuBuffer> {
        self.history[b].as_ref()?;
        self.current(b, 1 - parity)
    }

    /// Where there is no previous frame: both copies of every history buffer get its
    /// initial contents.
    pub(super) fn reset_history(&self, encoder: &mut wgpu::CommandEncoder) {
        for (b, h) in self.history.iter().enumerate() {
            let (Some(h), Some(first)) = (h, &self.buffers[b]) else { continue };
            for copy in [first, &h.other] {
                let size = copy.bytes.next_multiple_of(4);
                match &h.init {
                    Some(src) => encoder.copy_buffer_to_buffer(src, 0, &copy.buffer, 0, size),
                    None => encoder.clear_buffer(&copy.buffer, 0, Some(size)),
                }
            }
        }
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

/// Refuses a buffer past the device's limits: its size, and its binding size where it is
/// bound as storage or uniforms.
fn check_limits(limits: &wgpu::Limits, compiled: &Compiled, usage: &[wgpu::BufferUsages]) -> Result<(), GpuError> {
    for (b, desc) in compiled.graph.desc.buffers.iter().enumerate() {
        let bytes = compiled.buffer_bytes(b);
        let over =
            |limit: &'static str, max: u64| GpuError::BufferTooLarge { buffer: desc.name.clone(), bytes, limit, max };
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
    Ok(())
}

/// Each buffer's initial contents read from its `init` file (`None`: zero).
fn read_contents(compiled: &Compiled) -> Result<Vec<Option<Vec<u8>>>, GpuError> {
    let n = compiled.graph.desc.buffers.len();
    let mut contents = Vec::with_capacity(n);
    for b in 0..n {
        contents.push(match compiled.buffer_init_path(b) {
            Some(path) => Some(
                crate::source::read(&path)
                    .map_err(|e| GpuError::Image { path: path.display().to_string(), message: e.to_string() })?,
            ),
            None => None,
        });
    }
    Ok(contents)
}

/// The previous renderer's persistent or history buffer of the same key, if it has one.
/// Persistent and history buffers own their slots, so a kept one is its slot's buffer.
fn kept_buffer(key: Option<&KeepKey>, previous: Option<&Previous<'_>>) -> Option<Kept> {
    let key = key.filter(|k| k.kind != BufferKind::Transient)?;
    let p = previous?;
    let old = p.buffers.keys.iter().position(|k| k.as_ref() == Some(key))?;
    let first = p.buffers.buffers[old].clone()?;
    match &p.buffers.history[old] {
        // This renderer's parity 0 is the copy the previous one would have written next.
        Some(h) if p.parity == 1 => Some((h.other.clone(), Some(first))),
        Some(h) => Some((first, Some(h.other.clone()))),
        None => Some((first, None)),
    }
}

/// One wgpu buffer per slot of the memory plan, with its members' usages: a kept buffer's
/// own where its slot has one.
fn create_slots(
    device: &wgpu::Device,
    compiled: &Compiled,
    memory: &BufferMemory,
    usage: &[wgpu::BufferUsages],
    kept: &[Option<Kept>],
) -> Vec<Option<wgpu::Buffer>> {
    let g = &compiled.graph.desc;
    let mut slots: Vec<Option<wgpu::Buffer>> = vec![None; memory.slot_bytes.len()];
    for (s, slot) in slots.iter_mut().enumerate() {
        let members: Vec<usize> = (0..g.buffers.len()).filter(|&b| memory.slot_of[b] == Some(s)).collect();
        if let Some((first, _)) = members.first().and_then(|&b| kept[b].as_ref()) {
            *slot = Some(first.buffer.clone());
            continue;
        }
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
    slots
}

/// A buffer holding a buffer's initial contents `c`, to copy from (`None` where there are
/// none: zero).
fn init_source(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    desc: &crate::desc::BufferDesc,
    bytes: u64,
    c: &Option<Vec<u8>>,
) -> Option<wgpu::Buffer> {
    c.as_ref().map(|c| {
        let src = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(&format!("{} init", desc.name)),
            size: bytes.max(4).next_multiple_of(4),
            usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&src, 0, &padded(c));
        src
    })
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
        // A history buffer: the copy the last frame wrote.
        let last = if self.clock.total > 0 { 1 - self.parity } else { self.parity };
        let parity = if self.buffers.has_history() { last } else { 0 };
        let Some(gb) = self.buffers.current(b, parity) else { return Ok(None) };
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

    /// Graph buffer `b` and its bytes, for bind groups, copies and indirect calls: a history
    /// buffer's copy of the parity being built.
    pub(super) fn graph_buffer(&self, name: &str) -> Result<&GpuBuffer, GpuError> {
        let b = super::error::lookup(&self.compiled.graph.buffers, "buffer", name)?;
        self.buffers
            .current(b, self.parity)
            .ok_or_else(|| GpuError::NotInGraph { kind: "scheduled buffer", name: name.to_owned() })
    }

    /// A history buffer's copy that passes of the parity being built read as last frame's.
    pub(super) fn previous_buffer(&self, name: &str) -> Result<&GpuBuffer, GpuError> {
        let b = super::error::lookup(&self.compiled.graph.buffers, "buffer", name)?;
        self.buffers
            .previous(b, self.parity)
            .ok_or_else(|| GpuError::NotInGraph { kind: "history buffer", name: name.to_owned() })
    }
}
