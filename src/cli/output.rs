//! Printing diagnostics, the same way for every subcommand: miette reports
//! and a summary line on standard error, or JSON on standard output.

use std::io::Write;

use duet::lang::diag::Diagnostic;
use duet::lang::limits::MAX_DIAGNOSTICS;
use duet::lang::render::{self, Counts, Report, SourceFile};
use duet::lang::source::LoadError;

use super::{Context, ExitStatus, Format};

/// Prints `diagnostics` of `file`; fails when any is an error.
pub fn emit(
    ctx: &Context,
    format: Format,
    file: &SourceFile,
    diagnostics: &[Diagnostic],
) -> ExitStatus {
    let counts = Counts::of(diagnostics);
    match format {
        Format::Json => {
            let json = render::to_json(file, diagnostics);
            let mut out = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut out, &json);
            let _ = writeln!(out);
        }
        Format::Human => {
            let mut err = std::io::stderr().lock();
            for d in diagnostics.iter().take(MAX_DIAGNOSTICS) {
                let report = duet::report::render(&Report::new(file, d), ctx.style());
                let _ = writeln!(err, "{report}");
            }
            if diagnostics.len() > MAX_DIAGNOSTICS {
                let _ = writeln!(
                    err,
                    "... and {} more not shown",
                    diagnostics.len() - MAX_DIAGNOSTICS
                );
            }
            if counts.errors > 0 {
                let _ = writeln!(err, "error: `{}` has {counts}", file.name);
            } else if counts.warnings > 0 {
                let _ = writeln!(err, "warning: `{}` has {counts}", file.name);
            }
        }
    }
    if counts.errors > 0 {
        ExitStatus::Failure
    } else {
        ExitStatus::Success
    }
}

/// Prints why a script could not be read.
pub fn emit_load_error(ctx: &Context, format: Format, e: &LoadError) -> ExitStatus {
    let file = SourceFile::new(e.name.clone(), e.text.clone());
    emit(ctx, format, &file, std::slice::from_ref(&e.diagnostic))
}
