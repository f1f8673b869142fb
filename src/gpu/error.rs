//! Errors from the device side.

/// What went wrong on the GPU side, and what tidegraph was doing.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GpuError {
    /// No adapter could be found.
    #[error("no GPU adapter found ({0}); install a Vulkan, Metal or DX12 driver (on Linux without a GPU: Mesa's mesa-vulkan-drivers)")]
    NoAdapter(String),
    /// The adapter refused to open a device.
    #[error("the adapter `{adapter}` could not open a device: {message}")]
    Device {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        message: String,
    },
    /// wgpu reported a validation, internal or out-of-memory error while tidegraph was
    /// doing `what`.
    #[error("wgpu error while {what}: {}", describe(source))]
    Wgpu {
        /// What tidegraph was doing.
        what: String,
        /// wgpu's error.
        #[source]
        source: wgpu::Error,
    },
    /// Waiting for the device, or mapping a buffer, failed while tidegraph was doing `what`.
    #[error("{what} failed: {source}")]
    Wait {
        /// What tidegraph was doing.
        what: String,
        /// wgpu's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// wgpu reported errors outside any error scope (through the device's handler) while
    /// tidegraph was doing `what`.
    #[error("wgpu reported errors while {what}: {}", messages.join("; "))]
    Reported {
        /// What tidegraph was doing.
        what: String,
        /// The errors, as the handler received them.
        messages: Vec<String>,
    },
    /// A texture is larger than the device allows.
    #[error(
        "texture `{texture}` would be {width}x{height}, over the device's max_texture_dimension_2d limit of {limit}"
    )]
    TooLarge {
        /// The texture.
        texture: String,
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The limit.
        limit: u32,
    },
    /// A texture's shape does not fit its size at this output size (more mip levels than
    /// its chain has).
    #[error("texture `{texture}`: {message}")]
    Shape {
        /// The texture.
        texture: String,
        /// Why.
        message: String,
    },
    /// An image file could not be read.
    #[error("cannot load image `{path}`: {message}")]
    Image {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// A buffer is larger than a limit of the device, refused before it is allocated.
    #[error("buffer `{buffer}` would be {bytes} bytes, over the device's {limit} limit of {max}")]
    BufferTooLarge {
        /// The buffer.
        buffer: String,
        /// Its bytes.
        bytes: u64,
        /// The limit's name in `wgpu::Limits`.
        limit: &'static str,
        /// The limit.
        max: u64,
    },
    /// The device lacks a feature the graph needs.
    #[error("{what} needs the device feature {feature}, which this adapter lacks")]
    MissingFeature {
        /// What needs it.
        what: String,
        /// The feature.
        feature: &'static str,
    },
    /// The graph is invalid at this output size (a mip level its chain does not have there):
    /// located diagnostics, as [`crate::Compiled::check_size`] gives them.
    #[error("the graph is invalid at {}x{}:\n{diagnostics}", size.0, size.1)]
    InvalidAtSize {
        /// The output size.
        size: (u32, u32),
        /// What is wrong, located.
        diagnostics: crate::diag::Diagnostics,
    },
    /// The world holds items the graph cannot draw (after a rebuild with a changed graph, or
    /// a world from elsewhere).
    #[error("the world does not fit the graph: {}", errors.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("; "))]
    World {
        /// Each item's error.
        errors: Vec<crate::world::WorldError>,
    },
    /// The output size is zero or not supported.
    #[error("output size {0}x{1} is not supported (each side must be between 1 and {2})")]
    BadSize(u32, u32, u32),
    /// A texture cannot be read back in its format.
    #[error("texture `{0}` cannot be read back ({1})")]
    Readback(String, String),
    /// A description names something its graph lacks: only a `Compiled` edited after
    /// validation can, since validation resolves every name.
    #[error("the graph has no {kind} named `{name}` (was the compiled graph changed after validation?)")]
    NotInGraph {
        /// Texture, sampler or pipeline.
        kind: &'static str,
        /// The name.
        name: String,
    },
}

/// A [`GpuError::Wait`] for `what`.
pub(crate) fn wait_failed(what: &str) -> impl FnOnce(wgpu::PollError) -> GpuError + '_ {
    move |e| GpuError::Wait { what: what.into(), source: Box::new(e) }
}

/// The index of `name` in a graph's name table, or [`GpuError::NotInGraph`].
pub(crate) fn lookup(names: &crate::validate::Names, kind: &'static str, name: &str) -> Result<usize, GpuError> {
    names.get(name).copied().ok_or_else(|| GpuError::NotInGraph { kind, name: name.to_owned() })
}

/// A wgpu error's full text: its description and every cause, not only "Validation Error".
pub fn describe(e: &wgpu::Error) -> String {
    match e {
        wgpu::Error::Validation { description, .. } | wgpu::Error::Internal { description, .. } => description.clone(),
        other => {
            let mut text = other.to_string();
            let mut cause = std::error::Error::source(other);
            while let Some(c) = cause {
                text.push_str(": ");
                text.push_str(&c.to_string());
                cause = c.source();
            }
            text
        }
    }
}

/// Runs `f` inside error scopes for validation, internal (a backend's shader compiler, such as
/// GL's) and out-of-memory errors; any error caught becomes a `GpuError` naming `what`.
#[cfg(not(target_arch = "wasm32"))]
pub fn scoped<T>(device: &wgpu::Device, what: &str, f: impl FnOnce() -> Result<T, GpuError>) -> Result<T, GpuError> {
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let result = f();
    // Scopes pop innermost first.
    let caught =
        [pollster::block_on(memory.pop()), pollster::block_on(internal.pop()), pollster::block_on(validation.pop())];
    let result = result?;
    match caught.into_iter().flatten().next() {
        Some(source) => Err(GpuError::Wgpu { what: what.into(), source }),
        None => Ok(result),
    }
}

/// In the browser a scope's result arrives only after control returns to the page, so `f`
/// runs unscoped: its errors reach the device's uncaptured-error handler, which
/// [`GpuContext::take_uncaptured`](super::GpuContext::take_uncaptured) reads.
#[cfg(target_arch = "wasm32")]
pub fn scoped<T>(_device: &wgpu::Device, _what: &str, f: impl FnOnce() -> Result<T, GpuError>) -> Result<T, GpuError> {
    f()
}
