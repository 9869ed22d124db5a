//! Findings of every level, located in the script: the language's own
//! diagnostics, the plan's issues at the step of their operation, and
//! failures of duet itself.

use crate::lang::diag::{Diagnostic, Related, Severity};
use crate::plan::{Plan, PlanError, PlanIssue};
use crate::program::Program;
use crate::span::Span;

/// What a finding is about, by the level that found it. Each level keeps
/// its own span-free error data; this gathers them.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// Level I: the script itself.
    Lang(Box<crate::lang::diag::Error>),
    /// Level II: what the plan cannot do.
    Plan(PlanError),
    /// Levels III–IV: what happened while the plan ran.
    Run(crate::run::Event),
    /// duet itself went wrong: not the user's mistake.
    Internal(Internal),
}

/// A failure of duet itself, kept apart from the user's errors: it exits
/// with status 2 and asks to be reported.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Internal {
    pub message: String,
}

/// An event that fails the run is an error, one that does not a warning.
pub fn event_severity(kind: &crate::run::EventKind) -> Severity {
    if kind.is_failure() {
        Severity::Error
    } else {
        Severity::Warning
    }
}

impl Error {
    pub fn severity(&self) -> Severity {
        match self {
            Error::Lang(e) => e.severity(),
            Error::Plan(e) if e.is_warning() => Severity::Warning,
            Error::Plan(_) | Error::Internal(_) => Severity::Error,
            Error::Run(e) => event_severity(&e.kind),
        }
    }

    /// The stable code of the finding, e.g. `duet::unit::mismatch`.
    pub fn code(&self) -> &'static str {
        match self {
            Error::Lang(e) => e.code(),
            Error::Plan(e) => e.code(),
            Error::Run(e) => super::run_wording::code(&e.kind),
            Error::Internal(_) => "duet::internal",
        }
    }

    pub fn is_internal(&self) -> bool {
        matches!(self, Error::Internal(_))
    }
}

/// One finding, located in the script.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub error: Error,
    pub span: Span,
    /// Secondary places that explain the finding ("first defined here").
    pub related: Vec<Related>,
}

impl Finding {
    pub fn new(error: Error, span: Span) -> Finding {
        Finding {
            error,
            span,
            related: Vec::new(),
        }
    }

    /// A failure of duet itself, at no place in the script.
    pub fn internal(message: impl Into<String>) -> Finding {
        Finding::new(
            Error::Internal(Internal {
                message: message.into(),
            }),
            Span::default(),
        )
    }

    pub fn severity(&self) -> Severity {
        self.error.severity()
    }

    pub fn is_error(&self) -> bool {
        self.severity() == Severity::Error
    }

    pub fn is_internal(&self) -> bool {
        self.error.is_internal()
    }
}

impl From<&Diagnostic> for Finding {
    fn from(d: &Diagnostic) -> Finding {
        Finding {
            error: Error::Lang(d.error.clone()),
            span: d.span,
            related: d.related.clone(),
        }
    }
}

/// The language's diagnostics as findings, in their order.
pub fn of_lang(diagnostics: &[Diagnostic]) -> Vec<Finding> {
    diagnostics.iter().map(Finding::from).collect()
}

/// Plans `program` for `robot` and adds the plan's findings to those of the
/// script, sorted: the one road from a checked program to a plan that
/// `duet plan`, `duet run` and `duet compare` all take.
pub fn planned(
    program: &Program,
    robot: &crate::robot::Robot,
    findings: &mut Vec<Finding>,
) -> crate::plan::Planned {
    let planned = crate::plan::plan(program, robot);
    findings.extend(of_plan(program, &planned.issues));
    sort(findings);
    planned
}

/// The plan's issues as findings, each at the step of the operation it is
/// about. An issue that names no operation of `program` is a failure of
/// duet itself.
pub fn of_plan(program: &Program, issues: &[PlanIssue]) -> Vec<Finding> {
    let spans: Vec<Span> = program
        .tasks
        .iter()
        .flat_map(|t| t.ops.iter().map(|o| o.span))
        .collect();
    issues
        .iter()
        .map(|i| match spans.get(i.op) {
            Some(span) => Finding::new(Error::Plan(i.error.clone()), *span),
            None => Finding::internal(format!(
                "the plan reports {} about operation {}, but the program has {}",
                i.error.code(),
                i.op,
                spans.len()
            )),
        })
        .collect()
}

/// The run's events as findings, each at the step whose phase was running.
pub fn of_run(plan: &Plan, events: &[crate::run::Event]) -> Vec<Finding> {
    events
        .iter()
        .map(|e| match plan.phases.get(e.phase) {
            Some(p) => Finding::new(Error::Run(e.clone()), p.span),
            None => Finding::internal(format!(
                "the run reports {} in phase {}, but the plan has {}",
                e.kind.name(),
                e.phase,
                plan.phases.len()
            )),
        })
        .collect()
}

/// Sorts findings by position (then errors before warnings), as they are
/// reported.
pub fn sort(findings: &mut [Finding]) {
    findings.sort_by(|a, b| {
        (a.span.start, a.span.end, a.severity()).cmp(&(b.span.start, b.span.end, b.severity()))
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{Context, check};
    use crate::plan::PlanError;

    fn program() -> Program {
        let script = include_str!("../../tasks/pick_and_place.task");
        match check(script, Context::default()).program {
            Some(p) => p,
            None => panic!("the script should check clean"),
        }
    }

    #[test]
    fn a_plan_issue_is_located_at_its_operation_or_is_internal() {
        let program = program();
        let issue = |op| PlanIssue {
            op,
            error: PlanError::FacesNotOpposed { off: 0.1 },
        };
        let found = of_plan(&program, &[issue(0), issue(10_000)]);
        assert_eq!(found[0].span, program.tasks[0].ops[0].span);
        assert!(found[0].is_error() && !found[0].is_internal());
        assert!(found[1].is_internal());
        assert_eq!(found[1].error.code(), "duet::internal");
    }
}
