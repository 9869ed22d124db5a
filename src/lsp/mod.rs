//! The language server (`duet lsp`), above every level like the command
//! line: a script being written is checked as `duet check` checks it, and
//! planned in the background once it checks clean, and the editor is told
//! what duet knows of it: every finding where it is, the value and
//! dimension of every number, what each name stands for, what each step
//! plans to, and completions, references, renames, an outline and colours.
//!
//! - [`transport`]: the protocol's framing on standard input and output,
//!   forgiving of a bad client.
//! - `server`: the life cycle, the open documents, one handler per request.
//! - `analysis`: one version of a document, checked and indexed once.
//! - `index`: what each piece of the script is, from its syntax tree.
//! - `planner`: the plan of the newest clean version, on its own thread.
//! - `diagnostics`, `hover`, `complete`, `navigate`, `symbols`, `format`:
//!   the answers.
//! - `text`: byte offsets to the protocol's lines and UTF-16 columns.
//!
//! Built on `lsp-server` and `lsp-types`, the synchronous crates
//! rust-analyzer is built on: no async runtime.

mod analysis;
mod complete;
mod diagnostics;
mod format;
mod hover;
mod index;
mod lex;
mod navigate;
mod planner;
mod server;
mod symbols;
#[cfg(test)]
mod tests;
mod text;
pub mod transport;

pub use server::Exit;

/// Serves the protocol on `connection` until the client exits or goes
/// away.
pub fn serve(connection: &lsp_server::Connection) -> Exit {
    server::Server::new(connection).run()
}

/// Serves the protocol on standard input and output. The exit code the
/// protocol asks for: 0 after `shutdown` then `exit`, 1 otherwise.
pub fn stdio() -> std::io::Result<i32> {
    let (connection, threads) = transport::stdio()?;
    let exit = serve(&connection);
    drop(connection);
    threads.join();
    Ok(match exit {
        Exit::Clean => 0,
        Exit::Abrupt => 1,
    })
}
