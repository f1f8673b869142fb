//! The plan realized on a wgpu device, and executed.
//!
//! [`GpuContext`] finds an adapter and opens a device; [`Renderer`] creates the graph's
//! textures, pipelines, bind groups and uniform buffer once, then records frames into one
//! command encoder with nothing allocated per frame.

mod arena;
mod blit;
mod buffers;
mod context;
mod copy;
mod deform;
mod depth_copy;
mod error;
mod frame;
mod image_texels;
mod indirect;
mod live;
mod mesh_pool;
mod mipgen;
mod mirrored;
mod on_change;
mod params;
mod pass_binding;
mod pipeline_cache;
mod pipelines;
mod readback;
mod record;
mod renderer;
mod resources;
mod scene_buffers;
mod scene_state;
pub mod shadow;
mod sized;
mod timing;
mod vertex;
mod world_sync;

pub use blit::Blitter;
pub use context::GpuContext;
pub use error::{describe as describe_error, scoped, GpuError};
pub use frame::Frame;
pub use live::LiveError;
pub(crate) use pipelines::fullscreen_pipeline;
pub use readback::{read_colour_texture, read_depth, read_texture, read_texture_at, Image, Level};
pub use renderer::{PassTiming, Uploads};
pub use renderer::{RenderOptions, Renderer};
pub(crate) use timing::GpuTimer;
