//! The whole of Level I on one script: parse, resolve the declarations,
//! check and lower the tasks; every diagnostic of every pass, sorted by position.

use super::defaults::Context;
use super::diag::{self, Diagnostic};
use super::lower;
use super::real;
use super::resolve;
use super::steps;
use super::syntax;
use crate::program::Program;
use crate::program::uncertainty::Uncertainty;
use crate::span::Span;

/// The outcome of checking a script.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The decoded program, when the script has no errors (warnings allowed).
    pub program: Option<Program>,
    /// Errors and warnings, sorted by position.
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Checks `source` against the robot described by `ctx`, ignoring any
/// `robot` line.
pub fn check(source: &str, ctx: Context) -> Checked {
    check_with(source, |_, _| Ok(ctx))
}

/// Checks `source`; `robot` gives the robot's [`Context`] for the script's
/// `robot "path"` line (`None` when there is none), or the diagnostic that
/// says why that robot could not be loaded.
pub fn check_with(
    source: &str,
    robot: impl FnOnce(Option<&str>, Span) -> Result<Context, Diagnostic>,
) -> Checked {
    let parsed = syntax::parse(source);
    if parsed.fatal {
        return Checked {
            program: None,
            diagnostics: parsed.diagnostics,
        };
    }
    let mut diagnostics = parsed.diagnostics;
    let world = resolve::resolve(&parsed.script, &mut diagnostics);
    let (path, span) = match &world.robot {
        Some((p, s)) => (Some(p.as_str()), *s),
        None => (None, Span::default()),
    };
    let ctx = robot(path, span).unwrap_or_else(|d| {
        diagnostics.push(d);
        Context::default()
    });
    let tasks = lower::lower(&world, ctx, &mut diagnostics);
    let ok = !diagnostics.iter().any(Diagnostic::is_error);
    let mut program = ok.then(|| Program {
        robot: world.robot.clone(),
        objects: world.objects.iter().flatten().cloned().collect(),
        fixtures: world.fixtures.iter().flatten().cloned().collect(),
        settings: world.settings.typed(),
        actual: world.actual.clone(),
        uncertainty: world
            .uncertainty
            .clone()
            .unwrap_or_else(Uncertainty::default_set),
        controller: world.controller,
        tasks,
    });
    // The real plant against the set is judged on the checked program.
    if let Some(p) = &program {
        diagnostics.extend(real::outside(p, &ctx));
        // The step is judged against the plant the program describes.
        let step = steps::check(p, &ctx.robot(), world.settings.span("", "step"));
        if !step.is_empty() {
            diagnostics.extend(step);
            program = None;
        }
    }
    diag::sort(&mut diagnostics);
    diagnostics.dedup();
    Checked {
        program,
        diagnostics,
    }
}

/// The body of the `parse_check` fuzz target (fuzz/), also replayed over its
/// corpus by the tests: any bytes are read as a script and checked; panics
/// if a reported span falls outside the input.
#[doc(hidden)]
pub fn fuzz_one(data: &[u8]) {
    let (text, diagnostics) = match super::source::from_bytes("fuzz.task".into(), data.to_vec()) {
        Ok(loaded) => {
            let checked = check(&loaded.text, Context::default());
            (loaded.text, checked.diagnostics)
        }
        Err(e) => (e.text, vec![e.diagnostic]),
    };
    if let Err(e) = diag::validate_spans(&text, &diagnostics) {
        panic!("{e}");
    }
}
