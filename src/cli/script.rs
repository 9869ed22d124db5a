//! Reading and checking a script with the robot it names: the first step of
//! `check` and `plan`.

use std::path::Path;

use duet::lang::{Checked, robot_line, source};
use duet::report::{Finding, SourceFile};
use duet::robot::Robot;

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
    let (dir, root) = robot_line::folders(path, root);
    let checked = robot_line::check_in(&loaded.text, &dir, &root);
    if let (Some(e), Format::Human) = (&checked.robot_error, format) {
        eprintln!("{}", duet::report::render(e, ctx.style()));
    }
    Ok(Script {
        file: SourceFile::new(loaded.name, loaded.text),
        checked: checked.checked,
        robot: checked.robot,
        robot_json: checked
            .robot_error
            .as_ref()
            .map(output::robot_json)
            .unwrap_or_default(),
    })
}
