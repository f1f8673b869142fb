//! `tidegraph lsp`: a language server for graph files, scene files and the WGSL files graphs
//! name, over stdio. Everything it says comes from the code `tidegraph validate` runs:
//! diagnostics from unsaved buffers (of the edited graph, and of every graph that includes
//! the edited file or uses the edited shader), and hover, go-to-definition, references,
//! completion, rename and code actions from the files' trees and the last compile.
//!
//! One concept per file: [`transport`] (JSON-RPC frames, bad ones answered), [`server`]
//! (the loop and its dispatch), [`documents`] and [`encoding`] (open texts, positions in the
//! client's unit), [`overlay`] (buffers over files, what a compile read), [`workspace`] (the
//! files and what each names), [`analysis`], [`worker`] and [`store`] (validation off the
//! main thread, superseded results dropped), [`publish`] (diagnostics in the protocol's
//! terms); [`symbols`] and [`lookup`] (the names files declare and use, across includes)
//! for [`hover`] (with [`describe`] and [`binding`]), [`navigate`] and [`rename`];
//! [`context`] and [`fields`] (the cursor's place, graph-format.md's tables) for
//! [`complete`]; [`actions`].

pub mod actions;
pub mod analysis;
pub mod binding;
pub mod capabilities;
pub mod complete;
pub mod context;
pub mod describe;
pub mod documents;
pub mod encoding;
pub mod fields;
pub mod hover;
pub mod lookup;
pub mod navigate;
pub mod overlay;
pub mod publish;
pub mod rename;
pub mod server;
pub mod store;
pub mod supersede;
pub mod symbols;
pub mod transport;
pub mod worker;
pub mod workspace;

/// Serves the protocol on stdin and stdout until the client says `exit` or the input ends.
pub fn run_stdio() -> std::io::Result<()> {
    let input = std::io::BufReader::new(std::io::stdin());
    let (connection, threads) = transport::connect(input, std::io::stdout());
    server::serve(connection)?;
    for t in threads {
        let _ = t.join();
    }
    Ok(())
}
