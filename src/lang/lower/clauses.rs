//! The tail of a step (`in`, `rotate`, `path`, `with force`, `friction`):
//! which step takes which clause, and their values in SI.

use super::super::ast::{Clause, ClauseKind, ForceSpec, PathSpec, Step, StepKind, allowed_clauses};
use super::super::diag::{Bound, Diagnostic, Error, Role};
use super::super::suggest;
use super::super::units::Dim;
use super::Lowering;
use crate::program::PathKind;
use crate::span::Span;

/// The clauses of one step, evaluated.
#[derive(Debug, Default)]
pub(super) struct Tail {
    pub duration: Option<(f64, Span)>,
    pub rotate: Option<f64>,
    pub path: Option<PathKind>,
    pub force: Option<(Force, Span)>,
    pub friction: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
pub(super) enum Force {
    Constant(f64),
    Ramp { from: f64, to: f64, over: f64 },
}

impl Lowering<'_, '_> {
    pub(super) fn tail(&mut self, step: &Step) -> Tail {
        let allowed = allowed_clauses(step.kind.keyword());
        let mut tail = Tail::default();
        let mut seen: Vec<(&'static str, Span)> = Vec::new();
        for c in &step.clauses {
            let name = c.kind.name();
            if !allowed.contains(&name) {
                self.diagnostics.push(Diagnostic::new(
                    Error::ClauseNotAllowed {
                        clause: name,
                        step: step.kind.keyword(),
                    },
                    c.span,
                ));
                continue;
            }
            if let Some((_, first)) = seen.iter().find(|(n, _)| *n == name) {
                self.diagnostics.push(
                    Diagnostic::new(Error::DuplicateClause { clause: name }, c.keyword)
                        .with_related(*first, Role::FirstGiven),
                );
                continue;
            }
            seen.push((name, c.keyword));
            self.clause(c, &mut tail);
        }
        // A primitive's grip is one force: it has no single step to ramp over.
        let primitive = matches!(
            step.kind,
            StepKind::PickAndPlace { .. }
                | StepKind::PinInHole { .. }
                | StepKind::RotateTranslate { .. }
        );
        if let (true, Some((Force::Ramp { .. }, span))) = (primitive, tail.force) {
            self.diagnostics.push(Diagnostic::new(
                Error::ClauseNotAllowed {
                    clause: "with force ramp",
                    step: step.kind.keyword(),
                },
                span,
            ));
            tail.force = None;
        }
        tail
    }

    fn clause(&mut self, c: &Clause, tail: &mut Tail) {
        match &c.kind {
            ClauseKind::In(e) => {
                tail.duration = self
                    .eval(|v| v.bounded(e, Dim::TIME, Bound::Positive, "the time a step takes"))
                    .map(|d| (d, e.span));
            }
            ClauseKind::Rotate(e) => {
                tail.rotate = self.eval(|v| v.quantity(e, Dim::ANGLE, "a rotation"));
            }
            ClauseKind::Friction(e) => {
                tail.friction = self
                    .eval(|v| v.bounded(e, Dim::PLAIN, Bound::Fraction, "a friction coefficient"));
            }
            ClauseKind::Force(ForceSpec::Constant(e)) => {
                tail.force = self
                    .eval(|v| v.bounded(e, Dim::FORCE, Bound::Positive, "the grip force"))
                    .map(|f| (Force::Constant(f), e.span));
            }
            ClauseKind::Force(ForceSpec::Ramp { from, to, over }) => {
                let (a, b, t) = self.eval(|v| {
                    (
                        v.bounded(from, Dim::FORCE, Bound::Positive, "the grip force"),
                        v.bounded(to, Dim::FORCE, Bound::Positive, "the grip force"),
                        v.bounded(over, Dim::TIME, Bound::Positive, "a ramp duration"),
                    )
                });
                if let (Some(from), Some(to), Some(over)) = (a, b, t) {
                    tail.force = Some((Force::Ramp { from, to, over }, c.span));
                }
            }
            ClauseKind::Path(PathSpec::Quintic) => tail.path = Some(PathKind::Quintic),
            ClauseKind::Path(PathSpec::Exponential(args)) => {
                tail.path = self.exponential(args, c.span);
            }
        }
    }

    fn exponential(&mut self, args: &[super::super::ast::PathArg], span: Span) -> Option<PathKind> {
        const NAMES: [&str; 4] = ["alpha", "m", "beta", "n"];
        let mut values: [Option<f64>; 4] = [None; 4];
        let mut seen: Vec<(&str, Span)> = Vec::new();
        let mut ok = true;
        for a in args {
            let Some(i) = NAMES.iter().position(|n| *n == a.name.name) else {
                self.diagnostics.push(Diagnostic::new(
                    Error::UnknownPathArg {
                        name: a.name.name.clone(),
                        suggestion: suggest::closest(&a.name.name, NAMES).map(str::to_string),
                    },
                    a.name.span,
                ));
                ok = false;
                continue;
            };
            if let Some((_, first)) = seen.iter().find(|(n, _)| *n == NAMES[i]) {
                self.diagnostics.push(
                    Diagnostic::new(Error::DuplicateProp { prop: NAMES[i] }, a.name.span)
                        .with_related(*first, Role::FirstGiven),
                );
                continue;
            }
            seen.push((NAMES[i], a.name.span));
            let context = match i {
                0 => "the rate alpha",
                1 => "the exponent m",
                2 => "the rate beta",
                _ => "the exponent n",
            };
            // m and n between 1 and 10: below 1 the path starts at infinite
            // speed, and τ^m overflows far above 10.
            let bound = if i % 2 == 1 {
                Bound::Between(1.0, 10.0)
            } else {
                Bound::Positive
            };
            values[i] = self.eval(|v| v.bounded(&a.value, Dim::PLAIN, bound, context));
            ok &= values[i].is_some();
        }
        // A misspelt parameter is reported once, not also as missing.
        for prop in ["alpha", "m"] {
            if ok && !seen.iter().any(|(n, _)| *n == prop) {
                self.diagnostics.push(Diagnostic::new(
                    Error::MissingProp {
                        owner: "an exponential path".into(),
                        prop,
                    },
                    span,
                ));
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let (alpha, m) = (values[0]?, values[1]?);
        Some(PathKind::Exponential {
            alpha,
            m,
            beta: values[2].unwrap_or(alpha),
            n: values[3].unwrap_or(m),
        })
    }
}
