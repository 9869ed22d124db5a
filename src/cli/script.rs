//! Reading and checking a script with the robot it names: the first step of
//! `check` and `plan`.

use std::path::Path;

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
}

/// Reads `path` and checks it. A script that cannot be read is reported here
/// and gives `Err`; a robot file that cannot be loaded is reported here and
/// becomes an error of the script at its `robot` line.
pub fn load(ctx: &Context, path: &Path, format: Format) -> Result<Script, ExitStatus> {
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
    let mut robot = Robot::dual_planar();
    let mut robot_error = None;
    let checked = check::check_with(&loaded.text, |line, span| match line {
        None => Ok(LangContext::of(&robot)),
        Some(p) => match duet::model::load_robot(&dir.join(p)) {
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
