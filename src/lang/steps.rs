//! The simulation step against the plant it integrates: a step the
//! lightest object's contacts cannot take stably, and a step so small that
//! the run would take more plant steps than duet allows, are mistakes the
//! check reports before anything runs (docs/dynamics.md, "The step").

use super::diag::{Diagnostic, Error};
use crate::program::Program;
use crate::program::actual::{Origin, Setting};
use crate::program::settings::{LONGEST_PLAN, MAX_PLANT_STEPS, SimSettings};
use crate::robot::Robot;
use crate::span::Span;

/// What a finding of the step is about, for its place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Culprit {
    /// The step itself.
    Step,
    /// The real mass of an `actual` line, at its span.
    Actual(Span),
    /// An object's own mass, at the object.
    Object(Span),
}

/// The findings of `sim` (the program's, or as the command line changes it)
/// for `program` on `robot`, each with what it is about.
pub(crate) fn step_errors(
    program: &Program,
    sim: &SimSettings,
    robot: &Robot,
) -> Vec<(Error, Culprit)> {
    let mut out = Vec::new();
    let step = sim.step;
    if !(step.is_finite() && step > 0.0) {
        return out;
    }
    let stiffness = robot
        .contact
        .tip_stiffness
        .max(robot.contact.surface_stiffness);
    // The lightest object as the plant really has it, by its own mass or
    // the script's `actual` line.
    let lightest = program
        .objects
        .iter()
        .enumerate()
        .map(|(id, o)| {
            let real = program
                .actual
                .iter()
                .rev()
                .find(|g| g.actual.setting == Setting::ObjectMass { object: id });
            match real {
                Some(g) => match g.origin {
                    Origin::Script(span) => (o, g.actual.value, Culprit::Actual(span)),
                    Origin::CommandLine(_) | Origin::Sample(_) => (o, o.mass, Culprit::Step),
                },
                None => (o, o.mass, Culprit::Object(o.span)),
            }
        })
        .min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((object, mass, culprit)) = lightest {
        let largest = sim.stable_step(mass, stiffness);
        if step > largest {
            let error = Error::UnstableStep {
                step,
                object: object.name.clone(),
                mass,
                largest,
            };
            // A real mass is the line that breaks the bound only when the
            // script's own mass keeps it.
            let culprit = match culprit {
                Culprit::Actual(_) if step > sim.stable_step(object.mass, stiffness) => {
                    Culprit::Step
                }
                other => other,
            };
            out.push((error, culprit));
        }
    }
    if let Some(error) = count_error(program, sim) {
        out.push((error, Culprit::Step));
    }
    out
}

/// The error of a step so small that the run of `program` would take more
/// than [`MAX_PLANT_STEPS`], if it is such (it needs no robot). A plan
/// longer than [`LONGEST_PLAN`] is the planner's to reject.
pub(crate) fn count_error(program: &Program, sim: &SimSettings) -> Option<Error> {
    let step = sim.step;
    let duration: f64 = program
        .tasks
        .iter()
        .flat_map(|t| t.ops.iter())
        .map(|op| op.duration)
        .sum();
    let within = duration <= LONGEST_PLAN * (1.0 + 1e-12);
    (within && duration / step > MAX_PLANT_STEPS).then_some(Error::TooManySteps {
        step,
        duration,
        limit: MAX_PLANT_STEPS,
    })
}

/// The findings of the script's own `sim { step }`, each on its line: the
/// step's, or the `actual` line or object that makes it too large.
pub(crate) fn check(program: &Program, robot: &Robot, step_span: Option<Span>) -> Vec<Diagnostic> {
    step_errors(program, &program.settings.sim, robot)
        .into_iter()
        .map(|(error, culprit)| {
            let span = match culprit {
                Culprit::Actual(span) => span,
                Culprit::Object(span) => step_span.unwrap_or(span),
                Culprit::Step => step_span.unwrap_or_default(),
            };
            Diagnostic::new(error, span)
        })
        .collect()
}
