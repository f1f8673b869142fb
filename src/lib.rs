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

pub mod bench;
pub mod buffers;
pub mod compile;
pub mod compose;
pub mod contact_sheet;
pub mod desc;
pub mod diag;
pub mod dot;
pub mod drawn;
pub mod gltf;
pub mod gpu;
pub mod headless;
pub mod layouts;
pub mod load;
#[cfg(feature = "native")]
pub mod lsp;
#[cfg(not(target_arch = "wasm32"))]
pub mod model_sheet;
pub mod names;
pub mod plan;
pub mod project;
pub mod reload;
pub mod scene;
pub mod scene_file;
pub mod shader;
pub mod source;

pub mod validate;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod world;

pub use compile::{
    check, check_all_configurations, check_file, check_source, check_with, compile, compile_source,
    compile_source_cached, compile_source_with, compile_with, Compiled, ConfigurationReport,
};
pub use compose::Settings;
pub use diag::{Code, Diagnostic, Diagnostics};

pub use gpu::{Frame, GpuContext, GpuError, Renderer};
pub use world::{World, WorldError};
