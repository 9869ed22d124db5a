//! The settings of the real plant, `sim { actual NAME VALUE }` in a script,
//! `--set NAME=VALUE` on the command line and the ranges of `uncertainty {
//! }`: which names exist, the dimension, bound, time and words of each (the
//! table [`PLANT`]), and the one reading of a name and of a value that all
//! of them use, so that a script's line and the command line are checked
//! alike and get the same findings. What the values do: `program::actual`.
//!
//! A name is `OWNER.PROPERTY`: an object's, a hole's, an arm's link
//! (`left.m2`), every link (`links.mass_scale`), the control
//! (`control.delay`); or of three parts, a joint's (`left.j2.friction`) and
//! a sensor's (`sensor.force.noise`).
//!
//! To add a setting: a variant of [`Setting`] (its owner is then asked for
//! by the compiler), one row of [`PLANT`], and what the plant does with it
//! (`run::scene`).

use super::ast::{AtTime, Expr, ExprKind, Ident};
use super::consteval::Eval;
use super::diag::{Bound, Diagnostic, Error, TimeProblem};
use super::suggest;
use super::units::Dim;
use crate::program::actual::{Owner, Setting};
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
    /// A joint's (1–3) of an arm.
    Joint(fn(LinkId) -> Setting),
    /// The one setting of its name (`links.mass_scale`, `control.delay`,
    /// `sensor.force.noise`): its owner is the setting's.
    Fixed(Setting),
}

impl Make {
    /// The row's setting of `owner`, if the row is one of that owner's.
    pub fn apply(self, owner: Owner) -> Option<Setting> {
        match (self, owner) {
            (Make::Object(f), Owner::Object(i)) => Some(f(i)),
            (Make::Hole(f), Owner::Fixture(i)) => Some(f(i)),
            (Make::Arm(f), Owner::Arm(side)) => Some(f(side)),
            (Make::Joint(f), Owner::Joint(joint)) => Some(f(joint)),
            (Make::Fixed(s), o) => (s.owner() == o).then_some(s),
            _ => None,
        }
    }
}

/// When a value of a setting holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeUse {
    /// For the whole run: `actual crate.mass 1.5 kg`.
    Whole,
    /// From the start, or from a time on: `actual left.j2.disturbance 2
    /// Nm at 3 s` (as believed before it).
    Step,
    /// The value is a time, written after `at`: `actual
    /// sensor.force.dropout at 3 s`.
    Time,
}

/// One setting of the real plant: the last part of its name, what it
/// belongs to, its dimension, bound and time, and how "X must be ..."
/// names it.
#[derive(Debug, Clone, Copy)]
pub struct PlantSpec {
    pub property: &'static str,
    pub make: Make,
    pub dim: Dim,
    pub bound: Bound,
    pub time: TimeUse,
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
        time: TimeUse::Whole,
        context,
    }
}

const fn timed(mut spec: PlantSpec, time: TimeUse) -> PlantSpec {
    spec.time = time;
    spec
}

const REAL_MASS: &str = "the plant's real mass";

/// The longest control delay, s: a thousand periods at 1 kHz (the delay
/// line holds that many commands).
pub const MAX_DELAY: f64 = 1.0;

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
        Make::Fixed(Setting::LinkMassScale),
        Dim::PLAIN,
        Bound::Positive,
        "the factor on the link masses",
    ),
    row(
        "friction",
        Make::Joint(|joint| Setting::JointFriction { joint }),
        Dim::TORQUE,
        Bound::NonNegative,
        "the joint's real Coulomb friction",
    ),
    row(
        "damping",
        Make::Joint(|joint| Setting::JointDamping { joint }),
        Dim::DAMPING,
        Bound::NonNegative,
        "the joint's real damping",
    ),
    timed(
        row(
            "disturbance",
            Make::Joint(|joint| Setting::JointDisturbance { joint }),
            Dim::TORQUE,
            Bound::Any,
            "the disturbance torque",
        ),
        TimeUse::Step,
    ),
    timed(
        row(
            "torque_limit",
            Make::Joint(|joint| Setting::TorqueLimitShare { joint }),
            Dim::PLAIN,
            Bound::Between(0.0, 1.0),
            "the share of the torque limit",
        ),
        TimeUse::Step,
    ),
    row(
        "delay",
        Make::Fixed(Setting::ControlDelay),
        Dim::TIME,
        Bound::Between(0.0, MAX_DELAY),
        "the control delay",
    ),
    row(
        "noise",
        Make::Fixed(Setting::JointNoise),
        Dim::ANGLE,
        Bound::NonNegative,
        "the encoders' noise",
    ),
    row(
        "resolution",
        Make::Fixed(Setting::JointResolution),
        Dim::ANGLE,
        Bound::NonNegative,
        "the encoders' resolution",
    ),
    row(
        "noise",
        Make::Fixed(Setting::ForceNoise),
        Dim::FORCE,
        Bound::NonNegative,
        "the force sensors' real noise",
    ),
    row(
        "rate",
        Make::Fixed(Setting::ForceRate),
        Dim::FREQUENCY,
        Bound::Positive,
        "the force sensors' real rate",
    ),
    timed(
        row(
            "dropout",
            Make::Fixed(Setting::ForceDropout),
            Dim::TIME,
            Bound::NonNegative,
            "the time the force sensors stop",
        ),
        TimeUse::Time,
    ),
];

/// The context of the time after `at`.
pub(crate) const STEP_TIME: &str = "the time of a step";

/// The row of `setting`.
pub fn spec(setting: Setting) -> Option<&'static PlantSpec> {
    PLANT
        .iter()
        .find(|r| r.make.apply(setting.owner()) == Some(setting))
}

/// The name of `setting` as a script and `--set` write it: `crate.mass`,
/// `left.j2.friction`.
pub fn name(setting: Setting, program: &Program) -> String {
    let property = spec(setting).map_or("?", |r| r.property);
    format!("{}.{property}", setting.owner().name(program))
}

/// The name of what a range of `uncertainty` is of: `crate.mass`,
/// `links.mass`.
pub fn range_name(parameter: crate::program::uncertainty::Parameter, program: &Program) -> String {
    match parameter {
        crate::program::uncertainty::Parameter::Setting(s) => name(s, program),
        crate::program::uncertainty::Parameter::EachLinkMass => "links.mass".to_string(),
    }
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

/// The parts of a setting's name: `crate.mass` or `left.j2.friction`;
/// `None` for anything else.
pub(crate) fn name_parts(name: &Expr) -> Option<Vec<&Ident>> {
    match &name.kind {
        ExprKind::Anchor { base, member } => Some(vec![base, member]),
        ExprKind::SettingPath(parts) => Some(parts.iter().collect()),
        _ => None,
    }
}

/// The first words of the parts of the plant that are not objects.
const PARTS: [&str; 5] = ["left", "right", "links", "sensor", "control"];
/// The properties of a joint, for "did you mean `left.j1.friction`?".
const JOINT_PROPERTIES: [&str; 4] = ["friction", "damping", "disturbance", "torque_limit"];

/// `ActualProperty` of `owner` (as written) at `at`.
fn no_property(
    owner: &str,
    property: &Ident,
    valid: Vec<&'static str>,
    suggestion: Option<String>,
) -> Diagnostic {
    let suggestion = suggestion
        .or_else(|| suggest::closest(&property.name, valid.iter().copied()).map(str::to_string));
    let error = Error::ActualProperty {
        owner: owner.to_string(),
        property: property.name.clone(),
        valid,
        suggestion,
    };
    Diagnostic::new(error, property.span)
}

/// The owner of a name of parts `parts`, and the part that names the
/// property; or the finding (at the part that names nothing) that says
/// why there is none.
fn owner_of<'a>(
    parts: &[&'a Ident],
    owners: &dyn Owners,
) -> Result<(Owner, &'a Ident), Diagnostic> {
    let (base, member) = match parts {
        [base, member] => (*base, *member),
        [base, middle, member] => {
            let owner = match (base.name.as_str(), middle.name.as_str()) {
                ("left" | "right", joint) => {
                    let side = if base.name == "left" {
                        ArmSide::Left
                    } else {
                        ArmSide::Right
                    };
                    let index = joint
                        .strip_prefix('j')
                        .and_then(|n| n.parse::<usize>().ok())
                        .and_then(LinkIndex::from_number);
                    match index {
                        Some(index) if joint.len() == 2 => Owner::Joint(LinkId::new(side, index)),
                        _ => {
                            return Err(no_property(
                                &base.name,
                                middle,
                                vec!["j1", "j2", "j3"],
                                None,
                            ));
                        }
                    }
                }
                ("sensor", "force") => Owner::ForceSensor,
                ("sensor", "joint") => Owner::JointSensor,
                ("sensor", _) => {
                    return Err(no_property("sensor", middle, vec!["force", "joint"], None));
                }
                (name, _) if owners.object(name).is_some() || owners.fixture(name).is_some() => {
                    // An object's property has one part: `crate.mass`.
                    let valid = owner_of(&[base, middle], owners)
                        .map_or_else(|_| Vec::new(), |(owner, _)| properties(owner));
                    let error = Error::ActualProperty {
                        owner: name.to_string(),
                        property: format!("{}.{}", middle.name, member.name),
                        valid,
                        suggestion: None,
                    };
                    return Err(Diagnostic::new(error, middle.span.to(member.span)));
                }
                _ => return Err(unknown_owner(base, owners)),
            };
            return Ok((owner, member));
        }
        _ => unreachable!("a name has two or three parts"),
    };
    let not_a_hole = |owner: &str| no_property(owner, member, Vec::new(), None);
    let owner = match base.name.as_str() {
        "left" => Owner::Arm(ArmSide::Left),
        "right" => Owner::Arm(ArmSide::Right),
        name => match (owners.object(name), owners.fixture(name)) {
            (Some(id), _) => Owner::Object(id),
            _ if name == "links" => Owner::Links,
            _ if name == "control" => Owner::Control,
            _ if name == "sensor" => {
                let valid = vec![
                    "force.noise",
                    "force.rate",
                    "force.dropout",
                    "joint.noise",
                    "joint.resolution",
                ];
                return Err(no_property("sensor", member, valid, None));
            }
            (_, Some((_, Some(false)))) => return Err(not_a_hole(name)),
            (_, Some((id, _))) => Owner::Fixture(id),
            (None, None) => return Err(unknown_owner(base, owners)),
        },
    };
    Ok((owner, member))
}

fn unknown_owner(base: &Ident, owners: &dyn Owners) -> Diagnostic {
    let mut names = owners.object_names();
    names.extend(PARTS);
    let error = Error::ActualOwner {
        name: base.name.clone(),
        suggestion: suggest::closest(&base.name, names.iter().copied()).map(str::to_string),
    };
    Diagnostic::new(error, base.span)
}

/// The last parts of the names of `owner`'s settings.
fn properties(owner: Owner) -> Vec<&'static str> {
    PLANT
        .iter()
        .filter(|r| r.make.apply(owner).is_some())
        .map(|r| r.property)
        .collect()
}

/// Reads a setting's name (`OWNER.PROPERTY`, `left.j2.friction`): the
/// setting and its row, or the finding (at the part that names nothing)
/// that says why it names none.
pub(crate) fn read_name(
    parts: &[&Ident],
    owners: &dyn Owners,
) -> Result<(Setting, &'static PlantSpec), Diagnostic> {
    let (owner, member) = owner_of(parts, owners)?;
    let rows = || PLANT.iter().filter(|r| r.make.apply(owner).is_some());
    match rows().find(|r| r.property == member.name) {
        Some(r) => match r.make.apply(owner) {
            Some(setting) => Ok((setting, r)),
            None => unreachable!("the row was chosen for this owner"),
        },
        None => {
            let valid = properties(owner);
            let written = parts[..parts.len() - 1]
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>()
                .join(".");
            // What the property most likely belongs to, when it is another
            // owner's: a joint's friction, every link's scale.
            let elsewhere = match owner {
                Owner::Arm(_) if JOINT_PROPERTIES.contains(&member.name.as_str()) => {
                    Some(format!("j1.{}", member.name))
                }
                Owner::Links if member.name == "mass" => Some("mass_scale".to_string()),
                _ => None,
            };
            Err(no_property(&written, member, valid, elsewhere))
        }
    }
}

/// A value of the real plant as written: the number (`then` of an
/// `actual` line), the `at T` after it, and the span to report a missing
/// number at.
pub(crate) struct Written<'a> {
    pub value: Option<&'a Expr>,
    pub at: Option<&'a AtTime>,
    pub whole: Span,
}

/// The value of a setting of row `spec` named `name`, and its time, in SI
/// units; or `None` when something is reported: a dimension or a bound
/// broken, a time where the setting takes none, a number where it takes a
/// time alone. `missing` is reported when the row needs a number and none
/// is written.
pub(crate) fn read_value(
    eval: &mut Eval<'_>,
    spec: &PlantSpec,
    name: &str,
    written: &Written<'_>,
    missing: Error,
) -> Option<(f64, Option<f64>)> {
    let problem = |problem: TimeProblem| Error::ActualTime {
        name: name.to_string(),
        problem,
    };
    match (spec.time, written.value, written.at) {
        (TimeUse::Whole, _, Some(at)) => {
            let span = at.keyword.to(at.time.span);
            eval.diagnostics
                .push(Diagnostic::new(problem(TimeProblem::NotTaken), span));
            None
        }
        (TimeUse::Time, Some(v), _) => {
            eval.diagnostics
                .push(Diagnostic::new(problem(TimeProblem::TimeAlone), v.span));
            None
        }
        (TimeUse::Time, None, Some(at)) => {
            let t = eval.bounded(&at.time, spec.dim, spec.bound, spec.context)?;
            Some((t, None))
        }
        (_, None, _) => {
            eval.diagnostics
                .push(Diagnostic::new(missing, written.whole));
            None
        }
        (_, Some(v), at) => {
            let value = eval.bounded(v, spec.dim, spec.bound, spec.context);
            let at = match at {
                Some(at) => {
                    Some(eval.bounded(&at.time, Dim::TIME, Bound::NonNegative, STEP_TIME)?)
                }
                None => None,
            };
            Some((value?, at))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::set::{CommandLine, read_sets};
    use crate::lang::{Context, check};
    use crate::program::actual::{Actual, Difference, Given, Origin, RealPlant};
    use crate::robot::Robot;

    fn program() -> Program {
        let text = include_str!("../../tasks/pin_in_hole.task");
        check(text, Context::default())
            .program
            .expect("checks clean")
    }

    fn owner_of_row(row: &PlantSpec, program: &Program) -> Owner {
        let hole = program
            .fixtures
            .iter()
            .position(|f| matches!(f.shape, FixtureShape::Hole { .. }))
            .expect("a hole");
        match row.make {
            Make::Object(_) => Owner::Object(0),
            Make::Hole(_) => Owner::Fixture(hole),
            Make::Arm(_) => Owner::Arm(ArmSide::Right),
            Make::Joint(_) => Owner::Joint(LinkId::new(ArmSide::Right, LinkIndex::LAST)),
            Make::Fixed(s) => s.owner(),
        }
    }

    #[test]
    fn every_row_names_its_setting_and_is_found_by_that_name() {
        let program = program();
        for row in PLANT {
            let owner = owner_of_row(row, &program);
            let setting = row.make.apply(owner).expect("the row's own owner");
            assert!(std::ptr::eq(spec(setting).expect("a row"), row));
            let name = name(setting, &program);
            assert_eq!(name, format!("{}.{}", owner.name(&program), row.property));
            // A plain 1 is a value of a plain setting only; a time-only
            // setting takes its time after `at`.
            let text = match row.time {
                TimeUse::Time => format!("{name}=at 1"),
                _ => format!("{name}=1"),
            };
            let line = CommandLine::new(&[text]);
            let read = read_sets(&line, &program);
            let value = match row.dim {
                Dim::PLAIN => Ok(1.0),
                _ => Err(1),
            };
            match (read, value) {
                (Ok(g), Ok(v)) => assert_eq!(
                    g.plant[0].actual,
                    Actual {
                        setting,
                        value: v,
                        at: None
                    }
                ),
                (Err(d), Err(n)) => {
                    assert_eq!(d.len(), n, "{d:?}");
                    assert_eq!(d[0].error.code(), "duet::unit::mismatch");
                }
                (read, _) => panic!("{name}=1 read as {read:?}"),
            }
        }
    }

    #[test]
    fn a_step_takes_its_time_after_at_and_a_setting_without_one_refuses_it() {
        let program = program();
        let read = |arg: &str| read_sets(&CommandLine::new(&[arg.to_string()]), &program);
        let at = |arg: &str| read(arg).expect(arg).plant[0].actual;
        let step = at("left.j2.disturbance=-2Nm at 3s");
        assert_eq!((step.value, step.at), (-2.0, Some(3.0)));
        assert_eq!(at("left.j2.disturbance=2N*m@250ms").at, Some(0.25));
        assert_eq!(at("right.j1.torque_limit=0.5").at, None);
        let dropout = at("sensor.force.dropout=@3s");
        assert_eq!(
            dropout,
            Actual {
                setting: Setting::ForceDropout,
                value: 3.0,
                at: None
            }
        );
        let code = |arg: &str| {
            let found = read(arg).expect_err(arg);
            (found[0].error.code(), found[0].span)
        };
        assert_eq!(code("peg.mass=1kg at 2s").0, "duet::actual::time");
        assert_eq!(code("peg.mass=1kg at 2s").1, Span::new(13, 18));
        assert_eq!(code("sensor.force.dropout=3s").0, "duet::actual::time");
        assert_eq!(
            code("left.j2.disturbance=1Nm at 2N").0,
            "duet::unit::mismatch"
        );
        assert_eq!(
            code("left.j2.disturbance=1Nm at -1s").0,
            "duet::value::range"
        );
        assert_eq!(code("left.j2.friction=-1Nm").0, "duet::value::range");
        assert_eq!(code("left.j4.friction=1Nm").0, "duet::actual::property");
        assert_eq!(code("left.friction=1Nm").1, Span::new(5, 13));
        assert_eq!(code("sensor.forc.noise=1N").0, "duet::actual::property");
        assert_eq!(code("control.delay=2s").0, "duet::value::range");
    }

    #[test]
    fn only_values_that_change_the_plant_are_differences() {
        let program = program();
        let robot = Robot::dual_planar();
        let line = |args: &[&str]| {
            let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
            let given = read_sets(&CommandLine::new(&args), &program).expect("reads");
            RealPlant::resolve(&given.plant).differences(&program, &robot)
        };
        // The peg is 0.3 kg; the left arm's second link 3 kg.
        assert_eq!(
            line(&["peg.mass=300g", "links.mass_scale=1", "left.m2=3kg"]),
            vec![]
        );
        // A joint's friction of 0 and a full torque limit from 2 s on are
        // what the script believes.
        assert_eq!(
            line(&["left.j1.friction=0Nm", "right.j3.torque_limit=1 at 2s"]),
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
                at: None,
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
