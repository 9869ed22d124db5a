//! `duet check`: parse and check a script, report every diagnostic.

use super::{Context, ExitStatus, Format};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The script to check; `-` reads standard input.
    pub file: PathBuf,
    /// Output format of the diagnostics.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
}

pub fn run(_ctx: &Context, _args: &CheckArgs) -> ExitStatus {
    ExitStatus::Failure
}
