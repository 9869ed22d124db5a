//! The typed syntax tree of a `.task` script, as written: names are not yet
//! resolved, units not yet checked, nothing is converted to SI except number
//! literals (which carry their unit). Every node carries its [`Span`].
//!
//! Built only by `syntax.rs`; read by the checker. No pest types appear here.

use super::units::Unit;
use crate::span::{Span, Spanned};

/// A name as written, e.g. `crate`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Script {
    pub items: Vec<Item>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Let(Let),
    Robot(RobotDecl),
    Object(ObjectDecl),
    Fixture(FixtureDecl),
    Settings(SettingsBlock),
    Uncertainty(UncertaintyBlock),
    Task(TaskDecl),
    /// An item that did not parse. Its syntax error has been reported; the
    /// name (if it could be read) is kept so that uses of it are not reported
    /// again as unknown.
    Broken(BrokenItem),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Let {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RobotDecl {
    pub path: Spanned<String>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObjectDecl {
    pub name: Ident,
    pub props: Vec<ObjectProp>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObjectProp {
    pub kind: ObjectPropKind,
    /// The property keyword (`size`, `mass`, ...).
    pub keyword: Span,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ObjectPropKind {
    Size { width: Expr, height: Expr },
    Mass(Expr),
    At(Expr),
    Friction(Expr),
}

#[derive(Debug, Clone, PartialEq)]
pub struct FixtureDecl {
    pub name: Ident,
    pub shape: FixtureShape,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum FixtureShape {
    Box {
        from: Expr,
        to: Expr,
    },
    Hole {
        at: Expr,
        /// `width` and `depth` in the order written (either may be missing or
        /// repeated; the checker says so).
        props: Vec<HoleProp>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct HoleProp {
    pub kind: HolePropKind,
    pub keyword: Span,
    pub value: Expr,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HolePropKind {
    Width,
    Depth,
}

/// Which settings block: `controller NAME`, `sensor NAME` or `sim`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockKind {
    Controller,
    Sensor,
    Sim,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SettingsBlock {
    pub kind: BlockKind,
    /// The block's keyword (`controller`, `sensor`, `sim`).
    pub keyword: Span,
    /// `vss` in `controller vss { ... }`; `None` for `sim`.
    pub name: Option<Ident>,
    pub settings: Vec<Setting>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub key: Ident,
    pub value: Expr,
    /// A second expression: the value of `actual NAME.PROPERTY VALUE`.
    pub then: Option<Expr>,
    /// `at T` after it: when a step of the real plant happens
    /// (`actual left.j2.disturbance 2 Nm at 3 s`).
    pub at: Option<AtTime>,
    pub span: Span,
}

/// `at T`, or `@T`: the time a value of the real plant starts to hold.
#[derive(Debug, Clone, PartialEq)]
pub struct AtTime {
    /// `at` or `@`.
    pub keyword: Span,
    pub time: Expr,
}

/// A value of the real plant read alone (the command line's `--set
/// NAME=VALUE`): `1.5kg`, `2Nm at 3s`, `@3s`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantValue {
    pub value: Option<Expr>,
    pub at: Option<AtTime>,
    pub span: Span,
}

/// `uncertainty { NAME LO to HI ... }`: what the script does not know of
/// the real plant, one range a line.
#[derive(Debug, Clone, PartialEq)]
pub struct UncertaintyBlock {
    /// The keyword `uncertainty`.
    pub keyword: Span,
    pub ranges: Vec<RangeDecl>,
    pub span: Span,
}

/// `crate.mass 0.25 kg to 3 kg`, `left.j2.disturbance -1 Nm to 1 Nm at
/// 2 s`, `sensor.force.dropout at 2 s to 5 s`.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeDecl {
    /// The setting's name, as an expression names it (`crate.mass`,
    /// `left.j2.friction`).
    pub name: Expr,
    /// `at` before the range: the range is of a time.
    pub at: Option<Span>,
    pub lo: Expr,
    /// The keyword `to`.
    pub to: Span,
    pub hi: Expr,
    /// `at T` after the range.
    pub then_at: Option<AtTime>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TaskDecl {
    pub name: Ident,
    pub steps: Vec<Step>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BrokenItem {
    /// The item keyword it starts with, if it does (`object`, `task`, ...).
    pub keyword: Option<String>,
    pub name: Option<Ident>,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arms {
    Left,
    Right,
    Both,
}

impl Arms {
    /// The arms named, left first.
    pub fn sides(self) -> &'static [crate::robot::ArmSide] {
        use crate::robot::ArmSide;
        match self {
            Arms::Left => &[ArmSide::Left],
            Arms::Right => &[ArmSide::Right],
            Arms::Both => &ArmSide::BOTH,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub kind: StepKind,
    /// The step keyword (`approach`, `grasp`, ...).
    pub keyword: Span,
    pub clauses: Vec<Clause>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum StepKind {
    Approach {
        arms: Spanned<Arms>,
        target: Expr,
    },
    Grasp {
        object: Ident,
        force: Option<Expr>,
    },
    Lift {
        object: Ident,
        by: Expr,
    },
    Move {
        object: Ident,
        to: Expr,
    },
    Rotate {
        object: Ident,
        by: Expr,
    },
    Place {
        object: Ident,
        on: Ident,
    },
    Insert {
        object: Ident,
        into: Ident,
        depth: Expr,
    },
    Release {
        object: Ident,
    },
    Retreat {
        arms: Spanned<Arms>,
        by: Option<Expr>,
    },
    Wait {
        time: Expr,
    },
    PickAndPlace {
        object: Ident,
        to: Expr,
    },
    PinInHole {
        object: Ident,
        into: Ident,
        depth: Expr,
    },
    RotateTranslate {
        object: Ident,
        to: Expr,
        by: Expr,
    },
    /// A line that did not parse; its syntax error has been reported.
    Broken,
}

impl StepKind {
    /// The keyword that starts the step, as written.
    pub fn keyword(&self) -> &'static str {
        match self {
            StepKind::Approach { .. } => "approach",
            StepKind::Grasp { .. } => "grasp",
            StepKind::Lift { .. } => "lift",
            StepKind::Move { .. } => "move",
            StepKind::Rotate { .. } => "rotate",
            StepKind::Place { .. } => "place",
            StepKind::Insert { .. } => "insert",
            StepKind::Release { .. } => "release",
            StepKind::Retreat { .. } => "retreat",
            StepKind::Wait { .. } => "wait",
            StepKind::PickAndPlace { .. } => "pick_and_place",
            StepKind::PinInHole { .. } => "pin_in_hole",
            StepKind::RotateTranslate { .. } => "rotate_translate",
            StepKind::Broken => "step",
        }
    }
}

/// The clauses (as [`ClauseKind::name`] gives them) that the step starting
/// with `keyword` takes.
pub fn allowed_clauses(keyword: &str) -> &'static [&'static str] {
    match keyword {
        "approach" | "retreat" => &["in", "path"],
        "grasp" => &["in", "with force", "friction"],
        "lift" | "rotate" | "place" | "insert" => &["in", "path", "with force"],
        "move" => &["rotate", "in", "path", "with force"],
        "release" => &["in"],
        "pick_and_place" | "pin_in_hole" => &["with force", "friction"],
        "rotate_translate" => &["in", "path", "with force", "friction"],
        _ => &[],
    }
}

/// The optional tail of a step: `in 2 s`, `rotate 30 deg`, `path quintic`,
/// `with force 14 N`, `friction 0.5`.
#[derive(Debug, Clone, PartialEq)]
pub struct Clause {
    pub kind: ClauseKind,
    /// The clause's first keyword.
    pub keyword: Span,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ClauseKind {
    In(Expr),
    Rotate(Expr),
    Path(PathSpec),
    Force(ForceSpec),
    Friction(Expr),
}

impl ClauseKind {
    pub fn name(&self) -> &'static str {
        match self {
            ClauseKind::In(_) => "in",
            ClauseKind::Rotate(_) => "rotate",
            ClauseKind::Path(_) => "path",
            ClauseKind::Force(_) => "with force",
            ClauseKind::Friction(_) => "friction",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum PathSpec {
    Quintic,
    Exponential(Vec<PathArg>),
}

/// One `name value` argument of `exponential(alpha 4, m 2)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PathArg {
    pub name: Ident,
    pub value: Expr,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ForceSpec {
    Constant(Expr),
    Ramp { from: Expr, to: Expr, over: Expr },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A number literal, already a finite `f64`, with its unit if written.
    Number {
        value: f64,
        unit: Option<Spanned<Unit>>,
    },
    /// `(x, y)`.
    Point(Box<Expr>, Box<Expr>),
    /// A name: a `let`, an object or fixture, or a word setting such as `rk4`.
    Name(Ident),
    /// `crate.left`: a named point of an object or fixture.
    Anchor {
        base: Ident,
        member: Ident,
    },
    /// `left.j2.friction`, `sensor.force.noise`: a name with two points,
    /// which names a setting of the real plant (`sim { actual ... }`,
    /// `uncertainty`, `--set`) and no value.
    /// The three parts in order (boxed: the rare case keeps every value
    /// small).
    SettingPath(Box<[Ident; 3]>),
    Neg(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
        }
    }
}

/// Calls `f` on every span stored in the script, for tests that check that
/// every span lies inside the source.
#[doc(hidden)]
pub fn visit_spans(script: &Script, f: &mut dyn FnMut(Span)) {
    fn ident(i: &Ident, f: &mut dyn FnMut(Span)) {
        f(i.span);
    }
    fn expr(e: &Expr, f: &mut dyn FnMut(Span)) {
        f(e.span);
        match &e.kind {
            ExprKind::Number { unit, .. } => {
                if let Some(u) = unit {
                    f(u.span);
                }
            }
            ExprKind::Point(a, b) | ExprKind::Binary(_, a, b) => {
                expr(a, f);
                expr(b, f);
            }
            ExprKind::Name(i) => ident(i, f),
            ExprKind::Anchor { base, member } => {
                ident(base, f);
                ident(member, f);
            }
            ExprKind::SettingPath(parts) => {
                for p in parts.iter() {
                    ident(p, f);
                }
            }
            ExprKind::Neg(a) => expr(a, f),
        }
    }
    for item in &script.items {
        match item {
            Item::Let(l) => {
                f(l.span);
                ident(&l.name, f);
                expr(&l.value, f);
            }
            Item::Robot(r) => {
                f(r.span);
                f(r.path.span);
            }
            Item::Object(o) => {
                f(o.span);
                ident(&o.name, f);
                for p in &o.props {
                    f(p.span);
                    f(p.keyword);
                    match &p.kind {
                        ObjectPropKind::Size { width, height } => {
                            expr(width, f);
                            expr(height, f);
                        }
                        ObjectPropKind::Mass(e)
                        | ObjectPropKind::At(e)
                        | ObjectPropKind::Friction(e) => expr(e, f),
                    }
                }
            }
            Item::Fixture(x) => {
                f(x.span);
                ident(&x.name, f);
                match &x.shape {
                    FixtureShape::Box { from, to } => {
                        expr(from, f);
                        expr(to, f);
                    }
                    FixtureShape::Hole { at, props } => {
                        expr(at, f);
                        for p in props {
                            f(p.keyword);
                            expr(&p.value, f);
                        }
                    }
                }
            }
            Item::Settings(b) => {
                f(b.span);
                f(b.keyword);
                if let Some(n) = &b.name {
                    ident(n, f);
                }
                for s in &b.settings {
                    f(s.span);
                    ident(&s.key, f);
                    expr(&s.value, f);
                    if let Some(then) = &s.then {
                        expr(then, f);
                    }
                    if let Some(at) = &s.at {
                        f(at.keyword);
                        expr(&at.time, f);
                    }
                }
            }
            Item::Uncertainty(u) => {
                f(u.span);
                f(u.keyword);
                for r in &u.ranges {
                    f(r.span);
                    expr(&r.name, f);
                    if let Some(at) = r.at {
                        f(at);
                    }
                    expr(&r.lo, f);
                    f(r.to);
                    expr(&r.hi, f);
                    if let Some(at) = &r.then_at {
                        f(at.keyword);
                        expr(&at.time, f);
                    }
                }
            }
            Item::Task(t) => {
                f(t.span);
                ident(&t.name, f);
                for s in &t.steps {
                    visit_step(s, f, &mut |e, f| expr(e, f));
                }
            }
            Item::Broken(b) => {
                f(b.span);
                if let Some(n) = &b.name {
                    ident(n, f);
                }
            }
        }
    }
}

type ExprVisitor<'a> = &'a mut dyn FnMut(&Expr, &mut dyn FnMut(Span));

fn visit_step(s: &Step, f: &mut dyn FnMut(Span), expr: ExprVisitor<'_>) {
    f(s.span);
    f(s.keyword);
    match &s.kind {
        StepKind::Approach { arms, target } => {
            f(arms.span);
            expr(target, f);
        }
        StepKind::Grasp { object, force } => {
            f(object.span);
            if let Some(e) = force {
                expr(e, f);
            }
        }
        StepKind::Lift { object, by: e }
        | StepKind::Move { object, to: e }
        | StepKind::Rotate { object, by: e }
        | StepKind::PickAndPlace { object, to: e } => {
            f(object.span);
            expr(e, f);
        }
        StepKind::Place { object, on } => {
            f(object.span);
            f(on.span);
        }
        StepKind::Insert {
            object,
            into,
            depth,
        }
        | StepKind::PinInHole {
            object,
            into,
            depth,
        } => {
            f(object.span);
            f(into.span);
            expr(depth, f);
        }
        StepKind::Release { object } => f(object.span),
        StepKind::Retreat { arms, by } => {
            f(arms.span);
            if let Some(e) = by {
                expr(e, f);
            }
        }
        StepKind::Wait { time } => expr(time, f),
        StepKind::RotateTranslate { object, to, by } => {
            f(object.span);
            expr(to, f);
            expr(by, f);
        }
        StepKind::Broken => {}
    }
    for c in &s.clauses {
        f(c.span);
        f(c.keyword);
        match &c.kind {
            ClauseKind::In(e) | ClauseKind::Rotate(e) | ClauseKind::Friction(e) => expr(e, f),
            ClauseKind::Path(PathSpec::Quintic) => {}
            ClauseKind::Path(PathSpec::Exponential(args)) => {
                for a in args {
                    f(a.name.span);
                    expr(&a.value, f);
                }
            }
            ClauseKind::Force(ForceSpec::Constant(e)) => expr(e, f),
            ClauseKind::Force(ForceSpec::Ramp { from, to, over }) => {
                expr(from, f);
                expr(to, f);
                expr(over, f);
            }
        }
    }
}
