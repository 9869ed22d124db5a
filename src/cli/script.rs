//! Reading and checking a script with the robot it names: the first step of
//! `check` and `plan`.

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use duet::lang::diag::{At, Error};
use duet::lang::{Checked, Context as LangContext, check, source};
use duet::report::{Finding, SourceFile};
use duet::robot::{Robot, RobotFileError};

use super::{Context, ExitStatus, Format, output};

/// A script that was read and checked.
pub struct Script {
    pub file: SourceFile,
    pub checked: Checked,
    /// The robot of the script's `robot` line, or the built-in one.
    pub robot: Robot,
    /// What is wrong with the robot file, for JSON output (people get it on
    /// standard error at once).
    pub robot_json: Vec<duet::report::JsonDiagnostic>,
}

impl Script {
    /// The language's findings, for the report.
    pub fn findings(&self) -> Vec<Finding> {
        duet::report::finding::of_lang(&self.checked.diagnostics)
    }

    /// The checked program to plan or run, or — when the script has none —
    /// the status of having reported `findings` as `duet check` would.
    pub fn program_or_report(
        &self,
        ctx: &Context,
        format: Format,
        findings: &[Finding],
    ) -> Result<&duet::program::Program, ExitStatus> {
        self.checked.program.as_ref().ok_or_else(|| {
            output::emit_with(ctx, format, &self.file, findings, &self.robot_json, None)
        })
    }
}

/// Reads `path` and checks it, reading robot files only from the script's
/// folder ([`load_in`]).
pub fn load(ctx: &Context, path: &Path, format: Format) -> Result<Script, ExitStatus> {
    load_in(ctx, path, format, None)
}

/// Reads `path` and checks it. A script that cannot be read is reported here
/// and gives `Err`; a robot file that cannot be loaded is reported here and
/// becomes an error of the script at its `robot` line. Robot files are read
/// only from inside `root` (the script's folder when `None`): a script is
/// often someone else's, and reading it must not disclose other files.
pub fn load_in(
    ctx: &Context,
    path: &Path,
    format: Format,
    root: Option<&Path>,
) -> Result<Script, ExitStatus> {
    let loaded = match source::load(path) {
        Ok(l) => l,
        Err(e) => return Err(output::emit_load_error(ctx, format, &e)),
    };
    // `robot "file"` is relative to the script's folder.
    let dir = if path.as_os_str() == "-" {
        Path::new(".")
    } else {
        path.parent().unwrap_or(Path::new("."))
    };
    // The script's own folder is `.` when it is named bare.
    let root = match root {
        Some(r) => r,
        None if dir.as_os_str().is_empty() => Path::new("."),
        None => dir,
    };
    let mut robot = Robot::dual_planar();
    let mut robot_error = None;
    let checked = check::check_with(&loaded.text, |line, span| {
        match line {
        None => Ok(LangContext::of(&robot)),
        Some(p) if !inside(root, &dir.join(p)) => Err(Error::RobotFile {
            path: p.to_string(),
            reason: format!(
                "it is outside `{}`, the folder robot files are read from (the script's folder, or `--root DIR`); nothing of it was read",
                root.display()
            ),
        }
        .at(span)),
        Some(p) => match duet::model::load_robot(&dir.join(p)).map_err(quiet) {
            Ok(r) => {
                robot = r;
                Ok(LangContext::of(&robot))
            }
            Err(e) => {
                let reason = match &e {
                    RobotFileError::Io { source, .. } => match source.kind() {
                        std::io::ErrorKind::NotFound => "no such file".to_string(),
                        _ => source.to_string(),
                    },
                    RobotFileError::Syntax { line, .. } => {
                        format!("it is not valid on line {line}")
                    }
                    RobotFileError::Invalid { problems, .. } => format!(
                        "{} invalid value{}",
                        problems.len(),
                        if problems.len() == 1 { "" } else { "s" }
                    ),
                };
                robot_error = Some(e);
                Err(Error::RobotFile {
                    path: p.to_string(),
                    reason,
                }
                .at(span))
            }
        },
    }
    });
    if let (Some(e), Format::Human) = (&robot_error, format) {
        eprintln!("{}", duet::report::render(e, ctx.style()));
    }
    Ok(Script {
        file: SourceFile::new(loaded.name, loaded.text),
        checked,
        robot,
        robot_json: robot_error
            .as_ref()
            .map(output::robot_json)
            .unwrap_or_default(),
    })
}

/// Whether `file` lies inside the folder `root`: by their real paths where
/// they exist (so a link cannot lead out), else by the path as written with
/// `.` and `..` worked out.
fn inside(root: &Path, file: &Path) -> bool {
    let real_root = root.canonicalize().unwrap_or_else(|_| lexical(root));
    let real_file = file.canonicalize().unwrap_or_else(|_| lexical(file));
    real_file.starts_with(&real_root)
}

/// `path` made absolute with `.` and `..` worked out, without asking the
/// file system.
fn lexical(path: &Path) -> PathBuf {
    let base = if path.is_absolute() {
        PathBuf::new()
    } else {
        std::env::current_dir().unwrap_or_default()
    };
    let mut out = base;
    for c in path.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// A file that is not a robot file is reported without showing what follows
/// the first thing wrong in it: its text is cut at the end of that spot.
fn quiet(e: RobotFileError) -> RobotFileError {
    match e {
        RobotFileError::Syntax {
            name,
            line,
            column,
            message,
            src,
            span,
        } => {
            let end = span.map_or(0, |s| s.offset() + s.len());
            let text = src.inner();
            let mut cut = end.min(text.len());
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            let shown = miette::NamedSource::new(src.name(), text[..cut].to_string());
            RobotFileError::Syntax {
                name,
                line,
                column,
                message,
                src: Arc::new(shown),
                span: span.map(|s| {
                    let offset = s.offset().min(cut);
                    miette::SourceSpan::from((offset, cut - offset))
                }),
            }
        }
        other => other,
    }
}
