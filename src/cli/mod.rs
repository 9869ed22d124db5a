//! The `duet` command: the arguments, and the dispatch to one module per
//! subcommand (`check`, `plan`, `run`, `compare`, `model`, `fmt`, `lsp`;
//! `compare --slurm` in `slurm`; `completions` and `man` in `shell`; `schema`); beside them
//! what the subcommands share: reading and checking a script with its robot
//! (`script`), printing findings (`output`), the output folder and writing
//! files whole (`outdir`), the progress bar (`progress`), `--set` (`set`)
//! and the grid of `compare` (`grid`). The levels below are the library's
//! (`duet::...`), which the command calls.
//!
//! Exit codes (documented in README.md and `duet --help`): 0 success
//! (warnings allowed); 1 the input (script, robot file, numbers) has errors;
//! 2 bad command line (clap's own code, a bad `--set`, an `--out` folder
//! that cannot be written or that another duet is writing), a failure of
//! duet itself, or of writing the outputs; 3 the task failed while running
//! (`duet run`); 130 and 143 stopped by SIGINT and SIGTERM.

mod check;
mod compare;
mod fmt;
mod grid;
mod lsp;
mod model;
mod outdir;
mod output;
mod plan;
mod progress;
mod run;
mod schema;
mod script;
mod set;
mod shell;
mod slurm;

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

/// duet — interpreter for dual-arm robot assembly task scripts.
#[derive(Debug, Parser)]
#[command(name = "duet", version, propagate_version = true, about, long_about = None)]
#[command(
    after_help = "Exit codes: 0 success, 1 the input has errors, 2 bad command line (an --out folder that cannot be written or is another duet's) or a failure of duet itself, 3 the task failed while running (duet run), 130/143 stopped by SIGINT/SIGTERM."
)]
pub struct Args {
    /// When to colour the output.
    #[arg(long, value_enum, default_value_t = ColorChoice::Auto, global = true)]
    pub color: ColorChoice,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check a .task script and report every error in it.
    Check(check::CheckArgs),
    /// Plan a script without running it: phases, trajectories, torques,
    /// interaction bounds, and every reason it cannot be done.
    Plan(plan::PlanArgs),
    /// Run a script on the simulated dual arm under the controllers and
    /// report how it went, phase by phase.
    Run(run::RunArgs),
    /// Run a script over a grid of controllers, plant values and seeds in
    /// parallel and compare the runs, one row per case.
    Compare(compare::CompareArgs),
    /// Evaluate the model of one arm at a state and print it as JSON.
    Model(model::ModelArgs),
    /// Serve the Language Server Protocol on standard input and output.
    Lsp(lsp::LspArgs),
    /// Rewrite scripts in the canonical layout (`--check`: print what would change).
    Fmt(fmt::FmtArgs),
    /// Print the completion script of a shell (bash, zsh, fish, powershell).
    Completions(shell::CompletionsArgs),
    /// Print a manual page in roff, or write them all into a folder.
    Man(shell::ManArgs),
    /// Print the JSON Schema of an output: summary, plan, check or compare.
    Schema(schema::SchemaArgs),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ColorChoice {
    Auto,
    Always,
    Never,
}

/// How diagnostics are printed: for people or for programs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Human,
    Json,
}

/// What a subcommand reports back to the process.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitStatus {
    /// Everything worked (warnings may have been printed).
    Success,
    /// The input has errors: a bad script, robot file or number.
    Failure,
    /// duet itself failed (an internal error, never the input's fault).
    Error,
    /// The command line is wrong (a bad `--set`).
    Usage,
    /// The task failed while running.
    RunFailed,
}

impl ExitStatus {
    /// The status of a list of findings: an internal one wins, then any
    /// error.
    pub fn of(findings: &[duet::report::Finding]) -> ExitStatus {
        if findings.iter().any(duet::report::Finding::is_internal) {
            ExitStatus::Error
        } else if findings.iter().any(duet::report::Finding::is_error) {
            ExitStatus::Failure
        } else {
            ExitStatus::Success
        }
    }
}

impl From<ExitStatus> for ExitCode {
    fn from(status: ExitStatus) -> ExitCode {
        match status {
            ExitStatus::Success => ExitCode::from(0),
            ExitStatus::Failure => ExitCode::from(1),
            ExitStatus::Error | ExitStatus::Usage => ExitCode::from(2),
            ExitStatus::RunFailed => ExitCode::from(run::RUN_FAILED),
        }
    }
}

/// Settings every subcommand shares.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    /// Colour diagnostics on standard error.
    pub color: bool,
    /// When the command started: a run's `wall_time_s` counts from here.
    pub started: std::time::Instant,
}

impl Context {
    /// The style for reports written to standard error.
    pub fn style(&self) -> duet::report::Style {
        duet::report::Style {
            color: self.color,
            width: 100,
        }
    }
}

/// Colour when standard error is a terminal, unless NO_COLOR is set or
/// CLICOLOR is 0; CLICOLOR_FORCE (not 0) colours even when it is not.
fn auto_color() -> bool {
    let set = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    let is = |name: &str, value: &str| std::env::var_os(name).is_some_and(|v| v == value);
    if set("NO_COLOR") {
        return false;
    }
    if set("CLICOLOR_FORCE") && !is("CLICOLOR_FORCE", "0") {
        return true;
    }
    !is("CLICOLOR", "0") && std::io::stderr().is_terminal()
}

pub fn main() -> ExitCode {
    let started = std::time::Instant::now();
    outdir::remove_temporaries_on_signals();
    let args = Args::parse();
    let color = match args.color {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => auto_color(),
    };
    let ctx = Context { color, started };
    let run = std::panic::AssertUnwindSafe(|| match &args.command {
        Command::Check(a) => check::run(&ctx, a),
        Command::Plan(a) => plan::run(&ctx, a),
        Command::Run(a) => run::run(&ctx, a),
        Command::Compare(a) => compare::run(&ctx, a),
        Command::Model(a) => model::run(&ctx, a),
        Command::Lsp(a) => lsp::run(&ctx, a),
        Command::Fmt(a) => fmt::run(&ctx, a),
        Command::Completions(a) => shell::completions(a),
        Command::Man(a) => shell::man(a),
        Command::Schema(a) => schema::run(a),
    });
    // A panic is a failure of duet itself: the hook has printed where it
    // happened; report it as such and exit with 2.
    let status = std::panic::catch_unwind(run).unwrap_or_else(|_| {
        output::emit_internal(&ctx, Format::Human, "it stopped on an unexpected condition")
    });
    status.into()
}
