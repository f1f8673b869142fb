//! Hover.
use lsp_types::{Hover, HoverParams};
use super::server::Server;
/// Hover.
pub fn hover(_: &mut Server, _: HoverParams) -> Result<Option<Hover>, (i32, String)> { Ok(None) }
