//! GPU time per pass from timestamp queries: a begin and an end stamp per pass, resolved
//! after the frame and read back on request.

pub struct Timer {
    queries: wgpu::QuerySet,
    resolved: wgpu::Buffer,
    readable: wgpu::Buffer,
    stamps: u32,
    nanoseconds_per_tick: f64,
}

impl Timer {
    /// `None` where the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, passes: u32) -> Option<Timer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let stamps = 2 * passes;
        let buffer = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: u64::from(stamps) * 8,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Timer {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: None,
                ty: wgpu::QueryType::Timestamp,
                count: stamps,
            }),
            resolved: buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            readable: buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
            stamps,
            nanoseconds_per_tick: f64::from(queue.get_timestamp_period()),
        })
    }

    /// The stamps of pass `k` of the frame.
    pub fn pass(&self, k: u32) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * k),
            end_of_pass_write_index: Some(2 * k + 1),
        }
    }

    /// Recorded after the frame's passes.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..self.stamps, &self.resolved, 0);
        encoder.copy_buffer_to_buffer(&self.resolved, 0, &self.readable, 0, u64::from(self.stamps) * 8);
    }

    /// The last frame's milliseconds, summed over its passes (waits for the frame).
    pub fn total_ms(&self, device: &wgpu::Device) -> Option<f64> {
        let slice = self.readable.slice(..);
        let (send, receive) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = send.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        receive.recv().ok()?.ok()?;
        let ticks: u64 = {
            let bytes = slice.get_mapped_range().ok()?;
            let stamps: &[u64] = bytemuck::cast_slice(&bytes);
            stamps
                .chunks_exact(2)
                .map(|pass| match pass {
                    [begin, end] => end.saturating_sub(*begin),
                    _ => 0,
                })
                .sum()
        };
        self.readable.unmap();
        Some(ticks as f64 * self.nanoseconds_per_tick / 1e6)
    }
}
