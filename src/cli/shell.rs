//! `duet completions` and `duet man`: the shell's completion scripts and the
//! manual pages, both generated from the command's own definition (clap's
//! `Command`), so that they name exactly the subcommands and options `duet`
//! takes.

use std::io::Write as _;
use std::path::PathBuf;

use clap::CommandFactory as _;
use clap_complete::Shell;

use super::outdir::{Access, OutDir};
use super::{Args, ExitStatus};

#[derive(Debug, clap::Args)]
pub struct CompletionsArgs {
    /// The shell to complete in (where to install each: docs/cli.md).
    #[arg(value_enum)]
    pub shell: ShellChoice,
}

/// The shells `duet completions` writes for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ShellChoice {
    Bash,
    Zsh,
    Fish,
    Powershell,
}

impl From<ShellChoice> for Shell {
    fn from(s: ShellChoice) -> Shell {
        match s {
            ShellChoice::Bash => Shell::Bash,
            ShellChoice::Zsh => Shell::Zsh,
            ShellChoice::Fish => Shell::Fish,
            ShellChoice::Powershell => Shell::PowerShell,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct ManArgs {
    /// The page to print on standard output: a subcommand's (`duet man
    /// run`), or without it the main page.
    #[arg(conflicts_with = "out")]
    pub page: Option<String>,
    /// Write every page (duet.1 and duet-SUBCOMMAND.1 for each subcommand)
    /// into this folder instead, e.g. /usr/local/share/man/man1.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Prints the completion script of `args.shell` on standard output.
pub fn completions(args: &CompletionsArgs) -> ExitStatus {
    let mut out = Vec::new();
    clap_complete::generate(
        Shell::from(args.shell),
        &mut Args::command(),
        "duet",
        &mut out,
    );
    write_stdout(&out)
}

/// The command as the pages describe it: built, so that each subcommand
/// knows its display name (`duet-run`), without clap's `help` subcommand.
fn command() -> clap::Command {
    let mut cmd = Args::command().disable_help_subcommand(true);
    cmd.build();
    cmd
}

/// The manual page of `cmd`, in roff.
fn page(cmd: clap::Command) -> std::io::Result<(String, Vec<u8>)> {
    let man = clap_mangen::Man::new(cmd);
    let mut roff = Vec::new();
    man.render(&mut roff)?;
    Ok((man.get_filename(), roff))
}

/// Prints one page, or writes them all into `--out`.
pub fn man(args: &ManArgs) -> ExitStatus {
    let cmd = command();
    let Some(dir) = &args.out else {
        let chosen = match &args.page {
            None => cmd,
            Some(name) => match cmd.find_subcommand(name) {
                Some(sub) => sub.clone(),
                None => {
                    let names: Vec<&str> = cmd.get_subcommands().map(|s| s.get_name()).collect();
                    eprintln!(
                        "error: duet has no subcommand `{name}`; its pages: {}",
                        names.join(", ")
                    );
                    return ExitStatus::Usage;
                }
            },
        };
        return match page(chosen) {
            Ok((_, roff)) => write_stdout(&roff),
            Err(e) => {
                eprintln!("error: cannot render the page: {e}");
                ExitStatus::Error
            }
        };
    };
    let pages: std::io::Result<Vec<(String, Vec<u8>)>> = std::iter::once(cmd.clone())
        .chain(cmd.get_subcommands().cloned())
        .map(page)
        .collect();
    let pages = match pages {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot render the pages: {e}");
            return ExitStatus::Error;
        }
    };
    let names: Vec<&str> = pages.iter().map(|(name, _)| name.as_str()).collect();
    let out = match OutDir::open(dir, Access::Alone, &names) {
        Ok(out) => out,
        Err(e) => return e.report(),
    };
    for (name, roff) in &pages {
        if let Err(e) = out.write(name, |w| w.write_all(roff)) {
            eprintln!("error: cannot write `{}`: {e}", dir.join(name).display());
            return ExitStatus::Error;
        }
    }
    ExitStatus::Success
}

/// Writes `bytes` on standard output; a closed pipe is no error of duet's.
pub(super) fn write_stdout(bytes: &[u8]) -> ExitStatus {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("error: cannot write to standard output: {e}");
            ExitStatus::Error
        }
        _ => ExitStatus::Success,
    }
}
