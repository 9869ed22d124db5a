//! Level I's findings as data: what went wrong, with the numbers and names
//! involved, and where. The words a user reads are made from this data in
//! `wording.rs`; locating and rendering (miette, JSON) are the report room's
//! (`crate::report`), which gathers these with the findings of the other
//! levels.

use super::units::Dim;
use super::units::Unit;
use crate::span::Span;

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// One finding, located in the script.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub error: Box<Error>,
    pub span: Span,
    /// Secondary places that explain the finding ("first defined here").
    pub related: Vec<Related>,
}

impl Diagnostic {
    pub fn new(error: Error, span: Span) -> Diagnostic {
        Diagnostic {
            error: Box::new(error),
            span,
            related: Vec::new(),
        }
    }

    pub fn with_related(mut self, span: Span, role: Role) -> Diagnostic {
        self.related.push(Related { span, role });
        self
    }

    pub fn severity(&self) -> Severity {
        self.error.severity()
    }

    pub fn is_error(&self) -> bool {
        self.severity() == Severity::Error
    }
}

/// Attaches a span to a span-free error: `error.at(step.span)`.
pub trait At {
    fn at(self, span: Span) -> Diagnostic;
}

impl At for Error {
    fn at(self, span: Span) -> Diagnostic {
        Diagnostic::new(self, span)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Related {
    pub span: Span,
    pub role: Role,
}

/// What a secondary label says about its place.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    FirstDefined,
    FirstGiven,
    GraspedHere,
    ReleasedHere,
    DefinedHere,
    StepLastsHere,
}

/// The kind of thing a name stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NameKind {
    Value,
    Object,
    Fixture,
    Task,
    Controller,
    Sensor,
}

/// The shape of a value, for "expected X, found Y".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Quantity(Dim),
    Point,
    Object,
    Fixture,
    /// A bare word such as `rk4`.
    Word,
}

/// The rule a number broke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Must be > 0.
    Positive,
    /// Must be ≥ 0.
    NonNegative,
    /// Must lie in (0, 1].
    Fraction,
    /// Must lie in [min, max].
    Between(f64, f64),
    /// Any finite number (a disturbance, of either sign).
    Any,
}

impl Bound {
    /// Whether `v` keeps the bound.
    pub fn admits(self, v: f64) -> bool {
        match self {
            Bound::Positive => v > 0.0,
            Bound::NonNegative => v >= 0.0,
            Bound::Fraction => v > 0.0 && v <= 1.0,
            Bound::Between(a, b) => v >= a && v <= b,
            Bound::Any => v.is_finite(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    // ---- input
    /// The file could not be read.
    Read {
        path: String,
        reason: String,
    },
    NotUtf8,
    TooLarge {
        bytes: usize,
        limit: usize,
    },
    TooDeep {
        limit: usize,
    },

    // ---- syntax
    Unexpected {
        expected: Vec<&'static str>,
        found: Found,
        /// The form of the step or item the error is in, for the help line.
        form: Option<&'static str>,
    },
    UnknownUnit {
        word: String,
        suggestion: Option<Unit>,
    },
    KeywordAsName {
        word: String,
    },
    StepOutsideTask {
        word: String,
    },
    /// A `let` among the steps of a task.
    LetInTask,
    UnknownKeyword {
        word: String,
        suggestion: Option<&'static str>,
    },
    NumberNotFinite,
    /// `NaN`, `inf` or `infinity` written where a number belongs.
    NumberWord {
        word: String,
    },
    /// A degree sign after a number: `30°`.
    DegreeSign {
        number: String,
    },
    /// A run of `count` characters `ch` a reader cannot see; `space` when it
    /// stands for a space (replace it) rather than for nothing (delete it).
    Invisible {
        ch: char,
        count: usize,
        space: bool,
    },
    Unclosed,

    // ---- names
    UnknownName {
        name: String,
        expected: NameKind,
        suggestion: Option<String>,
    },
    DuplicateName {
        name: String,
        kind: NameKind,
    },
    WrongKind {
        name: String,
        found: NameKind,
        expected: NameKind,
    },
    DefinedLater {
        name: String,
    },
    UnknownMember {
        base: String,
        member: String,
        valid: &'static [&'static str],
        suggestion: Option<String>,
    },
    UnknownBlock {
        kind: &'static str,
        name: String,
        valid: &'static [&'static str],
        suggestion: Option<String>,
    },
    UnknownSetting {
        block: String,
        key: String,
        valid: Vec<&'static str>,
        suggestion: Option<String>,
    },
    UnknownChoice {
        setting: String,
        word: String,
        valid: &'static [&'static str],
    },
    UnknownPathArg {
        name: String,
        suggestion: Option<String>,
    },
    /// `actual` outside `sim { }`.
    ActualOutsideSim {
        block: String,
    },
    /// `actual` not followed by `NAME.PROPERTY VALUE`.
    ActualForm,
    /// `actual NAME.x` where NAME is not an object, `left`, `right` or `links`.
    ActualOwner {
        name: String,
        suggestion: Option<String>,
    },
    ActualProperty {
        owner: String,
        property: String,
        valid: Vec<&'static str>,
        suggestion: Option<String>,
    },
    /// A `--set` that is not `NAME.PROPERTY=VALUE` (`list`: `duet
    /// compare`'s `NAME.PROPERTY=V1,V2,...`).
    SetForm {
        list: bool,
    },
    /// `duet compare` given two `--set` of one setting.
    SetTwice {
        name: String,
    },
    /// A name with two points (`left.j2.friction`) where a value belongs.
    SettingAsValue {
        name: String,
    },
    /// A time where a setting of the real plant takes none, or a number
    /// where it takes a time alone.
    ActualTime {
        name: String,
        problem: TimeProblem,
    },
    /// A line of `uncertainty` that does not start with a setting's name.
    RangeForm,
    /// A setting given two ranges in one `uncertainty` block.
    RangeTwice {
        name: String,
    },
    /// A range whose low end is above its high end.
    RangeOrder {
        name: String,
        lo: f64,
        hi: f64,
        dim: Dim,
    },
    /// A value of the real plant (`sim { actual }`) outside the declared
    /// uncertainty set: the plan does not certify the run (a warning).
    OutsideSet {
        name: String,
        /// The name of the range that bounds it (`links.mass` for a link's
        /// mass).
        range: String,
        value: f64,
        dim: Dim,
        /// The set's interval of the setting; `None` when it holds no
        /// number of it, but what the script believes (`unbelieved`).
        interval: Option<(f64, f64)>,
        unbelieved: &'static str,
        /// The script declares the set (`false`: the default set).
        declared: bool,
    },

    // ---- units and values
    Mismatch {
        context: &'static str,
        expected: Shape,
        found: Shape,
        /// The number written, when the value is one number (with the unit
        /// it has, or none) that is in range with the unit the help gives it:
        /// the help proposes it (`5 kg` for a length: `5 cm`).
        written: Option<f64>,
        /// The unit the help writes it with.
        unit: &'static str,
        /// The range the value must lie in, for the example the help gives
        /// otherwise.
        bound: Option<Bound>,
    },
    Operands {
        op: &'static str,
        left: Shape,
        right: Shape,
    },
    OutOfRange {
        context: &'static str,
        value: f64,
        dim: Dim,
        bound: Bound,
    },
    ValueNotFinite {
        context: &'static str,
    },
    DimensionTooLarge,
    StackOnObject {
        object: String,
        other: String,
    },
    /// `place X on X`.
    PlaceOnItself {
        object: String,
    },
    /// `place X on Y` with Y not level.
    TiltedBase {
        object: String,
        angle: f64,
    },
    Negate {
        shape: Shape,
    },
    ObjectGone {
        object: String,
    },
    TooMany {
        what: &'static str,
        limit: usize,
    },
    ExpressionTooLong {
        limit: usize,
    },

    // ---- structure
    MissingProp {
        owner: String,
        prop: &'static str,
    },
    DuplicateProp {
        prop: &'static str,
    },
    ClauseNotAllowed {
        clause: &'static str,
        step: &'static str,
    },
    DuplicateClause {
        clause: &'static str,
    },
    DuplicateBlock {
        block: String,
    },
    ControlRate {
        step: f64,
        control_period: f64,
    },
    /// The step is larger than the lightest object's contacts take stably
    /// (`largest`, s).
    UnstableStep {
        step: f64,
        object: String,
        mass: f64,
        largest: f64,
    },
    /// The run would take more than `limit` plant steps.
    TooManySteps {
        step: f64,
        duration: f64,
        limit: f64,
    },
    BothArmsOnePoint,
    NoTask,
    EmptyTask {
        name: String,
    },
    RobotFile {
        path: String,
        reason: String,
    },

    // ---- what the steps do to the scene
    NotHeld {
        object: String,
        step: &'static str,
    },
    AlreadyHeld {
        object: String,
    },
    ArmsBusy {
        held: String,
    },
    NotAtFace {
        object: String,
        arm: &'static str,
        distance: f64,
    },
    NotApproached {
        object: String,
    },
    /// The grip does not carry the weight: 2·μ·F < m·g, or one of them is
    /// beyond any number duet computes.
    WeakGrip {
        object: String,
        force: f64,
        friction: f64,
        mass: f64,
        weight: f64,
        /// The squeeze that would, m·g/(2μ) (may be infinite).
        needed: f64,
        /// The friction grasps have by default (the robot's).
        default_friction: f64,
    },
    Overlap {
        object: String,
        other: String,
        depth: f64,
    },
    Floating {
        object: String,
        drop: Option<(f64, String)>,
        /// Inside a hole, not down to its floor: the depth that is.
        full_depth: Option<f64>,
    },
    /// A step takes away what `object` rests on (`under`): it falls.
    Unsupported {
        object: String,
        under: String,
        /// How far, and onto what; `None`: out of the scene.
        drop: Option<(f64, String)>,
    },
    OffFixture {
        object: String,
        fixture: String,
        x: f64,
        min: f64,
        max: f64,
    },
    NotRestingAt {
        object: String,
        support: Option<(String, f64)>,
    },
    BelowTop {
        object: String,
        fixture: String,
    },
    PlaceOnHole {
        fixture: String,
    },
    NotAHole {
        fixture: String,
    },
    HoleTooNarrow {
        object: String,
        width: f64,
        hole: String,
        hole_width: f64,
    },
    HoleTooShallow {
        depth: f64,
        hole: String,
        hole_depth: f64,
    },
    Misaligned {
        object: String,
        offset: f64,
        allowed: f64,
    },
    Tilted {
        object: String,
        angle: f64,
    },
    TiltedPlace {
        object: String,
        angle: f64,
    },
    RampTooLong {
        over: f64,
        duration: f64,
    },
}

/// How a time is misplaced on a setting of the real plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeProblem {
    /// `at` after a setting that holds for the whole run.
    NotTaken,
    /// A number where the setting's value is a time, given after `at`
    /// (`sensor.force.dropout`).
    TimeAlone,
    /// `at` before the range of a setting that steps: its range is of its
    /// value, its time comes after the range.
    BeforeRange,
}

/// What the parser found where it expected something else.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Found {
    Token(String),
    EndOfLine,
    EndOfFile,
}

impl Error {
    pub fn severity(&self) -> Severity {
        match self {
            Error::EmptyTask { .. }
            | Error::OutsideSet { .. }
            | Error::Floating { .. }
            | Error::Unsupported { .. }
            | Error::TiltedPlace { .. } => Severity::Warning,
            _ => Severity::Error,
        }
    }

    /// The stable code of the error, e.g. `duet::unit::mismatch`.
    pub fn code(&self) -> &'static str {
        match self {
            Error::Read { .. } => "duet::input::read",
            Error::NotUtf8 => "duet::input::utf8",
            Error::TooLarge { .. } => "duet::input::size",
            Error::TooDeep { .. } => "duet::syntax::nesting",
            Error::Unexpected { .. } => "duet::syntax::unexpected",
            Error::UnknownUnit { .. } => "duet::syntax::unit",
            Error::KeywordAsName { .. } => "duet::syntax::keyword",
            Error::StepOutsideTask { .. } => "duet::syntax::step_outside_task",
            Error::LetInTask => "duet::syntax::let_in_task",
            Error::UnknownKeyword { .. } => "duet::syntax::unknown_keyword",
            Error::NumberNotFinite | Error::NumberWord { .. } => "duet::syntax::number",
            Error::DegreeSign { .. } => "duet::syntax::unit",
            Error::Invisible { .. } => "duet::syntax::invisible",
            Error::Unclosed => "duet::syntax::unclosed",
            Error::UnknownName { .. } => "duet::name::unknown",
            Error::DuplicateName { .. } => "duet::name::duplicate",
            Error::WrongKind { .. } => "duet::name::kind",
            Error::DefinedLater { .. } => "duet::name::later",
            Error::UnknownMember { .. } => "duet::name::member",
            Error::UnknownBlock { .. } => "duet::name::block",
            Error::UnknownSetting { .. } => "duet::setting::unknown",
            Error::UnknownChoice { .. } => "duet::setting::choice",
            Error::UnknownPathArg { .. } => "duet::path::argument",
            Error::ActualOutsideSim { .. } => "duet::actual::block",
            Error::ActualForm => "duet::actual::form",
            Error::ActualOwner { .. } => "duet::actual::unknown",
            Error::ActualProperty { .. } => "duet::actual::property",
            Error::SetForm { .. } => "duet::set::form",
            Error::SetTwice { .. } => "duet::set::duplicate",
            Error::SettingAsValue { .. } => "duet::name::setting",
            Error::ActualTime { .. } => "duet::actual::time",
            Error::RangeForm => "duet::uncertainty::form",
            Error::RangeTwice { .. } => "duet::uncertainty::duplicate",
            Error::RangeOrder { .. } => "duet::uncertainty::order",
            Error::OutsideSet { .. } => "duet::uncertainty::outside",
            Error::Mismatch { .. } => "duet::unit::mismatch",
            Error::Operands { .. } => "duet::unit::operands",
            Error::OutOfRange { .. } => "duet::value::range",
            Error::ValueNotFinite { .. } => "duet::value::finite",
            Error::DimensionTooLarge => "duet::unit::overflow",
            Error::StackOnObject { .. } => "duet::place::on_object",
            Error::PlaceOnItself { .. } => "duet::place::on_itself",
            Error::TiltedBase { .. } => "duet::place::tilted_base",
            Error::Negate { .. } => "duet::unit::negate",
            Error::ObjectGone { .. } => "duet::state::gone",
            Error::TooMany { .. } => "duet::scene::too_many",
            Error::ExpressionTooLong { .. } => "duet::syntax::expression",
            Error::MissingProp { .. } => "duet::property::missing",
            Error::DuplicateProp { .. } => "duet::property::duplicate",
            Error::ClauseNotAllowed { .. } => "duet::clause::invalid",
            Error::DuplicateClause { .. } => "duet::clause::duplicate",
            Error::DuplicateBlock { .. } => "duet::block::duplicate",
            Error::ControlRate { .. } => "duet::sim::rate",
            Error::UnstableStep { .. } => "duet::sim::unstable",
            Error::TooManySteps { .. } => "duet::sim::steps",
            Error::BothArmsOnePoint => "duet::approach::one_point",
            Error::NoTask => "duet::task::none",
            Error::EmptyTask { .. } => "duet::task::empty",
            Error::RobotFile { .. } => "duet::robot::file",
            Error::NotHeld { .. } => "duet::state::not_held",
            Error::AlreadyHeld { .. } => "duet::state::held",
            Error::ArmsBusy { .. } => "duet::state::busy",
            Error::NotAtFace { .. } => "duet::grasp::far",
            Error::NotApproached { .. } => "duet::grasp::not_approached",
            Error::WeakGrip { .. } => "duet::grip::weak",
            Error::Overlap { .. } => "duet::place::overlap",
            Error::Floating { .. } => "duet::place::floating",
            Error::Unsupported { .. } => "duet::place::unsupported",
            Error::OffFixture { .. } => "duet::place::off",
            Error::NotRestingAt { .. } => "duet::place::not_resting",
            Error::BelowTop { .. } => "duet::place::below",
            Error::PlaceOnHole { .. } => "duet::place::hole",
            Error::NotAHole { .. } => "duet::insert::not_hole",
            Error::HoleTooNarrow { .. } => "duet::insert::narrow",
            Error::HoleTooShallow { .. } => "duet::insert::deep",
            Error::Misaligned { .. } => "duet::insert::misaligned",
            Error::Tilted { .. } => "duet::insert::tilted",
            Error::TiltedPlace { .. } => "duet::place::tilted",
            Error::RampTooLong { .. } => "duet::force::ramp",
        }
    }
}

/// Sorts diagnostics by position (then errors before warnings), as they are
/// reported.
pub fn sort(diagnostics: &mut [Diagnostic]) {
    diagnostics.sort_by(|a, b| {
        (a.span.start, a.span.end, a.severity()).cmp(&(b.span.start, b.span.end, b.severity()))
    });
}

/// Checks that every span of `diagnostics` lies inside `source` and on
/// character boundaries; the error names the first one that does not.
#[doc(hidden)]
pub fn validate_spans(source: &str, diagnostics: &[Diagnostic]) -> Result<(), String> {
    for d in diagnostics {
        let spans = std::iter::once(d.span).chain(d.related.iter().map(|r| r.span));
        for s in spans {
            let (a, b) = (s.start as usize, s.end as usize);
            if a > b
                || b > source.len()
                || !source.is_char_boundary(a)
                || !source.is_char_boundary(b)
            {
                return Err(format!(
                    "span {a}..{b} of {} is not inside the {}-byte source",
                    d.error.code(),
                    source.len()
                ));
            }
        }
    }
    Ok(())
}
