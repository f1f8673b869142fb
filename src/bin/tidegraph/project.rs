//! `tidegraph.ron`, the project file in the current directory: what `render` draws by default.

use std::path::{Path, PathBuf};

use tidegraph::project::Project;
pub use tidegraph::project::PROJECT_FILE;

/// The project file's option settings (none without a project file); `Err` holds the message.
pub fn settings() -> Result<tidegraph::Settings, String> {
    let path = Path::new(PROJECT_FILE);
    if !path.is_file() {
        return Ok(tidegraph::Settings::none());
    }
    Ok(Project::read(path).map_err(|d| d.to_string())?.settings())
}

/// The graph to use: the one given, else the project's default. `Err` holds the message.
pub fn graph_or_default(given: Option<PathBuf>) -> Result<PathBuf, String> {
    if let Some(g) = given {
        return Ok(g);
    }
    let path = Path::new(PROJECT_FILE);
    if !path.is_file() {
        return Err(format!("no --graph given, and no {PROJECT_FILE} in the current directory names a default graph"));
    }
    let project = Project::read(path).map_err(|d| d.to_string())?;
    Ok(tidegraph::load::resolve(path, &project.default_graph))
}
