//! What users write: the serde types of graph and scene files.
//!
//! Every struct denies unknown fields; defaults are documented in `docs/graph-format.md`.

mod format;
mod graph;
mod scene;

pub use format::Format;
pub use graph::*;
pub use scene::*;
