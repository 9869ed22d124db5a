//! `duet model`: evaluate one arm's kinematics and dynamics at a state.

use super::{Context, ExitStatus};

#[derive(Debug, clap::Args)]
pub struct ModelArgs {}

pub fn run(_ctx: &Context, _args: &ModelArgs) -> ExitStatus {
    ExitStatus::Failure
}
