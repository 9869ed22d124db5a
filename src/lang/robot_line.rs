//! The robot a script names on its `robot "file"` line, read relative to the
//! script's folder and only from inside a root folder, and the script
//! checked against it: what `duet check` and the language server both do
//! with a script that is a file.

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use super::check::{Checked, check_with};
use super::defaults::Context;
use super::diag::{At, Diagnostic, Error};
use crate::robot::{Robot, RobotFileError};
use crate::span::Span;

/// A script checked with the robot of its `robot` line.
pub struct WithRobot {
    pub checked: Checked,
    /// The robot of the script's `robot` line, or the built-in one.
    pub robot: Robot,
    /// Why the robot file could not be loaded, when it could not (it is an
    /// error of the script at its `robot` line too).
    pub robot_error: Option<RobotFileError>,
}

/// The folder `robot "file"` is read relative to, for a script at `path`
/// (`-` is standard input, read in `.`), and the folder robot files must
/// lie inside: `root`, or else the script's own folder.
pub fn folders(path: &Path, root: Option<&Path>) -> (PathBuf, PathBuf) {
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
    (dir.to_path_buf(), root.to_path_buf())
}

/// Checks `text`, reading the robot file of its `robot` line relative to
/// `dir` and only from inside `root`: a script is often someone else's,
/// and reading it must not disclose other files. A robot file that cannot
/// be loaded becomes an error of the script at its `robot` line.
pub fn check_in(text: &str, dir: &Path, root: &Path) -> WithRobot {
    let mut robot = Robot::dual_planar();
    let mut robot_error = None;
    let checked = check_with(text, |line, span| match line {
        None => Ok(Context::of(&robot)),
        Some(p) => match load(dir, root, p, span) {
            Ok(r) => {
                robot = r;
                Ok(Context::of(&robot))
            }
            Err(failed) => {
                let (diagnostic, e) = *failed;
                robot_error = e;
                Err(diagnostic)
            }
        },
    });
    WithRobot {
        checked,
        robot,
        robot_error,
    }
}

/// The robot file `p` of a `robot` line at `span`, or the script's error
/// (with the file's own findings, when it was read).
fn load(
    dir: &Path,
    root: &Path,
    p: &str,
    span: Span,
) -> Result<Robot, Box<(Diagnostic, Option<RobotFileError>)>> {
    let file = dir.join(p);
    if !inside(root, &file) {
        let error = Error::RobotFile {
            path: p.to_string(),
            reason: format!(
                "it is outside `{}`, the folder robot files are read from (the script's folder, or `--root DIR`); nothing of it was read",
                root.display()
            ),
        };
        return Err(Box::new((error.at(span), None)));
    }
    crate::model::load_robot(&file).map_err(quiet).map_err(|e| {
        let reason = match &e {
            RobotFileError::Io { source, .. } => match source.kind() {
                std::io::ErrorKind::NotFound => "no such file".to_string(),
                _ => source.to_string(),
            },
            RobotFileError::Syntax { line, .. } => format!("it is not valid on line {line}"),
            RobotFileError::Invalid { problems, .. } => format!(
                "{} invalid value{}",
                problems.len(),
                if problems.len() == 1 { "" } else { "s" }
            ),
        };
        let error = Error::RobotFile {
            path: p.to_string(),
            reason,
        };
        // A file that cannot be read (missing, a folder) has nothing to
        // show of its own: the script's error says why, once.
        let own = (!matches!(e, RobotFileError::Io { .. })).then_some(e);
        Box::new((error.at(span), own))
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
