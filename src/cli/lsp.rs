//! `duet lsp`: the language server, on standard input and output.

use super::{Context, ExitStatus};

#[derive(Debug, clap::Args)]
pub struct LspArgs {
    /// Talk over standard input and output (the only way there is; editors
    /// that name their transport pass this).
    #[arg(long)]
    pub stdio: bool,
}

pub fn run(_ctx: &Context, _args: &LspArgs) -> ExitStatus {
    match duet::lsp::stdio() {
        Ok(0) => ExitStatus::Success,
        Ok(_) => ExitStatus::Failure,
        Err(e) => {
            eprintln!("error: duet lsp cannot start: {e}");
            ExitStatus::Error
        }
    }
}
