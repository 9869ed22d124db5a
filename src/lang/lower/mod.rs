//! Lowering the tasks: each step is followed through a symbolic scene
//! (where each object is, what the arms hold, where the tips are) to check
//! that it makes sense where it stands — nothing lifted before it is grasped,
//! no grip too weak for the weight, nothing set down inside a fixture — and
//! decoded into operations with every default filled in. The generic
//! primitives expand here into the operations they stand for.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod clauses;
mod insert;
mod ops;
mod primitives;
mod scene;

use clauses::Tail;
use ops::StepCtx;

use super::ast::{Arms, Ident, Step, StepKind, TaskDecl};
use super::consteval::{Binding, Eval, Value};
use super::defaults::{self, Context};
use super::diag::{Bound, Diagnostic, Error, NameKind};
use super::geometry::Rect;
use super::resolve::World;
use super::units::Dim;
use crate::program::{
    CarryKind, FaceRef, FixtureId, FixtureShape, ObjectId, Op, Primitive, Task, Vec2,
};
use crate::span::Span;

/// What the arms hold, and how.
#[derive(Debug, Clone, Copy)]
struct Held {
    object: ObjectId,
    /// The grasp step, for "grasped here".
    span: Span,
    /// Squeeze force now, N.
    force: f64,
    friction: f64,
    /// Contact points on the object, left then right.
    contacts: [FaceRef; 2],
    /// A step has put it inside something (reported there): releasing it
    /// there is not a second mistake.
    overlapping: bool,
}

pub struct Lowering<'w, 'd> {
    world: &'w World<'w>,
    ctx: Context,
    diagnostics: &'d mut Vec<Diagnostic>,
    /// Current place of each object; `None` where it is not known.
    rects: Vec<Option<Rect>>,
    shapes: Vec<Option<FixtureShape>>,
    held: Option<Held>,
    /// Pad centres; `None` where not known.
    tips: [Option<Vec2>; 2],
    /// The face each tip is at (after an approach or a grasp, until it
    /// retreats).
    faces: [Option<FaceRef>; 2],
    /// The face each tip last touched: a retreat backs away from it.
    touched: [Option<FaceRef>; 2],
    /// Tip angles φ, rad.
    phis: [f64; 2],
    /// Objects released with nothing under them, and where.
    gone: Vec<Option<Span>>,
    gone_reported: Vec<bool>,
    /// A step of the current task did not parse, so what the arms hold is
    /// not known; checks that depend on it stay quiet for the rest of the task.
    lost: bool,
    ops: Vec<Op>,
}

/// Checks and decodes every task of `world`, in order; the scene carries
/// over from one task to the next.
pub fn lower(world: &World<'_>, ctx: Context, diagnostics: &mut Vec<Diagnostic>) -> Vec<Task> {
    let mut lowering = Lowering {
        world,
        ctx,
        diagnostics,
        rects: world.rects(),
        shapes: world.shapes(),
        held: None,
        tips: ctx.home_tips.map(Some),
        faces: [None, None],
        touched: [None, None],
        phis: ctx.home_phis,
        gone: vec![None; world.objects.len()],
        gone_reported: vec![false; world.objects.len()],
        lost: false,
        ops: Vec::new(),
    };
    // Past the scene limit (reported already) the scene is not checked:
    // checking every pair of thousands of objects would take minutes.
    if world.objects.len() <= crate::program::MAX_OBJECTS {
        lowering.check_placement();
    }
    world.tasks.iter().map(|t| lowering.task(t)).collect()
}

impl Lowering<'_, '_> {
    fn task(&mut self, t: &TaskDecl) -> Task {
        self.lost = false;
        if t.steps.is_empty() {
            self.diagnostics.push(Diagnostic::new(
                Error::EmptyTask {
                    name: t.name.name.clone(),
                },
                t.name.span,
            ));
        }
        for step in &t.steps {
            self.step(step);
        }
        Task {
            name: t.name.name.clone(),
            span: t.span,
            ops: std::mem::take(&mut self.ops),
        }
    }

    /// Runs `f` with an evaluator over the current scene.
    fn eval<T>(&mut self, f: impl FnOnce(&mut Eval<'_>) -> T) -> T {
        let mut e = Eval {
            names: &self.world.names,
            rects: &self.rects,
            fixtures: &self.shapes,
            diagnostics: &mut *self.diagnostics,
        };
        f(&mut e)
    }

    /// A quantity of `dim` that must be positive.
    fn positive(&mut self, e: &super::ast::Expr, dim: Dim, context: &'static str) -> Option<f64> {
        self.eval(|v| v.bounded(e, dim, Bound::Positive, context))
    }

    /// Records an error about the state of the scene, unless the state is
    /// not known.
    fn state_error(&mut self, d: Diagnostic) {
        if !self.lost {
            self.diagnostics.push(d);
        }
    }

    fn push(
        &mut self,
        kind: crate::program::OpKind,
        span: Span,
        primitive: Option<Primitive>,
        duration: f64,
    ) {
        self.ops.push(Op {
            kind,
            span,
            primitive,
            duration,
        });
    }

    fn lookup(&mut self, name: &Ident, expected: NameKind) -> Option<usize> {
        let Some(entry) = self.world.names.get(&name.name) else {
            let suggestion = self.world.names.suggest(&name.name, &[expected]);
            self.diagnostics.push(Diagnostic::new(
                Error::UnknownName {
                    name: name.name.clone(),
                    expected,
                    suggestion,
                },
                name.span,
            ));
            return None;
        };
        let (found, id) = match entry.binding {
            Binding::Object(id) => (NameKind::Object, Some(id)),
            Binding::Fixture(id) => (NameKind::Fixture, Some(id)),
            Binding::Value(_) | Binding::Pending => (NameKind::Value, None),
            Binding::Broken => return None,
        };
        if found == expected {
            return id;
        }
        self.diagnostics.push(Diagnostic::new(
            Error::WrongKind {
                name: name.name.clone(),
                found,
                expected,
            },
            name.span,
        ));
        None
    }

    fn object(&mut self, name: &Ident) -> Option<ObjectId> {
        let id = self.lookup(name, NameKind::Object)?;
        if let Some(released) = self.gone.get(id).copied().flatten() {
            // Said once, at the first step that still uses it.
            if !self.gone_reported[id] {
                self.gone_reported[id] = true;
                let d = Diagnostic::new(
                    Error::ObjectGone {
                        object: name.name.clone(),
                    },
                    name.span,
                )
                .with_related(released, super::diag::Role::ReleasedHere);
                self.state_error(d);
            }
            return None;
        }
        Some(id)
    }

    fn fixture(&mut self, name: &Ident) -> Option<FixtureId> {
        self.lookup(name, NameKind::Fixture)
    }

    /// The held object, if it is `id`; otherwise reports that it is not held.
    fn holding(&mut self, id: ObjectId, name: &Ident, step: &'static str) -> Option<Held> {
        match self.held {
            Some(h) if h.object == id => Some(h),
            _ => {
                self.state_error(Diagnostic::new(
                    Error::NotHeld {
                        object: name.name.clone(),
                        step,
                    },
                    name.span,
                ));
                None
            }
        }
    }

    fn step(&mut self, step: &Step) {
        let tail = self.tail(step);
        let span = step.span;
        match &step.kind {
            StepKind::Broken => self.lost = true,
            StepKind::Approach { arms, target } => {
                let target_value = self.eval(|e| e.value(target));
                self.approach(arms.node, target_value, target.span, span, &tail, None);
            }
            StepKind::Retreat { arms, by } => {
                let by = match by {
                    Some(e) => self.positive(e, Dim::LENGTH, "a retreat distance"),
                    None => Some(defaults::RETREAT_DISTANCE),
                };
                if let Some(by) = by {
                    self.retreat(arms.node, by, &tail, span, None);
                }
            }
            StepKind::Wait { time } => {
                let t = self.positive(time, Dim::TIME, "a wait");
                if let Some(t) = t {
                    self.push(crate::program::OpKind::Wait, span, None, t);
                }
            }
            _ => self.object_step(step, &tail),
        }
    }

    /// A step about one object: its arguments are evaluated first, then the
    /// object (and fixture) looked up, so every mistake is reported.
    fn object_step(&mut self, step: &Step, tail: &Tail) {
        let at = |id, name| StepCtx {
            id,
            name,
            tail,
            span: step.span,
            primitive: None,
        };
        match &step.kind {
            StepKind::Grasp { object, force } => {
                let Some(id) = self.object(object) else {
                    return;
                };
                let head = force.as_ref().and_then(|f| {
                    self.positive(f, Dim::FORCE, "the grip force")
                        .map(|v| (v, f.span))
                });
                if head.is_some() && tail.force.is_some() {
                    self.diagnostics.push(Diagnostic::new(
                        Error::DuplicateClause {
                            clause: "with force",
                        },
                        tail.force.map_or(step.span, |(_, s)| s),
                    ));
                }
                self.grasp(at(id, object), head);
            }
            StepKind::Lift { object, by } => {
                let by = self.positive(by, Dim::LENGTH, "the lift height");
                if let (Some(id), Some(by)) = (self.object(object), by) {
                    let shift = Vec2::new(0.0, by);
                    self.carry_by(at(id, object), CarryKind::Lift, shift, 0.0);
                }
            }
            StepKind::Move { object, to } => {
                let to = self.eval(|e| e.point(to, "the goal of a move"));
                if let (Some(id), Some(to)) = (self.object(object), to) {
                    let turn = tail.rotate.unwrap_or(0.0);
                    self.carry_to(at(id, object), CarryKind::Move, to, turn);
                }
            }
            StepKind::Rotate { object, by } => {
                let by = self.eval(|e| e.quantity(by, Dim::ANGLE, "a rotation"));
                if let (Some(id), Some(by)) = (self.object(object), by) {
                    self.carry_by(at(id, object), CarryKind::Rotate, Vec2::zeros(), by);
                }
            }
            StepKind::Place { object, on } => {
                // On a fixture, or stacked on another object.
                let target = match self.world.names.get(&on.name).map(|e| &e.binding) {
                    Some(Binding::Object(_)) => self.object(on).map(ops::PlaceOn::Object),
                    _ => self.fixture(on).map(ops::PlaceOn::Fixture),
                };
                if let (Some(id), Some(target)) = (self.object(object), target) {
                    self.place(at(id, object), target, on);
                }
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
                let depth = self.positive(depth, Dim::LENGTH, "an insertion depth");
                let (Some((id, hole)), Some(depth)) =
                    (self.object_and_fixture(object, into), depth)
                else {
                    return;
                };
                if matches!(step.kind, StepKind::Insert { .. }) {
                    self.insert(at(id, object), hole, into, depth);
                } else {
                    self.pin_in_hole(at(id, object), hole, into, depth);
                }
            }
            StepKind::Release { object } => {
                if let Some(id) = self.object(object) {
                    self.release(at(id, object));
                }
            }
            StepKind::PickAndPlace { object, to } => {
                let to = self.eval(|e| e.point(to, "the goal of pick_and_place"));
                if let (Some(id), Some(to)) = (self.object(object), to) {
                    self.pick_and_place(at(id, object), to);
                }
            }
            StepKind::RotateTranslate { object, to, by } => {
                let (to, by) = self.eval(|e| {
                    (
                        e.point(to, "the goal of rotate_translate"),
                        e.quantity(by, Dim::ANGLE, "a rotation"),
                    )
                });
                if let (Some(id), Some(to), Some(by)) = (self.object(object), to, by) {
                    self.rotate_translate(at(id, object), to, by);
                }
            }
            StepKind::Broken
            | StepKind::Approach { .. }
            | StepKind::Retreat { .. }
            | StepKind::Wait { .. } => {}
        }
    }

    /// The object and the fixture a step names, when both are known (each
    /// unknown one is reported).
    fn object_and_fixture(
        &mut self,
        object: &Ident,
        fixture: &Ident,
    ) -> Option<(ObjectId, FixtureId)> {
        match (self.object(object), self.fixture(fixture)) {
            (Some(id), Some(f)) => Some((id, f)),
            _ => None,
        }
    }

    /// `approach ARMS to TARGET`, for a step or a primitive.
    fn approach(
        &mut self,
        arms: Arms,
        target: Value,
        target_span: Span,
        span: Span,
        tail: &clauses::Tail,
        primitive: Option<Primitive>,
    ) {
        if let Some(h) = self.held {
            let name = self.object_name(h.object);
            self.state_error(Diagnostic::new(Error::ArmsBusy { held: name }, span));
            return;
        }
        let sides = arms.sides();
        let mut goals = [None, None];
        match target {
            Value::Object(id) => {
                for &side in sides {
                    goals[side] = self.grasp_goal(id, side);
                }
            }
            Value::Point(p) => {
                if arms == Arms::Both {
                    self.diagnostics
                        .push(Diagnostic::new(Error::BothArmsOnePoint, target_span));
                    return;
                }
                for &side in sides {
                    goals[side] = Some(self.point_goal(p));
                }
            }
            Value::Poison => return,
            Value::Fixture(_) | Value::Scalar(..) => {
                let found = match target {
                    Value::Fixture(_) => super::diag::Shape::Fixture,
                    Value::Scalar(_, d) => super::diag::Shape::Quantity(d),
                    _ => super::diag::Shape::Word,
                };
                self.diagnostics.push(Diagnostic::new(
                    Error::Mismatch {
                        context: "the target of an approach",
                        expected: super::diag::Shape::Point,
                        found,
                        written: None,
                        unit: "",
                        bound: None,
                    },
                    target_span,
                ));
                return;
            }
        }
        self.move_tips(goals, span, tail, primitive, true);
    }

    fn object_name(&self, id: ObjectId) -> String {
        self.world
            .objects
            .get(id)
            .and_then(|o| o.as_ref())
            .map_or_else(|| "the object".to_string(), |o| o.name.clone())
    }
}
