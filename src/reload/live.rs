//! A graph that follows its files: compiled and built beside the running state, swapped in
//! only when every step succeeded.

use std::path::{Path, PathBuf};
use web_time::Instant;

use crate::compile::compile_with;
use crate::compose::Settings;
use crate::gpu::{GpuContext, RenderOptions, Renderer};

/// What a reload did.
#[derive(Clone, Debug, PartialEq)]
pub enum ReloadOutcome {
    /// The new state is running.
    Reloaded {
        /// Milliseconds to compile, validate and build the new state.
        ms: f64,
        /// Pipelines compiled; the others were reused.
        pipelines_built: usize,
    },
    /// The old state keeps running; `message` holds the located diagnostics.
    Failed {
        /// What went wrong, as printed.
        message: String,
        /// Whether it is the same message as the last failure (print it once).
        repeated: bool,
    },
}

/// A graph, its scene and shaders, realized, following edits to its files.
pub struct LiveGraph {
    graph: PathBuf,
    scene: Option<PathBuf>,
    renderer: Renderer,
    files: Vec<PathBuf>,
    last_error: Option<String>,
}

impl LiveGraph {
    /// Compiles and builds the first state; errors are returned as printed text.
    pub fn new(
        ctx: &GpuContext,
        graph: &Path,
        scene: Option<&Path>,
        size: (u32, u32),
        options: RenderOptions,
    ) -> Result<LiveGraph, String> {
        Self::with_settings(ctx, graph, scene, size, options, &Settings::none())
    }

    /// [`LiveGraph::new`] with the graph's options set; reloads keep them.
    pub fn with_settings(
        ctx: &GpuContext,
        graph: &Path,
        scene: Option<&Path>,
        size: (u32, u32),
        options: RenderOptions,
        settings: &Settings,
    ) -> Result<LiveGraph, String> {
        let compiled = compile_with(graph, scene, settings).map_err(|d| d.to_string())?;
        let files = compiled.files();
        let renderer =
            Renderer::with_options(&ctx.device, &ctx.queue, compiled, size, options).map_err(|e| e.to_string())?;
        Ok(LiveGraph {
            graph: graph.to_path_buf(),
            scene: scene.map(Path::to_path_buf),
            renderer,
            files,
            last_error: None,
        })
    }

    /// Compiles and builds the files' current state beside the running one, and swaps it in
    /// if everything succeeded. On failure the running state is untouched.
    pub fn reload(&mut self, ctx: &GpuContext) -> ReloadOutcome {
        let settings = self.renderer.compiled().settings.clone();
        self.set_options(ctx, &settings)
    }

    /// Rebuilds the running graph with other option values, as a reload does: unchanged
    /// pipelines and persistent textures are kept, and a failure keeps the running state.
    pub fn set_options(&mut self, ctx: &GpuContext, settings: &Settings) -> ReloadOutcome {
        let start = Instant::now();
        let result =
            compile_with(&self.graph, self.scene.as_deref(), settings).map_err(|d| d.to_string()).and_then(|c| {
                let files = c.files();
                self.renderer.rebuild(&ctx.device, &ctx.queue, c).map(|r| (r, files)).map_err(|e| e.to_string())
            });
        match result {
            Ok((renderer, files)) => {
                self.renderer = renderer;
                self.files = files;
                self.last_error = None;
                ReloadOutcome::Reloaded {
                    ms: start.elapsed().as_secs_f64() * 1e3,
                    pipelines_built: self.renderer.pipelines_built(),
                }
            }
            Err(message) => {
                let repeated = self.last_error.as_ref() == Some(&message);
                self.last_error = Some(message.clone());
                ReloadOutcome::Failed { message, repeated }
            }
        }
    }

    /// Rebuilds with one option changed and the others as the running state has them (set,
    /// or left to their defaults, so that a default edited in the file is followed), as the
    /// viewer's controls do. The value holds for graphs that declare the option, so a later
    /// edit that removes it still reloads.
    pub fn set_option(&mut self, ctx: &GpuContext, name: &str, value: impl ToString) -> ReloadOutcome {
        let settings = self.renderer.compiled().settings.clone().set_where_declared(name, value);
        self.set_options(ctx, &settings)
    }

    /// The running renderer.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The running renderer, to render or resize.
    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// Every file the running state was built from.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// The last failure's message, while the files are still broken.
    pub fn error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }
}
