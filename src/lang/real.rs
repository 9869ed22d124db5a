//! The real plant in a script: the `actual` lines of `sim { }` and the
//! `uncertainty { }` block, read with the names, dimensions, bounds and
//! times of `lang::actual`, and the warning for a real plant that lies
//! outside the declared set.

use super::actual::{self, PlantSpec, STEP_TIME, TimeUse, Written, name_parts};
use super::ast::{BinOp, Expr, ExprKind, Setting, UncertaintyBlock};
use super::consteval::Eval;
use super::defaults::Context;
use super::diag::{Bound, Diagnostic, Error, Role, TimeProblem};
use super::resolve::{World, eval};
use super::units::Dim;
use crate::program::Program;
use crate::program::actual::{Actual, Given, Origin, RealPlant, Setting as Plant};
use crate::program::uncertainty::{Declared, Parameter, Range, Uncertainty};
use crate::span::Span;

/// `actual NAME VALUE [at T]` (or `actual NAME at T`) of a `sim` block: how
/// the simulated plant differs from the script (`program::actual`), read
/// as `--set` is (`lang::actual`).
pub(crate) fn actual_setting(
    world: &mut World<'_>,
    s: &Setting,
    diagnostics: &mut Vec<Diagnostic>,
) {
    // `actual left.m2 -1 kg` reads as a subtraction: take it as the name and
    // a negative value, so that the value's own check reports it.
    let negated;
    let (name, value) = match (&s.value.kind, &s.then) {
        (ExprKind::Binary(BinOp::Sub, a, b), None) if name_parts(a).is_some() => {
            negated = Expr {
                kind: ExprKind::Neg(b.clone()),
                span: Span::new(a.span.end as usize, b.span.end as usize),
            };
            (a.as_ref(), Some(&negated))
        }
        (_, then) => (&s.value, then.as_ref()),
    };
    let Some(parts) = name_parts(name) else {
        diagnostics.push(Diagnostic::new(Error::ActualForm, s.span));
        return;
    };
    let (setting, spec) = match actual::read_name(&parts, &*world) {
        Ok(found) => found,
        Err(d) => {
            diagnostics.push(d);
            return;
        }
    };
    let written = Written {
        value,
        at: s.at.as_ref(),
        whole: s.span,
    };
    let label = written_name(name);
    let read = eval(world, diagnostics, |e| {
        actual::read_value(e, spec, &label, &written, Error::ActualForm)
    });
    let Some((value, at)) = read else { return };
    defer_hole(world, setting, name);
    world.actual.push(Given {
        actual: Actual { setting, value, at },
        origin: Origin::Script(s.span),
    });
}

/// A setting's name as written: `crate.mass`, `left.j2.friction`.
fn written_name(name: &Expr) -> String {
    name_parts(name).map_or_else(String::new, |parts| {
        let words: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
        words.join(".")
    })
}

/// A hole's width of a fixture not read yet: whether it is a hole is known
/// once every fixture is read.
fn defer_hole(world: &mut World<'_>, setting: Plant, name: &Expr) {
    if let Plant::HoleWidth { fixture } = setting
        && world.fixtures.get(fixture).is_some_and(Option::is_none)
        && let ExprKind::Anchor { base, member } = &name.kind
    {
        world.hole_widths.push((base.name.clone(), member.span));
    }
}

/// `links.mass`: every link's own factor, which only a range gives.
const EACH_LINK_MASS: (Dim, Bound, &str) = (
    Dim::PLAIN,
    Bound::Positive,
    "the factor on each link's mass",
);

/// `uncertainty { NAME LO to HI ... }`: every range checked as an `actual`
/// value is (dimension and bound, on both ends), its ends in order, each
/// setting once.
pub(crate) fn uncertainty_block(
    world: &mut World<'_>,
    u: &UncertaintyBlock,
    diagnostics: &mut Vec<Diagnostic>,
) {
    if let Some(first) = world.uncertainty_span {
        let error = Error::DuplicateBlock {
            block: "uncertainty".into(),
        };
        diagnostics.push(Diagnostic::new(error, u.keyword).with_related(first, Role::FirstGiven));
        return;
    }
    world.uncertainty_span = Some(u.keyword);
    let mut ranges: Vec<Range> = Vec::new();
    // Every range named, read or not: a second one is reported either way.
    let mut seen: Vec<(Parameter, Span)> = Vec::new();
    for r in &u.ranges {
        let Some(parts) = name_parts(&r.name) else {
            diagnostics.push(Diagnostic::new(Error::RangeForm, r.name.span));
            continue;
        };
        let label = written_name(&r.name);
        let each = label == "links.mass" && actual::Owners::object(&*world, "links").is_none();
        let (parameter, (dim, bound, context), time) = if each {
            (Parameter::EachLinkMass, EACH_LINK_MASS, TimeUse::Whole)
        } else {
            match actual::read_name(&parts, &*world) {
                Ok((setting, spec)) => (Parameter::Setting(setting), of(spec), spec.time),
                Err(d) => {
                    diagnostics.push(d);
                    continue;
                }
            }
        };
        if let Some((_, first)) = seen.iter().find(|(p, _)| *p == parameter) {
            let error = Error::RangeTwice { name: label };
            let d = Diagnostic::new(error, r.name.span).with_related(*first, Role::FirstGiven);
            diagnostics.push(d);
            continue;
        }
        seen.push((parameter, r.name.span));
        let problem = |problem, span| {
            let error = Error::ActualTime {
                name: label.clone(),
                problem,
            };
            Diagnostic::new(error, span)
        };
        let misplaced = match (time, r.at, &r.then_at) {
            (TimeUse::Whole, Some(at), _) => Some(problem(TimeProblem::NotTaken, at)),
            (TimeUse::Whole, None, Some(t)) => {
                Some(problem(TimeProblem::NotTaken, t.keyword.to(t.time.span)))
            }
            (TimeUse::Step, Some(at), _) => Some(problem(TimeProblem::BeforeRange, at)),
            (TimeUse::Time, None, _) => Some(problem(TimeProblem::TimeAlone, r.lo.span)),
            (TimeUse::Time, Some(_), Some(t)) => {
                Some(problem(TimeProblem::TimeAlone, t.keyword.to(t.time.span)))
            }
            _ => None,
        };
        if let Some(d) = misplaced {
            diagnostics.push(d);
            continue;
        }
        let read = eval(world, diagnostics, |e: &mut Eval<'_>| {
            let lo = e.bounded(&r.lo, dim, bound, context);
            let hi = e.bounded(&r.hi, dim, bound, context);
            let at = r
                .then_at
                .as_ref()
                .map(|t| e.bounded(&t.time, Dim::TIME, Bound::NonNegative, STEP_TIME));
            (lo, hi, at)
        });
        let (Some(lo), Some(hi), at) = read else {
            continue;
        };
        let at = match at {
            Some(Some(t)) => Some(t),
            Some(None) => continue,
            None => None,
        };
        if lo > hi {
            let error = Error::RangeOrder {
                name: label,
                lo,
                hi,
                dim,
            };
            diagnostics.push(Diagnostic::new(error, r.lo.span.to(r.hi.span)));
            continue;
        }
        if let Parameter::Setting(setting) = parameter {
            defer_hole(world, setting, &r.name);
        }
        ranges.push(Range {
            parameter,
            lo,
            hi,
            at,
            span: r.span,
        });
    }
    world.uncertainty = Some(Uncertainty {
        ranges,
        declared: Declared::Script(u.span),
    });
}

fn of(spec: &PlantSpec) -> (Dim, Bound, &'static str) {
    (spec.dim, spec.bound, spec.context)
}

/// The warnings for the script's `actual` values that lie outside the
/// program's uncertainty set, each on its line.
pub(crate) fn outside(program: &Program, ctx: &Context) -> Vec<Diagnostic> {
    let real = RealPlant::of_script(program);
    let robot = ctx.robot();
    let set = &program.uncertainty;
    set.outside(&real, program, &robot)
        .into_iter()
        .filter_map(|o| {
            let Origin::Script(span) = o.given.origin else {
                return None;
            };
            Some(Diagnostic::new(outside_error(&o, program), span))
        })
        .collect()
}

/// The warning's data for one value outside the set.
pub(crate) fn outside_error(o: &crate::program::uncertainty::Outside, program: &Program) -> Error {
    let dim = actual::spec(o.setting).map_or(Dim::PLAIN, |s| s.dim);
    let set = &program.uncertainty;
    // The range that bounds the setting: a link's mass is bounded by its
    // own range, else by the factors on every link.
    let range = match o.setting {
        Plant::LinkMass { .. } if set.range(Parameter::Setting(o.setting)).is_none() => {
            let scale = Parameter::Setting(Plant::LinkMassScale);
            match (set.range(Parameter::EachLinkMass), set.range(scale)) {
                (None, Some(_)) => "links.mass_scale".to_string(),
                _ => "links.mass".to_string(),
            }
        }
        s => actual::name(s, program),
    };
    Error::OutsideSet {
        name: actual::name(o.setting, program),
        range,
        value: o.value,
        dim,
        interval: o.interval.map(|i| (i.lo, i.hi)),
        unbelieved: o.setting.unbelieved(),
        declared: !set.is_default(),
    }
}
