//! `--set NAME.PROPERTY=VALUE`: what the simulated plant really is, given on
//! the command line. The language reads each argument as it reads a
//! script's `sim { actual ... }` line (`duet::lang::actual`: the same names,
//! units, bounds and findings); the findings point into a source named
//! `--set` that holds the arguments, one a line, and a bad `--set` is a
//! command-line error (exit 2).

use duet::lang::actual::{self, Axis, CommandLine};
use duet::lang::diag::Diagnostic;
use duet::program::Program;
use duet::program::actual::Given;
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
pub fn read(args: &[String], program: &Program) -> Result<Vec<Given>, Rejected> {
    let line = CommandLine::new(args);
    actual::read_sets(&line, program).map_err(|found| Rejected::new(line, &found))
}

/// `duet compare`'s `--set NAME.PROPERTY=V1,V2,...` axes, in order.
pub fn read_axes(args: &[String], program: &Program) -> Result<Vec<Axis>, Rejected> {
    let line = CommandLine::new(args);
    actual::read_axes(&line, program).map_err(|found| Rejected::new(line, &found))
}
