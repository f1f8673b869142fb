//! Finding an adapter and opening a device, headless.

use std::sync::{Arc, Mutex};

use super::GpuError;

/// An adapter, its device and queue, and what they can do.
pub struct GpuContext {
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter's name, type and backend.
    pub info: wgpu::AdapterInfo,
    /// Errors that wgpu reported outside any error scope, and device loss, kept instead of
    /// panicking.
    pub uncaptured: Arc<Mutex<Vec<String>>>,
}

impl GpuContext {
    /// Opens the default adapter (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME` and
    /// `WGPU_POWER_PREF` choose another), with the optional features tidegraph uses when the
    /// adapter has them: clip distances and timestamp queries.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn headless() -> Result<GpuContext, GpuError> {
        // Vulkan, Metal or DX12 first; GL (Mesa's llvmpipe where nothing else is installed)
        // only when none of them has an adapter. WGPU_BACKEND overrides both.
        let chosen = wgpu::Backends::from_env();
        let mut last = String::from("no backend tried");
        for backends in [chosen.unwrap_or(wgpu::Backends::PRIMARY), wgpu::Backends::GL] {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            match pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(&instance, None)) {
                Ok(adapter) => return Self::from_adapter(adapter),
                Err(e) => last = e.to_string(),
            }
            if chosen.is_some() {
                break;
            }
        }
        Err(GpuError::NoAdapter(last))
    }

    /// Opens a device on a given adapter.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<GpuContext, GpuError> {
        pollster::block_on(Self::open(adapter))
    }

    /// [`GpuContext::from_adapter`], awaited: the browser cannot block on the device.
    pub async fn open(adapter: wgpu::Adapter) -> Result<GpuContext, GpuError> {
        let info = adapter.get_info();
        // Indirect draws start at their batch's instance (`first_instance`): see gpu/indirect.rs.
        let wanted =
            wgpu::Features::CLIP_DISTANCES | wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::INDIRECT_FIRST_INSTANCE;
        let features = adapter.features() & wanted;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("tidegraph"),
                required_features: features,
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device { adapter: info.name.clone(), message: e.to_string() })?;
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(super::error::describe(&e));
            }
        }));
        let lost = uncaptured.clone();
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut v) = lost.lock() {
                v.push(format!("device lost ({reason:?}): {message}"));
            }
        });
        Ok(GpuContext { adapter, device, queue, info, uncaptured })
    }

    /// One line naming the adapter: name, type and backend.
    pub fn describe(&self) -> String {
        format!("{} ({:?}, {:?})", self.info.name, self.info.device_type, self.info.backend)
    }

    /// Takes the errors wgpu reported outside error scopes since the last call.
    pub fn take_uncaptured(&self) -> Vec<String> {
        self.uncaptured.lock().map(|mut v| std::mem::take(&mut *v)).unwrap_or_default()
    }
}
