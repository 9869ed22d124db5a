//! `duet check`: parse and check a script, report every diagnostic.

use std::path::PathBuf;

use super::{Context, ExitStatus, Format, output, script};

#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The script to check; `-` reads standard input.
    pub file: PathBuf,
    /// How to print the diagnostics: for people (standard error) or as JSON
    /// (standard output).
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Read robot files only from inside this folder (default: the
    /// script's folder).
    #[arg(long, value_name = "DIR")]
    pub root: Option<PathBuf>,
}

pub fn run(ctx: &Context, args: &CheckArgs) -> ExitStatus {
    let script = match script::load_in(ctx, &args.file, args.format, args.root.as_deref()) {
        Ok(s) => s,
        Err(status) => return status,
    };
    let (file, checked) = (&script.file, &script.checked);
    let uncertainty = checked
        .program
        .as_ref()
        .map(|p| duet::report::uncertainty::uncertainty(file, p));
    let status = output::emit_with(
        ctx,
        args.format,
        file,
        &script.findings(),
        &script.robot_json,
        uncertainty,
    );
    if status == ExitStatus::Success
        && args.format == Format::Human
        && let Some(p) = &checked.program
    {
        let steps: usize = p.tasks.iter().map(|t| t.ops.len()).sum();
        eprintln!(
            "checked `{}`: {} task{}, {} operation{}",
            file.name,
            p.tasks.len(),
            if p.tasks.len() == 1 { "" } else { "s" },
            steps,
            if steps == 1 { "" } else { "s" }
        );
    }
    status
}
