//! What users write: the serde types of graph and scene files.
//!
//! Every struct denies unknown fields; defaults are documented in `docs/graph-format.md`.

mod copy;
mod defaults;
mod format;
mod graph;
mod light_view;
mod pass;
mod pipeline;
mod scene;
mod texture;
mod view;

pub use copy::*;
pub use format::{Format, SampleType};
pub use graph::*;
pub use light_view::*;
pub use pass::*;
pub use pipeline::*;
pub use scene::*;
pub use texture::*;
pub use view::*;
