//! The `tidegraph` command line.

mod bench;
mod dot;
// The showcase written by hand, for `bench --against-baseline`; it lives with the benchmarks
// because it knows that one frame's passes, which the framework does not.
#[path = "../../../benches/baseline/handwritten.rs"]
mod handwritten;
mod lsp;
mod overlay;
mod plan;
mod project;
mod render;
mod sheet;
mod stress;
mod timeline;
mod validate;
mod view;
mod watch;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit status for invalid input files.
pub const EXIT_INVALID: u8 = 1;
/// Exit status for usage and I/O errors.
pub const EXIT_USAGE: u8 = 2;
/// Exit status for GPU failures (no adapter, device errors).
pub const EXIT_GPU: u8 = 3;

#[derive(Parser)]
#[command(name = "tidegraph", version, about = "A data-driven render graph on wgpu")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame headless to a PNG.
    Render(render::Args),
    /// Check graph and scene files without a GPU.
    Validate {
        /// Graph or scene files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Set a graph option (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Check every configuration of the graphs' options (every combination where there
        /// are few, else every pair of values).
        #[arg(long)]
        all_configurations: bool,
        /// Also check what depends on the output size (mip chains of `Output` and `Scale`
        /// textures) at this size.
        #[arg(long, value_parser = parse_size)]
        size: Option<(u32, u32)>,
    },
    /// Show the schedule: pass order, culled passes and texture lifetimes.
    Plan(plan::Args),
    /// Show the graph in a window, following edits to its files.
    View(view::Args),
    /// Measure per-pass GPU and CPU times over many frames.
    Bench(bench::Args),
    /// Draw every glTF file of a folder through a graph, as one labelled contact sheet.
    Sheet(sheet::Args),
    /// Print the graph in Graphviz DOT.
    Dot {
        #[command(flatten)]
        input: GraphArgs,
    },
    /// Serve the Language Server Protocol on stdin and stdout, for editors (see
    /// docs/editors.md).
    Lsp,
}

fn main() -> ExitCode {
    quiet_headless_environment();
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Render(args) => render::run(args),
        Command::Validate { files, set, all_configurations, size } => {
            validate::run(&files, &set, all_configurations, size)
        }
        Command::Plan(args) => plan::run(args),
        Command::Dot { input } => dot::run(&input),
        Command::View(args) => view::run(args),
        Command::Bench(args) => bench::run_cli(args),
        Command::Sheet(args) => sheet::run(args),
        Command::Lsp => lsp::run(),
    };
    ExitCode::from(code)
}

/// Sets up the process before any thread starts. Rust ignores SIGPIPE, so printing into a
/// closed pipe (`tidegraph plan X | head -1`) would panic; restored, the pipe's reader
/// ending ends this process quietly with the usual status, as it ends `cat`. And without a
/// desktop session (no `XDG_RUNTIME_DIR`), Mesa's Vulkan device-select layer, which only
/// orders GPUs for a display, would print an error for each instance it sees: it is turned
/// off there.
fn quiet_headless_environment() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() && std::env::var_os("NODEVICE_SELECT").is_none() {
        // Before any other thread exists to read the environment.
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

/// Parses `WxH`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("bad width in `{s}`"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("bad height in `{s}`"))?;
    if w == 0 || h == 0 {
        return Err(format!("`{s}`: width and height must be at least 1"));
    }
    Ok((w, h))
}

/// The graph and scene arguments of every command that takes one graph: `render`, `bench`,
/// `view`, `plan` and `dot`.
#[derive(clap::Args)]
pub struct GraphArgs {
    /// The graph file (default: the one `tidegraph.ron` names).
    #[arg(long, conflicts_with = "file")]
    pub graph: Option<std::path::PathBuf>,
    /// The graph file, as `--graph` gives it.
    #[arg(value_name = "GRAPH")]
    pub file: Option<std::path::PathBuf>,
    /// The scene file (default: the one the graph names).
    #[arg(long)]
    pub scene: Option<std::path::PathBuf>,
    /// Set a graph option, over the project file's (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

impl GraphArgs {
    /// The graph given or the project's default, compiled, with diagnostics printed; `Err`
    /// is the exit status.
    pub fn open(&self) -> Result<(std::path::PathBuf, tidegraph::Compiled), u8> {
        let graph = project::graph_or_default(self.graph.clone().or_else(|| self.file.clone())).map_err(|e| {
            eprintln!("error: {e}");
            EXIT_USAGE
        })?;
        let settings = settings_or_report(&self.set)?;
        let compiled = compile_or_report(&graph, self.scene.as_deref(), &settings)?;
        Ok((graph, compiled))
    }
}

/// The project file's option settings with `--set NAME=VALUE` over them; `Err` is the exit
/// status after printing why.
pub fn settings_or_report(set: &[String]) -> Result<tidegraph::Settings, u8> {
    let mut settings = project::settings().map_err(|e| {
        eprint!("{e}");
        EXIT_USAGE
    })?;
    for s in set {
        settings.parse_assignment(s).map_err(|e| {
            eprintln!("error: --set {e}");
            EXIT_USAGE
        })?;
    }
    Ok(settings)
}

/// The default adapter's device, or the exit status after printing why there is none.
pub fn open_gpu() -> Result<tidegraph::GpuContext, u8> {
    tidegraph::GpuContext::headless().map_err(|e| {
        eprintln!("error: {e}");
        EXIT_GPU
    })
}

/// Compiles a graph, printing its diagnostics; `Err` is the exit status.
pub fn compile_or_report(
    graph: &std::path::Path,
    scene: Option<&std::path::Path>,
    settings: &tidegraph::Settings,
) -> Result<tidegraph::Compiled, u8> {
    if !graph.is_file() {
        eprintln!("error: cannot read graph file `{}`", graph.display());
        return Err(EXIT_USAGE);
    }
    if let Some(s) = scene {
        if !s.is_file() {
            eprintln!("error: cannot read scene file `{}`", s.display());
            return Err(EXIT_USAGE);
        }
    }
    match tidegraph::compile_with(graph, scene, settings) {
        Ok(c) => {
            if !c.warnings.is_empty() {
                eprint!("{}", c.warnings);
            }
            Ok(c)
        }
        Err(d) => {
            eprint!("{d}");
            Err(invalid_or_usage(&d))
        }
    }
}

/// Exit status for failed compilation: usage (2) when only the settings were wrong (an
/// unknown option, a value outside its type), else invalid input (1).
pub fn invalid_or_usage(d: &tidegraph::Diagnostics) -> u8 {
    use tidegraph::Code;
    let setting = |e: &tidegraph::Diagnostic| {
        matches!(e.code, Code::UnknownOption | Code::OptionValue) && e.source_line.is_none()
    };
    if d.errors().all(setting) {
        EXIT_USAGE
    } else {
        EXIT_INVALID
    }
}
