//! `--set NAME=VALUE`: what the simulated plant really is, or what a
//! settings block says, given on the command line. The language reads each
//! argument as it reads the script's line of the name (`duet::lang::set`:
//! `sim { actual ... }`, or the block's `KEY VALUE`, with the same names,
//! units, bounds and findings); the findings point into a source named
//! `--set` that holds the arguments, one a line, and a bad `--set` is a
//! command-line error (exit 2).

use duet::lang::diag::Diagnostic;
use duet::lang::set::{self, Axis, CommandLine, Sets};
use duet::program::Program;
use duet::report::{self, Finding, SourceFile};

use super::{Context, ExitStatus, Format, output};

/// The name the `--set` arguments are reported under.
pub const SOURCE: &str = "--set";

/// What is wrong with the `--set` arguments, with the text it points into.
pub struct Rejected {
    /// The arguments, one a line.
    text: String,
    findings: Vec<Finding>,
}

impl Rejected {
    fn new(line: CommandLine, found: &[Diagnostic]) -> Rejected {
        Rejected {
            text: line.text,
            findings: report::finding::of_lang(found),
        }
    }

    /// Prints the findings as every report is printed.
    pub fn report(self, ctx: &Context, format: Format) -> ExitStatus {
        let file = SourceFile::new(SOURCE, self.text);
        let _ = output::emit(ctx, format, &file, &self.findings);
        ExitStatus::Usage
    }
}

/// `duet run`'s `--set` arguments, in order.
pub fn read(args: &[String], program: &Program) -> Result<Sets, Rejected> {
    let line = CommandLine::new(args);
    set::read_sets(&line, program).map_err(|found| Rejected::new(line, &found))
}

/// `duet compare`'s `--set NAME=V1,V2,...` axes, in order.
pub fn read_axes(args: &[String], program: &Program) -> Result<Vec<Axis>, Rejected> {
    let line = CommandLine::new(args);
    set::read_axes(&line, program).map_err(|found| Rejected::new(line, &found))
}

/// Prints, as warnings against the `--set` arguments, the values of the
/// real plant they give that lie outside the script's uncertainty set
/// (with the script's `actual` lines, which `duet check` warns of).
pub fn warn_outside(
    ctx: &Context,
    args: &[String],
    program: &Program,
    robot: &duet::robot::Robot,
    sets: &Sets,
) {
    let line = CommandLine::new(args);
    let found = set::outside(&line, program, robot, &sets.plant);
    if found.is_empty() {
        return;
    }
    let file = SourceFile::new(SOURCE, line.text);
    let _ = output::emit(ctx, Format::Human, &file, &report::finding::of_lang(&found));
}
