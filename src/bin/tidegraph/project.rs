//! `tidegraph.ron`, the project file in the current directory: what `render` draws by default.

use std::path::{Path, PathBuf};

use serde::Deserialize;

/// The project file's name.
pub const PROJECT_FILE: &str = "tidegraph.ron";

#[derive(Deserialize)]
#[serde(rename = "Project", deny_unknown_fields)]
struct Project {
    default_graph: String,
    /// Option values for every graph the project runs that declares them (others ignore
    /// them); `--set` overrides them.
    #[serde(default)]
    options: std::collections::BTreeMap<String, tidegraph::compose::Value>,
}

/// The project file's option settings (none without a project file); `Err` holds the message.
pub fn settings() -> Result<tidegraph::Settings, String> {
    let path = Path::new(PROJECT_FILE);
    if !path.is_file() {
        return Ok(tidegraph::Settings::none());
    }
    let parsed = tidegraph::load::parse_file::<Project>(path, "Project").map_err(|d| d.to_string())?;
    Ok(parsed.value.options.iter().fold(tidegraph::Settings::none(), |s, (k, v)| s.set_where_declared(k, v)))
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
    let parsed = tidegraph::load::parse_file::<Project>(path, "Project").map_err(|d| d.to_string())?;
    Ok(tidegraph::load::resolve(path, &parsed.value.default_graph))
}
