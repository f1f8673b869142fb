//! Completion.
use lsp_types::{CompletionParams, CompletionResponse};
use super::server::Server;
/// Completion.
pub fn completion(_: &mut Server, _: CompletionParams) -> Result<Option<CompletionResponse>, (i32, String)> { Ok(None) }
