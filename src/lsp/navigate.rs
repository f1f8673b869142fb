//! Navigation.
use lsp_types::{GotoDefinitionParams, GotoDefinitionResponse, Location, ReferenceParams};
use super::server::Server;
/// Definition.
pub fn definition(_: &mut Server, _: GotoDefinitionParams) -> Result<Option<GotoDefinitionResponse>, (i32, String)> { Ok(None) }
/// References.
pub fn references(_: &mut Server, _: ReferenceParams) -> Result<Option<Vec<Location>>, (i32, String)> { Ok(None) }
