//! Rename.
use lsp_types::{PrepareRenameResponse, RenameParams, TextDocumentPositionParams, WorkspaceEdit};
use super::server::Server;
/// Prepare.
pub fn prepare(_: &mut Server, _: TextDocumentPositionParams) -> Result<Option<PrepareRenameResponse>, (i32, String)> { Ok(None) }
/// Rename.
pub fn rename(_: &mut Server, _: RenameParams) -> Result<Option<WorkspaceEdit>, (i32, String)> { Ok(None) }
