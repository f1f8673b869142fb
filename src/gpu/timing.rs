//! Per-pass GPU time from timestamp queries, where the device has them.

/// Two timestamps per pass, resolved into a buffer and read back after the frame.
pub struct GpuTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    passes: u32,
    period_ns: f64,
}

impl GpuTimer {
    /// A timer for `passes` passes, or `None` where the device lacks `TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, passes: usize) -> Option<GpuTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) || passes == 0 {
            return None;
        }
        let count = (passes * 2) as u32;
        let bytes = u64::from(count) * 8;
        Some(GpuTimer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps resolved"),
                size: bytes,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            readback: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps read back"),
                size: bytes,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            }),
            passes: passes as u32,
            period_ns: f64::from(queue.get_timestamp_period()),
        })
    }

    /// The render pass timestamp writes of scheduled pass `k`.
    pub fn render_writes(&self, k: usize) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(2 * k as u32),
            end_of_pass_write_index: Some(2 * k as u32 + 1),
        }
    }

    /// The compute pass timestamp writes of scheduled pass `k`.
    pub fn compute_writes(&self, k: usize) -> wgpu::ComputePassTimestampWrites<'_> {
        wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(2 * k as u32),
            end_of_pass_write_index: Some(2 * k as u32 + 1),
        }
    }

    /// A timestamp alone: scheduled pass `k`'s start (`i` 0) or end (1), for passes that
    /// are not render or compute passes, written by an empty compute pass.
    pub fn stamp(&self, k: usize, i: u32) -> wgpu::ComputePassTimestampWrites<'_> {
        let at = 2 * k as u32 + i;
        wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(at),
            end_of_pass_write_index: None,
        }
    }

    /// Records the resolve and the copy to the readback buffer, after the passes.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..self.passes * 2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, self.resolve.size());
    }

    /// Waits for the last frame and returns each pass's GPU milliseconds.
    pub fn read(&self, device: &wgpu::Device) -> Option<Vec<f64>> {
        self.read_spans(device).map(|(passes, _)| passes)
    }

    /// Waits for the last frame and returns each pass's GPU milliseconds, and the
    /// milliseconds from the first pass's start to the last one's end: the passes and every
    /// gap between them (barriers, layout transitions).
    pub fn read_spans(&self, device: &wgpu::Device) -> Option<(Vec<f64>, f64)> {
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        rx.recv().ok()?.ok()?;
        let ms = |ticks: u64| ticks as f64 * self.period_ns / 1e6;
        let spans = {
            let data = slice.get_mapped_range().ok()?;
            let ticks: &[u64] = bytemuck::cast_slice(&data);
            let passes: Vec<f64> = ticks.chunks_exact(2).map(|t| ms(t[1].saturating_sub(t[0]))).collect();
            let whole = match (ticks.first(), ticks.last()) {
                (Some(&first), Some(&last)) => ms(last.saturating_sub(first)),
                _ => 0.0,
            };
            (passes, whole)
        };
        self.readback.unmap();
        Some(spans)
    }
}
