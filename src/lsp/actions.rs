//! Code actions.
use lsp_types::{CodeActionParams, CodeActionResponse};
use super::server::Server;
/// Code actions.
pub fn code_actions(_: &mut Server, _: CodeActionParams) -> Result<Option<CodeActionResponse>, (i32, String)> { Ok(None) }
