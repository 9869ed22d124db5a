//! The words of every diagnostic: a message, a label for the span, and a help
//! line that says what to write instead. Kept apart from the error data in
//! `diag.rs` so that the data can be tested and serialized without prose.

mod plant;
mod scene;
mod syntax;

use super::diag::{Bound, Error, NameKind, Role, Shape};
use super::units::Dim;
use scene::{held_and_grip, placement};
use syntax::syntax;

pub struct Wording {
    pub message: String,
    pub label: String,
    pub help: Option<String>,
}

pub fn w(message: impl Into<String>, label: impl Into<String>, help: Option<String>) -> Wording {
    Wording {
        message: message.into(),
        label: label.into(),
        help,
    }
}

/// Formats an SI value in the unit a user of that dimension would read.
pub fn quantity(value: f64, dim: Dim) -> String {
    let v = value;
    match dim {
        d if d == Dim::LENGTH => {
            if v.abs() < 1.0 && v != 0.0 {
                format!("{} cm", round(v * 100.0, 2))
            } else {
                format!("{} m", round(v, 3))
            }
        }
        d if d == Dim::ANGLE => format!("{} deg", round(v.to_degrees(), 2)),
        d if d == Dim::TIME => {
            if v.abs() < 0.1 && v != 0.0 {
                format!("{} ms", round(v * 1000.0, 3))
            } else {
                format!("{} s", round(v, 3))
            }
        }
        d if d == Dim::FORCE => format!("{} N", round(v, 2)),
        d if d == Dim::MASS => format!("{} kg", round(v, 3)),
        d if d == Dim::FREQUENCY => format!("{} Hz", round(v, 3)),
        d if d == Dim::STIFFNESS => format!("{} N/m", round(v, 1)),
        d if d == Dim::SPEED => format!("{} m/s", round(v, 3)),
        d if d == Dim::ANGULAR_SPEED => format!("{} deg/s", round(v.to_degrees(), 2)),
        d if d == Dim::TORQUE => format!("{} Nm", round(v, 3)),
        d if d == Dim::DAMPING => format!("{} Nms", round(v, 4)),
        d if d == Dim::PLAIN => round(v, 4),
        d => format!("{} {d}", round(v, 4)),
    }
}

/// A number with at most `digits` decimals and no trailing zeros.
/// `v` with at most `digits` decimals, trailing zeros dropped.
pub fn round(v: f64, digits: usize) -> String {
    // Very large or very small magnitudes in scientific notation.
    if v.is_finite() && v != 0.0 && !(1e-4..1e7).contains(&v.abs()) {
        return format!("{v:.3e}");
    }
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

fn length(v: f64) -> String {
    quantity(v, Dim::LENGTH)
}

fn force(v: f64) -> String {
    quantity(v, Dim::FORCE)
}

fn name_kind(kind: NameKind) -> &'static str {
    match kind {
        NameKind::Value => "value",
        NameKind::Object => "object",
        NameKind::Fixture => "fixture",
        NameKind::Task => "task",
        NameKind::Controller => "controller",
        NameKind::Sensor => "sensor",
    }
}

fn article(kind: NameKind) -> &'static str {
    match kind {
        NameKind::Object => "an object",
        NameKind::Value => "a value",
        NameKind::Fixture => "a fixture",
        NameKind::Task => "a task",
        NameKind::Controller => "a controller",
        NameKind::Sensor => "a sensor",
    }
}

fn shape(s: Shape) -> String {
    match s {
        Shape::Quantity(d) => d.describe(),
        Shape::Point => "a point".into(),
        Shape::Object => "an object".into(),
        Shape::Fixture => "a fixture".into(),
        Shape::Word => "a word".into(),
    }
}

/// The example a help line gives for each dimension, with its value in SI.
const EXAMPLES: &[(Dim, &str, f64)] = &[
    (Dim::LENGTH, "`8 cm`", 0.08),
    (Dim::MASS, "`0.5 kg`", 0.5),
    (Dim::TIME, "`2 s`", 2.0),
    (Dim::ANGLE, "`30 deg`", std::f64::consts::FRAC_PI_6),
    (Dim::FORCE, "`12 N`", 12.0),
    (Dim::FREQUENCY, "`1 kHz`", 1000.0),
    (Dim::STIFFNESS, "`2000 N/m`", 2000.0),
    (Dim::SPEED, "`0.25 m/s`", 0.25),
    (Dim::TORQUE, "`0.5 Nm`", 0.5),
    (Dim::DAMPING, "`0.1 Nms`", 0.1),
    (Dim::PLAIN, "`0.5`", 0.5),
];

fn example(s: Shape) -> String {
    match s {
        Shape::Quantity(d) => EXAMPLES.iter().find(|e| e.0 == d).map_or_else(
            || format!("a value in {}", d.example_units()),
            |e| e.1.into(),
        ),
        Shape::Point => "`(0.3 m, -0.6 m)` or `crate.top`".into(),
        Shape::Object => "the name of an object".into(),
        Shape::Fixture => "the name of a fixture".into(),
        Shape::Word => "one of the words listed for this setting".into(),
    }
}

/// The example of [`example`], or the middle of `bound` where the example
/// is out of it (an exponent between 1 and 10 is not `0.5`).
fn example_within(s: Shape, bound: Option<Bound>) -> String {
    let Shape::Quantity(d) = s else {
        return example(s);
    };
    let outside = EXAMPLES
        .iter()
        .find(|e| e.0 == d)
        .zip(bound)
        .is_some_and(|(e, b)| !b.admits(e.2));
    match bound {
        Some(Bound::Between(lo, hi)) if outside => format!("`{}`", quantity((lo + hi) / 2.0, d)),
        _ => example(s),
    }
}

pub(super) fn list(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

fn ticks(items: &[&str]) -> String {
    let quoted: Vec<String> = items.iter().map(|s| format!("`{s}`")).collect();
    let refs: Vec<&str> = quoted.iter().map(String::as_str).collect();
    list(&refs)
}

fn did_you_mean(s: &Option<String>) -> Option<String> {
    s.as_ref().map(|s| format!("did you mean `{s}`?"))
}

pub fn role(role: Role) -> &'static str {
    match role {
        Role::FirstDefined => "first defined here",
        Role::FirstGiven => "first given here",
        Role::GraspedHere => "grasped here",
        Role::ReleasedHere => "released here",
        Role::DefinedHere => "defined here",
        Role::StepLastsHere => "the step's duration",
    }
}

/// The words of `error`: each section of [`Error`] has its own function.
pub fn describe(error: &Error) -> Wording {
    match error {
        Error::Read { .. } | Error::NotUtf8 | Error::TooLarge { .. } | Error::TooDeep { .. } => {
            input(error)
        }
        Error::Unexpected { .. }
        | Error::UnknownUnit { .. }
        | Error::KeywordAsName { .. }
        | Error::StepOutsideTask { .. }
        | Error::LetInTask
        | Error::UnknownKeyword { .. }
        | Error::NumberNotFinite
        | Error::NumberWord { .. }
        | Error::DegreeSign { .. }
        | Error::Invisible { .. }
        | Error::Unclosed => syntax(error),
        Error::UnknownName { .. }
        | Error::DuplicateName { .. }
        | Error::WrongKind { .. }
        | Error::DefinedLater { .. }
        | Error::UnknownMember { .. }
        | Error::UnknownBlock { .. }
        | Error::UnknownSetting { .. }
        | Error::UnknownChoice { .. }
        | Error::UnknownPathArg { .. }
        | Error::ActualOutsideSim { .. }
        | Error::ActualForm
        | Error::ActualOwner { .. }
        | Error::ActualProperty { .. }
        | Error::SetForm { .. }
        | Error::SetTwice { .. } => names(error),
        Error::SettingAsValue { .. }
        | Error::ActualTime { .. }
        | Error::RangeForm
        | Error::RangeTwice { .. }
        | Error::RangeOrder { .. }
        | Error::OutsideSet { .. } => plant::plant(error),
        Error::Mismatch { .. }
        | Error::Operands { .. }
        | Error::Negate { .. }
        | Error::OutOfRange { .. }
        | Error::ValueNotFinite { .. }
        | Error::DimensionTooLarge
        | Error::StackOnObject { .. }
        | Error::PlaceOnItself { .. }
        | Error::TiltedBase { .. }
        | Error::ObjectGone { .. }
        | Error::TooMany { .. }
        | Error::ExpressionTooLong { .. } => units_and_values(error),
        Error::MissingProp { .. }
        | Error::DuplicateProp { .. }
        | Error::ClauseNotAllowed { .. }
        | Error::DuplicateClause { .. }
        | Error::DuplicateBlock { .. }
        | Error::ControlRate { .. }
        | Error::UnstableStep { .. }
        | Error::TooManySteps { .. }
        | Error::BothArmsOnePoint
        | Error::NoTask
        | Error::EmptyTask { .. }
        | Error::RobotFile { .. } => structure(error),
        Error::NotHeld { .. }
        | Error::AlreadyHeld { .. }
        | Error::ArmsBusy { .. }
        | Error::NotAtFace { .. }
        | Error::NotApproached { .. }
        | Error::WeakGrip { .. } => held_and_grip(error),
        Error::Overlap { .. }
        | Error::Floating { .. }
        | Error::Unsupported { .. }
        | Error::OffFixture { .. }
        | Error::NotRestingAt { .. }
        | Error::BelowTop { .. }
        | Error::PlaceOnHole { .. }
        | Error::NotAHole { .. }
        | Error::HoleTooNarrow { .. }
        | Error::HoleTooShallow { .. }
        | Error::Misaligned { .. }
        | Error::Tilted { .. }
        | Error::TiltedPlace { .. }
        | Error::RampTooLong { .. } => placement(error),
    }
}

/// Reading the file.
fn input(error: &Error) -> Wording {
    match error {
        Error::Read { path, reason } => w(
            format!("cannot read `{path}`: {reason}"),
            "cannot be read",
            Some("give the path of a .task file, or `-` to read standard input".into()),
        ),
        Error::NotUtf8 => w(
            "the file is not UTF-8 text",
            "this byte is not valid UTF-8",
            Some("save the script as UTF-8 text".into()),
        ),
        Error::TooLarge { limit, .. } => w(
            format!("the script is larger than the limit of {limit} bytes (4 MiB)"),
            "the script starts here",
            Some("split the work into several scripts".into()),
        ),
        Error::TooDeep { limit } => w(
            format!("parentheses are nested more than {limit} deep"),
            "this one is too deep",
            Some("name a part of the expression with `let` and use the name".into()),
        ),
        _ => unlisted(error),
    }
}

/// Names, blocks and settings.
fn names(error: &Error) -> Wording {
    match error {
        Error::UnknownName {
            name,
            expected,
            suggestion,
        } => w(
            match expected {
                NameKind::Value => format!("unknown name `{name}`"),
                kind => format!("unknown {} `{name}`", name_kind(*kind)),
            },
            match expected {
                NameKind::Value => format!("nothing is called `{name}`"),
                kind => format!("no {} is called `{name}`", name_kind(*kind)),
            },
            did_you_mean(suggestion).or_else(|| {
                Some(format!(
                    "define it first, e.g. with `{}`",
                    match expected {
                        NameKind::Object => "object NAME { ... }",
                        NameKind::Fixture => "fixture NAME { ... }",
                        _ => "let NAME = ...",
                    }
                ))
            }),
        ),
        Error::DuplicateName { name, kind } => w(
            format!("`{name}` is defined twice"),
            format!("this {} has the same name", name_kind(*kind)),
            Some("give it another name".into()),
        ),
        Error::WrongKind {
            name,
            found,
            expected,
        } => w(
            format!(
                "`{name}` is {}, not {}",
                article(*found),
                article(*expected)
            ),
            format!("expected {}", article(*expected)),
            Some(format!("name {} here", article(*expected))),
        ),
        Error::DefinedLater { name } => w(
            format!("`{name}` is used before it is defined"),
            "used here",
            Some(format!("move the definition of `{name}` above this line")),
        ),
        Error::UnknownMember {
            base,
            member,
            valid,
            suggestion,
        } => w(
            format!("`{base}` has no point called `{member}`"),
            "unknown point",
            Some(match suggestion {
                Some(s) => format!("did you mean `{base}.{s}`? the points are {}", ticks(valid)),
                None => format!("the points are {}", ticks(valid)),
            }),
        ),
        Error::UnknownBlock {
            kind,
            name,
            valid,
            suggestion,
        } => w(
            format!("unknown {kind} `{name}`"),
            format!("not a {kind}"),
            Some(match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the {kind}s are {}", ticks(valid)),
            }),
        ),
        Error::UnknownSetting {
            block,
            key,
            valid,
            suggestion,
        } => w(
            format!("`{block}` has no setting `{key}`"),
            "unknown setting",
            Some(match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("its settings are {}", ticks(valid)),
            }),
        ),
        Error::ActualOutsideSim { block } => w(
            format!("`actual` belongs in `sim {{ }}`, not in `{block}`"),
            "not a setting of this block",
            Some("move the line into a `sim { }` block: `sim { actual crate.mass 1.5 kg }`".into()),
        ),
        Error::ActualForm => w(
            "`actual` names what the real plant has, then its value",
            "expected NAME.PROPERTY VALUE",
            Some("write e.g. `actual crate.mass 1.5 kg`, `actual left.m2 3.6 kg` or `actual crate.friction 0.3`".into()),
        ),
        Error::ActualOwner { name, suggestion } => w(
            format!(
                "`{name}` is not an object of the script, nor `left`, `right`, `links`, `sensor` or `control`"
            ),
            "unknown name",
            Some(match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => "name an object (`crate.mass`), a link or joint of an arm (`left.m2`, `left.j2.friction`), every link (`links.mass_scale`), a sensor (`sensor.force.noise`) or the control (`control.delay`)".into(),
            }),
        ),
        Error::ActualProperty {
            owner,
            property,
            valid,
            suggestion,
        } => w(
            format!("`{owner}` has no property `{property}` the plant can differ in"),
            "unknown property",
            Some(match suggestion {
                Some(s) => format!("did you mean `{owner}.{s}`?"),
                None if valid.is_empty() => "of a fixture, only a hole's `width` can differ".into(),
                None => format!("it has {}", ticks(valid)),
            }),
        ),
        Error::SetForm { list } => w(
            "`--set` names what the real plant has, then `=` and its value",
            "expected NAME.PROPERTY=VALUE",
            Some(if *list {
                "write e.g. `--set crate.mass=0.5kg,1.5kg` or `--set links.mass_scale=0.9,1.1`".into()
            } else {
                "write e.g. `--set crate.mass=1.5kg`, `--set left.m2=3.6kg` or `--set crate.friction=0.3`".into()
            }),
        ),
        Error::SetTwice { name } => w(
            format!("`{name}` is given twice"),
            "given again here",
            Some(format!("list all the values of `{name}` in one `--set`")),
        ),
        Error::UnknownChoice {
            setting,
            word,
            valid,
        } => w(
            format!("`{word}` is not a choice for `{setting}`"),
            "unknown choice",
            Some(format!("write {}", ticks(valid))),
        ),
        Error::UnknownPathArg { name, suggestion } => w(
            format!("an exponential path has no parameter `{name}`"),
            "unknown parameter",
            Some(match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => "its parameters are `alpha`, `m`, `beta` and `n`".into(),
            }),
        ),
        _ => unlisted(error),
    }
}

/// Units, dimensions and the values of numbers.
fn units_and_values(error: &Error) -> Wording {
    match error {
        Error::Mismatch {
            context,
            expected,
            found,
            written,
            unit,
            bound,
        } => {
            let help = match (expected, found, written) {
                // The user's own number, with the unit it needs.
                (Shape::Quantity(d), Shape::Quantity(f), Some(v)) => {
                    let v = round(*v, 6);
                    match (*d == Dim::PLAIN, *f == Dim::PLAIN) {
                        (false, true) => format!("add a unit: `{v} {unit}`"),
                        (false, false) => format!("write `{v} {unit}`"),
                        (true, _) => format!("write the number alone: `{v}`"),
                    }
                }
                (Shape::Point, Shape::Quantity(f), _) if *f == Dim::LENGTH => {
                    "a point is two lengths `(x, y)`: did you forget the comma?".into()
                }
                _ => format!("write {}", example_within(*expected, *bound)),
            };
            w(
                format!(
                    "{context} must be {}, but this is {}",
                    shape(*expected),
                    shape(*found)
                ),
                format!("this is {}", shape(*found)),
                Some(help),
            )
        }
        Error::Operands { op, left, right } => w(
            format!(
                "cannot {} {} and {}",
                match *op {
                    "+" => "add",
                    "-" => "subtract",
                    "*" => "multiply",
                    _ => "divide",
                },
                shape(*left),
                shape(*right)
            ),
            format!("`{op}` between {} and {}", shape(*left), shape(*right)),
            Some(
                match *op {
                    "+" | "-" => "both sides of `+` and `-` must be of the same kind",
                    _ => "quantities multiply and divide; a point only by a plain number",
                }
                .into(),
            ),
        ),
        Error::Negate { shape: s } => w(
            format!("cannot negate {}", shape(*s)),
            "`-` in front of it",
            Some("only numbers, quantities and points have a negative".into()),
        ),
        Error::OutOfRange {
            context,
            value,
            dim,
            bound,
        } => {
            let rule = match bound {
                Bound::Positive => "greater than zero".to_string(),
                Bound::NonNegative => "zero or more".to_string(),
                Bound::Fraction => "greater than 0 and at most 1".to_string(),
                Bound::Between(a, b) => {
                    format!("between {} and {}", quantity(*a, *dim), quantity(*b, *dim))
                }
                Bound::Any => "a finite number".to_string(),
            };
            w(
                format!(
                    "{context} must be {rule}, but it is {}",
                    quantity(*value, *dim)
                ),
                "out of range",
                Some(format!("give {context} {rule}")),
            )
        }
        Error::ValueNotFinite { context } => w(
            format!("{context} is not a finite number"),
            "this evaluates to infinity or NaN",
            Some("check for a division by zero or a huge exponent".into()),
        ),
        Error::DimensionTooLarge => w(
            format!(
                "this product has a dimension beyond what duet tracks (a unit to a power above {})",
                super::limits::MAX_EXPONENT
            ),
            "dimension too large",
            Some("no quantity of the language needs this; check the expression".into()),
        ),
        Error::StackOnObject { object, other } => w(
            format!(
                "`{object}` would come to rest on `{other}`, and pick_and_place sets objects down on fixtures only"
            ),
            "on an object",
            Some(format!(
                "choose a point over a fixture, or carry `{object}` over `{other}` with `move` and `place {object} on {other}`"
            )),
        ),
        Error::TiltedBase { object, angle } => w(
            format!(
                "`{object}` is turned by {}: nothing can be set down level on it",
                quantity(*angle, Dim::ANGLE)
            ),
            "not level",
            Some(format!(
                "set it down on a fixture, or turn `{object}` level first"
            )),
        ),
        Error::PlaceOnItself { object } => w(
            format!("`{object}` cannot be set down on itself"),
            "on itself",
            Some("name the fixture or the other object to set it down on".into()),
        ),
        Error::ObjectGone { object } => w(
            format!("`{object}` fell out of the scene when it was released with nothing under it"),
            "no longer in the scene",
            Some(format!(
                "release `{object}` over a fixture so that it lands somewhere"
            )),
        ),
        Error::TooMany { what, limit } => w(
            format!("a scene holds at most {limit} {what}; this one is past that"),
            "one too many",
            Some("split the work into several scripts".into()),
        ),
        Error::ExpressionTooLong { limit } => w(
            format!("this expression has more than {limit} operators"),
            "too long",
            Some("split it with `let` into smaller parts".into()),
        ),
        _ => unlisted(error),
    }
}

/// The structure of items, steps and clauses.
/// A round step below `largest`, s: 1, 2 or 5 times a power of ten.
fn stable_below(largest: f64) -> f64 {
    let decade = 10f64.powf(largest.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|f| f * decade)
        .find(|&s| s < largest)
        .unwrap_or(decade / 2.0)
}

/// A round number not below `v`: 1, 2 or 5 times a power of ten.
fn round_up(v: f64) -> f64 {
    let decade = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|f| f * decade)
        .find(|&s| s >= v)
        .unwrap_or(10.0 * decade)
}

fn structure(error: &Error) -> Wording {
    match error {
        Error::MissingProp { owner, prop } => w(
            format!("{owner} has no `{prop}`"),
            format!("`{prop}` missing"),
            Some(format!(
                "add `{}`",
                match *prop {
                    "size" => "size 8 cm x 12 cm",
                    "mass" => "mass 0.5 kg",
                    "at" => "at (0.2 m, -0.7 m)",
                    "width" => "width 5 cm",
                    "depth" => "depth 6 cm",
                    other => other,
                }
            )),
        ),
        Error::DuplicateProp { prop } => w(
            format!("`{prop}` is given twice"),
            "given again here",
            Some(format!("keep one `{prop}`")),
        ),
        Error::ClauseNotAllowed { clause, step } => w(
            format!("`{clause}` does not apply to `{step}`"),
            "not allowed here",
            Some(format!("remove `{clause}` from this step")),
        ),
        Error::DuplicateClause { clause } => w(
            format!("`{clause}` is given twice in one step"),
            "given again here",
            Some(format!("keep one `{clause}`")),
        ),
        Error::DuplicateBlock { block } => w(
            format!("`{block}` is given twice"),
            "second block",
            Some("merge the two blocks into one".into()),
        ),
        Error::ControlRate {
            step,
            control_period,
        } => w(
            format!(
                "the control period ({}) is not a whole number of simulation steps ({})",
                quantity(*control_period, Dim::TIME),
                quantity(*step, Dim::TIME)
            ),
            "control rate",
            Some("choose a control rate whose period is a multiple of the step, e.g. step 0.1 ms with control 1 kHz".into()),
        ),
        Error::UnstableStep {
            step,
            object,
            mass,
            largest,
        } => w(
            format!(
                "the simulation step ({}) is too large for `{object}` ({}): its contacts are stable below {}",
                quantity(*step, Dim::TIME),
                quantity(*mass, Dim::MASS),
                quantity(*largest, Dim::TIME)
            ),
            "unstable step",
            Some(format!(
                "use `step {}` or less in `sim {{ }}` (with a control period that is a whole number of steps), or a heavier object",
                quantity(stable_below(*largest), Dim::TIME)
            )),
        ),
        Error::TooManySteps {
            step,
            duration,
            limit,
        } => w(
            format!(
                "the run would take {:.0} plant steps of {} s over its {}, more than the {:.0} a run may take",
                duration / step,
                step,
                quantity(*duration, Dim::TIME),
                limit
            ),
            "step too small",
            Some(format!(
                "use a step of at least {} s",
                round_up(duration / limit)
            )),
        ),
        Error::BothArmsOnePoint => w(
            "both arms cannot approach the same point",
            "one point for two arms",
            Some("approach an object with `both`, or give each arm its own point".into()),
        ),
        Error::NoTask => w(
            "no task defined",
            "the script has no `task`",
            Some("add `task NAME { ... }` with the steps to run".into()),
        ),
        Error::EmptyTask { name } => w(
            format!("task `{name}` has no steps"),
            "empty task",
            Some("add steps, or remove the task".into()),
        ),
        Error::RobotFile { path, reason } => w(
            format!("cannot load robot file `{path}`: {reason}"),
            "robot file",
            Some("fix the robot file, or remove this line to use the built-in dual arm".into()),
        ),
        _ => unlisted(error),
    }
}

/// An error that `describe` sent to the wrong section (cannot happen: the
/// dispatch lists every variant once).
pub(super) fn unlisted(error: &Error) -> Wording {
    w(error.code(), "", None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantities_print_in_readable_units() {
        assert_eq!(quantity(0.06, Dim::LENGTH), "6 cm");
        assert_eq!(quantity(-0.625, Dim::LENGTH), "-62.5 cm");
        assert_eq!(quantity(1.5, Dim::LENGTH), "1.5 m");
        assert_eq!(quantity(0.0001, Dim::TIME), "0.1 ms");
        assert_eq!(quantity(std::f64::consts::FRAC_PI_6, Dim::ANGLE), "30 deg");
        assert_eq!(quantity(2.943, Dim::FORCE), "2.94 N");
        assert_eq!(quantity(-0.5, Dim::TORQUE), "-0.5 Nm");
        assert_eq!(quantity(0.02, Dim::DAMPING), "0.02 Nms");
    }
}
