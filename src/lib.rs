//! # tidegraph
//!
//! A data-driven render graph on wgpu. A frame is declared as data: textures, samplers,
//! pipeline states and passes in a RON graph file, shaders in WGSL, objects in a RON scene.
//! tidegraph loads and validates them without a GPU, orders the passes from what they read
//! and write, and runs them as wgpu passes.
//!
//! The data's way through, one module each:
//!
//! 1. [`load`]: files to [`desc`] types, keeping where every value stands; [`compose`]
//!    resolves includes, templates and options into plain descriptions;
//! 2. [`shader`]: WGSL parsed and validated by naga, bindings reflected;
//! 3. [`validate`]: every check, all errors collected as located [`diag`]nostics;
//! 4. [`plan`]: the schedule (petgraph), culling, texture lifetimes;
//! 5. [`gpu`]: the plan realized on a device and executed into one command encoder.
//!
//! [`compile`] runs steps 1 to 4; [`check`] is the one call for your own tests:
//!
//! ```no_run
//! tidegraph::check("graphs/mirror_floor.ron").unwrap_or_else(|errors| panic!("{errors}"));
//! ```
#![warn(missing_docs)]

// The modules by layer, lowest first, as `docs/architecture.md` lists them: each uses only its
// own layer and those above it here (`tests/layers.rs` holds the code to the list).

// Diagnostics, "did you mean", the files a graph names.
pub mod diag;
pub mod names;
pub mod source;
// The prelude's structs, byte for byte, and their caps.
pub mod layouts;
// What users write.
pub mod desc;
// RON files into located trees and descriptions.
pub mod load;
// Graph files composed; WGSL reflected.
pub mod compose;
pub mod shader;
// The scene model.
pub mod scene;
// glTF files read into it.
pub mod gltf;
// Scene files read and checked, glTF models placed in them.
pub mod scene_file;
// The application's world.
pub mod world;
// The schedule, culling, lifetimes, memory reuse.
pub mod plan;
// Buffers without a GPU: sizes, batches, memory reuse.
pub mod buffers;
// Every check; what the passes draw.
pub mod drawn;
pub mod validate;
// Load, validate and plan: the compiled description.
pub mod compile;
// The compiled description on a device.
pub mod gpu;
// Frames to images, contact sheets, reload, benchmarks, Graphviz, project files.
pub mod bench;
pub mod contact_sheet;
pub mod dot;
pub mod headless;
pub mod project;
pub mod reload;
// Front ends: the language server, a folder of models as one sheet, the browser viewer.
#[cfg(feature = "native")]
pub mod lsp;
#[cfg(not(target_arch = "wasm32"))]
pub mod model_sheet;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use compile::{
    check, check_all_configurations, check_file, check_source, check_with, compile, compile_source,
    compile_source_cached, compile_source_with, compile_with, Compiled, ConfigurationReport,
};
pub use compose::Settings;
pub use diag::{Code, Diagnostic, Diagnostics};
pub use gpu::{Frame, GpuContext, GpuError, Renderer};
pub use world::{World, WorldError};
