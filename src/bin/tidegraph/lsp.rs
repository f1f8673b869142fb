//! `tidegraph lsp`: the language server, on stdin and stdout (see `docs/editors.md`).

/// Serves until the client exits; the exit status is 2 when stdio itself failed.
pub fn run() -> u8 {
    match tidegraph::lsp::run_stdio() {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: tidegraph lsp: {e}");
            crate::EXIT_USAGE
        }
    }
}
