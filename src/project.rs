//! `tidegraph.ron`, the project file: the graph the commands draw by default, and option
//! values for every graph run where it stands that declares them. The command line and the
//! language server read it the same way.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::compose::{Settings, Value};
use crate::diag::Diagnostics;

/// The project file's name.
pub const PROJECT_FILE: &str = "tidegraph.ron";

/// What the project file says.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Project", deny_unknown_fields)]
pub struct Project {
    /// The default graph, relative to the project file.
    pub default_graph: String,
    /// Option values for every graph the project runs that declares them (others ignore
    /// them); `--set` overrides them.
    #[serde(default)]
    pub options: BTreeMap<String, Value>,
}

impl Project {
    /// Reads a project file (through the current [`crate::source`]).
    pub fn read(path: &Path) -> Result<Project, Diagnostics> {
        crate::load::parse_file::<Project>(path, "Project").map(|p| p.value)
    }

    /// Its option values, each set where a graph declares it.
    pub fn settings(&self) -> Settings {
        self.options.iter().fold(Settings::none(), |s, (k, v)| s.set_where_declared(k, v))
    }
}
