//! The settings of the real plant, `sim { actual NAME.PROPERTY VALUE }` in a
//! script and `--set NAME.PROPERTY=VALUE` on the command line: which names
//! exist, the dimension, bound and words of each (the table [`PLANT`]),
//! and the one reading of a name and of a value that both use, so that a
//! script's line and the command line are checked alike and get the same
//! findings. What the values do: `program::actual`.
//!
//! To add a setting: a variant of [`Setting`] (its owner is then asked for
//! by the compiler), one row of [`PLANT`], and what the plant does with it
//! (`run::scene`).

use std::ops::Range;

use super::ast::{Expr, ExprKind, Ident};
use super::consteval::{Eval, Names};
use super::diag::{self, Bound, Diagnostic, Error, Role};
use super::suggest;
use super::syntax;
use super::units::Dim;
use crate::program::actual::{Actual, Given, Origin, Owner, Setting};
use crate::program::{FixtureId, FixtureShape, ObjectId, Program};
use crate::robot::{ArmSide, LinkId, LinkIndex};
use crate::span::Span;

/// How a row makes its setting from the setting's owner; also the kind of
/// owner the row belongs to.
#[derive(Debug, Clone, Copy)]
pub enum Make {
    Object(fn(ObjectId) -> Setting),
    Hole(fn(FixtureId) -> Setting),
    Arm(fn(ArmSide) -> Setting),
    Links(Setting),
}

impl Make {
    /// The row's setting of `owner`, if the row is one of that owner's.
    pub fn apply(self, owner: Owner) -> Option<Setting> {
        match (self, owner) {
            (Make::Object(f), Owner::Object(i)) => Some(f(i)),
            (Make::Hole(f), Owner::Fixture(i)) => Some(f(i)),
            (Make::Arm(f), Owner::Arm(side)) => Some(f(side)),
            (Make::Links(s), Owner::Links) => Some(s),
            _ => None,
        }
    }
}

/// One setting of the real plant: the second part of its name, what it
/// belongs to, its dimension and bound, and how "X must be ..." names it.
#[derive(Debug, Clone, Copy)]
pub struct PlantSpec {
    pub property: &'static str,
    pub make: Make,
    pub dim: Dim,
    pub bound: Bound,
    pub context: &'static str,
}

const fn row(
    property: &'static str,
    make: Make,
    dim: Dim,
    bound: Bound,
    context: &'static str,
) -> PlantSpec {
    PlantSpec {
        property,
        make,
        dim,
        bound,
        context,
    }
}

const REAL_MASS: &str = "the plant's real mass";

/// Every setting of the real plant; docs/run.md lists the same rows.
pub static PLANT: &[PlantSpec] = &[
    row(
        "mass",
        Make::Object(|object| Setting::ObjectMass { object }),
        Dim::MASS,
        Bound::Positive,
        REAL_MASS,
    ),
    row(
        "friction",
        Make::Object(|object| Setting::ObjectFriction { object }),
        Dim::PLAIN,
        Bound::NonNegative,
        "the plant's real friction coefficient",
    ),
    row(
        "width",
        Make::Object(|object| Setting::ObjectWidth { object }),
        Dim::LENGTH,
        Bound::Positive,
        "the object's real width",
    ),
    row(
        "width",
        Make::Hole(|fixture| Setting::HoleWidth { fixture }),
        Dim::LENGTH,
        Bound::Positive,
        "the hole's real width",
    ),
    row(
        "m1",
        Make::Arm(|side| Setting::LinkMass {
            link: LinkId::new(side, LinkIndex::FIRST),
        }),
        Dim::MASS,
        Bound::Positive,
        REAL_MASS,
    ),
    row(
        "m2",
        Make::Arm(|side| Setting::LinkMass {
            link: LinkId::new(side, LinkIndex::SECOND),
        }),
        Dim::MASS,
        Bound::Positive,
        REAL_MASS,
    ),
    row(
        "m3",
        Make::Arm(|side| Setting::LinkMass {
            link: LinkId::new(side, LinkIndex::LAST),
        }),
        Dim::MASS,
        Bound::Positive,
        REAL_MASS,
    ),
    row(
        "mass_scale",
        Make::Links(Setting::LinkMassScale),
        Dim::PLAIN,
        Bound::Positive,
        "the factor on the link masses",
    ),
];

/// The row of `setting`.
pub fn spec(setting: Setting) -> Option<&'static PlantSpec> {
    PLANT
        .iter()
        .find(|r| r.make.apply(setting.owner()) == Some(setting))
}

/// The name of `setting` as a script and `--set` write it: `crate.mass`.
pub fn name(setting: Setting, program: &Program) -> String {
    let property = spec(setting).map_or("?", |r| r.property);
    format!("{}.{property}", setting.owner().name(program))
}

/// What the reader of a setting's name knows of the script's names.
pub(crate) trait Owners {
    fn object(&self, name: &str) -> Option<ObjectId>;
    /// A fixture, and whether it is a hole (`None`: not known yet).
    fn fixture(&self, name: &str) -> Option<(FixtureId, Option<bool>)>;
    /// The objects a misspelt owner may have meant.
    fn object_names(&self) -> Vec<&str>;
}

impl Owners for Program {
    fn object(&self, name: &str) -> Option<ObjectId> {
        self.objects.iter().position(|o| o.name == name)
    }

    fn fixture(&self, name: &str) -> Option<(FixtureId, Option<bool>)> {
        let i = self.fixtures.iter().position(|f| f.name == name)?;
        let hole = matches!(self.fixtures[i].shape, FixtureShape::Hole { .. });
        Some((i, Some(hole)))
    }

    fn object_names(&self) -> Vec<&str> {
        self.objects.iter().map(|o| o.name.as_str()).collect()
    }
}

/// Reads `OWNER.PROPERTY`: the setting and its row, or the finding (at the
/// owner or the property) that says why it names none.
pub(crate) fn read_name(
    base: &Ident,
    member: &Ident,
    owners: &dyn Owners,
) -> Result<(Setting, &'static PlantSpec), Diagnostic> {
    let not_a_hole = |owner: &str| {
        let error = Error::ActualProperty {
            owner: owner.to_string(),
            property: member.name.clone(),
            valid: Vec::new(),
            suggestion: None,
        };
        Diagnostic::new(error, member.span)
    };
    let owner = match base.name.as_str() {
        "left" => Owner::Arm(ArmSide::Left),
        "right" => Owner::Arm(ArmSide::Right),
        name => match (owners.object(name), owners.fixture(name)) {
            (Some(id), _) => Owner::Object(id),
            _ if name == "links" => Owner::Links,
            (_, Some((_, Some(false)))) => return Err(not_a_hole(name)),
            (_, Some((id, _))) => Owner::Fixture(id),
            (None, None) => {
                let mut names = owners.object_names();
                names.extend(["left", "right", "links"]);
                let error = Error::ActualOwner {
                    name: name.to_string(),
                    suggestion: suggest::closest(name, names.iter().copied()).map(str::to_string),
                };
                return Err(Diagnostic::new(error, base.span));
            }
        },
    };
    let rows = || PLANT.iter().filter(|r| r.make.apply(owner).is_some());
    match rows().find(|r| r.property == member.name) {
        Some(r) => match r.make.apply(owner) {
            Some(setting) => Ok((setting, r)),
            None => unreachable!("the row was chosen for this owner"),
        },
        None => {
            let valid: Vec<&'static str> = rows().map(|r| r.property).collect();
            let error = Error::ActualProperty {
                owner: base.name.clone(),
                property: member.name.clone(),
                suggestion: suggest::closest(&member.name, valid.iter().copied())
                    .map(str::to_string),
                valid,
            };
            Err(Diagnostic::new(error, member.span))
        }
    }
}

/// The value of a setting of row `spec`, in SI units, or `None` when it is
/// reported (wrong dimension, out of the row's bound, not a number).
pub(crate) fn read_value(eval: &mut Eval<'_>, spec: &PlantSpec, value: &Expr) -> Option<f64> {
    eval.bounded(value, spec.dim, spec.bound, spec.context)
}

/// The `--set` arguments of a command as one text, each on its own line:
/// what the findings about them point into (reported as a source named
/// `--set`), so that a label stands under the bad part of the argument.
#[derive(Debug, Clone, Default)]
pub struct CommandLine {
    pub text: String,
    lines: Vec<Range<usize>>,
}

impl CommandLine {
    pub fn new(args: &[String]) -> CommandLine {
        let mut out = CommandLine::default();
        for a in args {
            let start = out.text.len();
            // A line break inside an argument would make two lines of it;
            // a blank keeps every offset.
            out.text.extend(
                a.chars()
                    .map(|c| if matches!(c, '\n' | '\r') { ' ' } else { c }),
            );
            out.lines.push(start..out.text.len());
            out.text.push('\n');
        }
        out
    }

    /// The argument of index `i`, as given (line breaks aside).
    pub fn argument(&self, i: usize) -> &str {
        self.lines.get(i).map_or("", |r| &self.text[r.clone()])
    }
}

/// One argument read up to its `=`: the setting, its row, where its name
/// stands, and the range of the text after `=`.
struct Head {
    setting: Setting,
    spec: &'static PlantSpec,
    name: Span,
    values: Range<usize>,
}

fn head(text: &str, line: Range<usize>, program: &Program, list: bool) -> Result<Head, Diagnostic> {
    let form = |span: Span| Diagnostic::new(Error::SetForm { list }, span);
    let whole = Span::new(line.start, line.end);
    let Some(eq) = text[line.clone()].find('=') else {
        return Err(form(whole));
    };
    let eq = line.start + eq;
    let (base, member, name) = match syntax::name_in(text, line.start..eq)? {
        Some(Expr {
            kind: ExprKind::Anchor { base, member },
            span,
        }) => (base, member, span),
        Some(e) => return Err(form(e.span)),
        None => return Err(form(Span::new(line.start, eq + 1))),
    };
    let (setting, spec) = read_name(&base, &member, program)?;
    Ok(Head {
        setting,
        spec,
        name,
        values: eq + 1..line.end,
    })
}

/// The value in `text[range]` of a setting of row `spec`.
fn value(
    text: &str,
    range: Range<usize>,
    spec: &PlantSpec,
    list: bool,
) -> Result<f64, Vec<Diagnostic>> {
    if text[range.clone()].trim().is_empty() {
        let at = Span::new(range.start.saturating_sub(1), range.end);
        return Err(vec![Diagnostic::new(Error::SetForm { list }, at)]);
    }
    let expr = syntax::value_in(text, range).map_err(|d| vec![d])?;
    let names = Names::default();
    let mut diagnostics = Vec::new();
    let mut eval = Eval {
        names: &names,
        rects: &[],
        fixtures: &[],
        diagnostics: &mut diagnostics,
    };
    match read_value(&mut eval, spec, &expr) {
        Some(v) => Ok(v),
        None if diagnostics.is_empty() => {
            Err(vec![Diagnostic::new(Error::SetForm { list }, expr.span)])
        }
        None => Err(diagnostics),
    }
}

/// `duet run --set NAME.PROPERTY=VALUE`, each argument read as a script's
/// `actual` line is, in the order given; or every finding about them,
/// sorted.
pub fn read_sets(line: &CommandLine, program: &Program) -> Result<Vec<Given>, Vec<Diagnostic>> {
    let mut out = Vec::new();
    let mut found = Vec::new();
    for (i, range) in line.lines.iter().enumerate() {
        let read = head(&line.text, range.clone(), program, false)
            .map_err(|d| vec![d])
            .and_then(|h| {
                let v = value(&line.text, h.values.clone(), h.spec, false)?;
                Ok((h.setting, v))
            });
        match read {
            Ok((setting, value)) => out.push(Given {
                actual: Actual { setting, value },
                origin: Origin::CommandLine(i),
            }),
            Err(d) => found.extend(d),
        }
    }
    finish(out, found)
}

/// One axis of `duet compare --set NAME.PROPERTY=V1,V2,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub setting: Setting,
    /// Its name, as [`name`] writes it.
    pub name: String,
    /// Each value as written, and in SI units.
    pub values: Vec<(String, f64)>,
}

impl Axis {
    /// The `i`-th value, given by the `index`-th `--set`.
    pub fn given(&self, i: usize, index: usize) -> Option<Given> {
        let (_, value) = self.values.get(i)?;
        Some(Given {
            actual: Actual {
                setting: self.setting,
                value: *value,
            },
            origin: Origin::CommandLine(index),
        })
    }
}

/// The axes of `duet compare --set NAME.PROPERTY=V1,V2,...`, each value
/// read as a script's `actual` value is; one setting may be given only
/// once. Or every finding about them, sorted.
pub fn read_axes(line: &CommandLine, program: &Program) -> Result<Vec<Axis>, Vec<Diagnostic>> {
    let mut axes: Vec<(Axis, Span)> = Vec::new();
    let mut found = Vec::new();
    for range in &line.lines {
        let h = match head(&line.text, range.clone(), program, true) {
            Ok(h) => h,
            Err(d) => {
                found.push(d);
                continue;
            }
        };
        let name = name(h.setting, program);
        if let Some((_, first)) = axes.iter().find(|(a, _)| a.setting == h.setting) {
            let error = Error::SetTwice { name };
            found.push(Diagnostic::new(error, h.name).with_related(*first, Role::FirstGiven));
            continue;
        }
        let mut values = Vec::new();
        let mut start = h.values.start;
        for piece in line.text[h.values.clone()].split(',') {
            let range = start..start + piece.len();
            start = range.end + 1;
            match value(&line.text, range, h.spec, true) {
                Ok(v) => values.push((piece.trim().to_string(), v)),
                Err(d) => found.extend(d),
            }
        }
        let axis = Axis {
            setting: h.setting,
            name,
            values,
        };
        axes.push((axis, h.name));
    }
    finish(axes.into_iter().map(|(a, _)| a).collect(), found)
}

fn finish<T>(read: T, mut found: Vec<Diagnostic>) -> Result<T, Vec<Diagnostic>> {
    if found.is_empty() {
        Ok(read)
    } else {
        diag::sort(&mut found);
        Err(found)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{Context, check};
    use crate::program::actual::{Difference, RealPlant};
    use crate::robot::Robot;

    fn program() -> Program {
        let text = include_str!("../../tasks/pin_in_hole.task");
        check(text, Context::default())
            .program
            .expect("checks clean")
    }

    #[test]
    fn every_row_names_its_setting_and_is_found_by_that_name() {
        let program = program();
        let hole = program
            .fixtures
            .iter()
            .position(|f| matches!(f.shape, FixtureShape::Hole { .. }))
            .expect("a hole");
        for row in PLANT {
            let owner = match row.make {
                Make::Object(_) => Owner::Object(0),
                Make::Hole(_) => Owner::Fixture(hole),
                Make::Arm(_) => Owner::Arm(ArmSide::Right),
                Make::Links(_) => Owner::Links,
            };
            let setting = row.make.apply(owner).expect("the row's own owner");
            assert!(std::ptr::eq(spec(setting).expect("a row"), row));
            let name = name(setting, &program);
            assert_eq!(name, format!("{}.{}", owner.name(&program), row.property));
            let line = CommandLine::new(&[format!("{name}=1")]);
            let read = read_sets(&line, &program);
            let value = match row.dim {
                Dim::PLAIN => Ok(1.0),
                _ => Err(1),
            };
            match (read, value) {
                (Ok(g), Ok(v)) => assert_eq!(g[0].actual, Actual { setting, value: v }),
                (Err(d), Err(n)) => {
                    assert_eq!(d.len(), n, "{d:?}");
                    assert_eq!(d[0].error.code(), "duet::unit::mismatch");
                }
                (read, _) => panic!("{name}=1 read as {read:?}"),
            }
        }
    }

    #[test]
    fn only_values_that_change_the_plant_are_differences() {
        let program = program();
        let robot = Robot::dual_planar();
        let line = |args: &[&str]| {
            let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
            let given = read_sets(&CommandLine::new(&args), &program).expect("reads");
            RealPlant::resolve(&given).differences(&program, &robot)
        };
        // The peg is 0.3 kg; the left arm's second link 3 kg.
        assert_eq!(
            line(&["peg.mass=300g", "links.mass_scale=1", "left.m2=3kg"]),
            vec![]
        );
        // With a scale, a link's own 3 kg keeps it from the scale.
        let found = line(&["left.m2=3kg", "links.mass_scale=2"]);
        assert_eq!(found.len(), 2, "{found:?}");
        assert_eq!(found[0].believed, Some(3.0));
        let found = line(&["peg.mass=0.5kg"]);
        let heavier = Given {
            actual: Actual {
                setting: Setting::ObjectMass { object: 0 },
                value: 0.5,
            },
            origin: Origin::CommandLine(0),
        };
        assert_eq!(
            found,
            vec![Difference {
                given: heavier,
                believed: Some(0.3)
            }]
        );
    }
}
