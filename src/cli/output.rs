//! Printing diagnostics, the same way for every subcommand: miette reports
//! and a summary line on standard error, or JSON on standard output.

use std::io::Write;

use duet::lang::limits::MAX_DIAGNOSTICS;
use duet::lang::source::LoadError;
use duet::report::schema::Versioned;
use duet::report::{self, Counts, Finding, JsonDiagnostic, Report, SourceFile};
use duet::robot::RobotFileError;

use super::{Context, ExitStatus, Format};

/// Prints the findings of `file`; fails when any is an error.
pub fn emit(
    ctx: &Context,
    format: Format,
    file: &SourceFile,
    diagnostics: &[Finding],
) -> ExitStatus {
    emit_with(ctx, format, file, diagnostics, &[], None)
}

/// Like [`emit`]; in JSON, `extra` (the robot file's own findings) comes
/// first, and `uncertainty` (`duet check`'s) last.
pub fn emit_with(
    ctx: &Context,
    format: Format,
    file: &SourceFile,
    diagnostics: &[Finding],
    extra: &[JsonDiagnostic],
    uncertainty: Option<report::uncertainty::UncertaintyJson>,
) -> ExitStatus {
    let counts = Counts::of(diagnostics);
    match format {
        Format::Json => {
            let mut json = report::to_json(file, diagnostics);
            json.prepend(extra);
            json.uncertainty = uncertainty;
            let mut out = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut out, &Versioned(&json));
            let _ = writeln!(out);
        }
        Format::Human => {
            let mut err = std::io::stderr().lock();
            for d in diagnostics.iter().take(MAX_DIAGNOSTICS) {
                let report = report::render(&Report::new(file, d), ctx.style());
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
    ExitStatus::of(diagnostics)
}

/// Prints a failure of duet itself, at no place in any file.
pub fn emit_internal(ctx: &Context, format: Format, message: impl Into<String>) -> ExitStatus {
    let file = SourceFile::new("duet", "");
    emit(ctx, format, &file, &[Finding::internal(message)])
}

/// The findings of a robot file that could not be loaded, as JSON
/// diagnostics located in that file (a file that cannot be read at no
/// place in it: line and column `null`).
pub fn robot_json(e: &RobotFileError) -> Vec<JsonDiagnostic> {
    let one = |file: &str, message: String, at: Option<(usize, usize)>| JsonDiagnostic {
        file: file.to_string(),
        code: match e {
            RobotFileError::Io { .. } => "duet::robot::io",
            RobotFileError::Syntax { .. } => "duet::robot::syntax",
            RobotFileError::Invalid { .. } => "duet::robot::invalid",
        },
        severity: duet::lang::diag::Severity::Error,
        label: message.clone(),
        message,
        help: miette::Diagnostic::help(e).map(|h| h.to_string()),
        line: at.map(|(line, _)| line),
        column: at.map(|(_, column)| column),
        end_line: at.map(|(line, _)| line),
        end_column: at.map(|(_, column)| column),
        related: Vec::new(),
    };
    match e {
        RobotFileError::Io { path, source } => {
            vec![one(path, format!("cannot read: {source}"), None)]
        }
        RobotFileError::Syntax {
            name,
            line,
            column,
            message,
            ..
        } => vec![one(name, message.clone(), Some((*line, *column)))],
        RobotFileError::Invalid { name, problems, .. } => problems
            .iter()
            .map(|p| one(name, p.message.clone(), Some((p.line, p.column))))
            .collect(),
    }
}

/// Prints why a script could not be read.
pub fn emit_load_error(ctx: &Context, format: Format, e: &LoadError) -> ExitStatus {
    let file = SourceFile::new(e.name.clone(), e.text.clone());
    emit(ctx, format, &file, &[Finding::from(&e.diagnostic)])
}
