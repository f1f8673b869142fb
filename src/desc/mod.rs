//! What users write: the serde types of graph and scene files.
//!
//! Every struct denies unknown fields; defaults are documented in `docs/graph-format.md`.

mod animation;
mod buffer;
mod buffer_copy;
mod camera;
mod copy;
mod defaults;
mod format;
mod generate_mips;
mod graph;
mod light_view;
mod pass;
mod pipeline;
mod scene;
mod texture;
mod view;
mod viewport;

#[cfg(test)]
mod docs_examples;

pub use animation::*;
pub use buffer::*;
pub use buffer_copy::*;
pub use camera::Projection;
pub use copy::*;
pub use format::{Format, SampleType};
pub use generate_mips::*;
pub use graph::*;
pub use light_view::*;
pub use pass::*;
pub use pipeline::*;
pub use scene::*;
pub use texture::*;
pub use view::*;
pub use viewport::Region;
