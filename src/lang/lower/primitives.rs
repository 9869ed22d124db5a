//! The generic primitives (`pick_and_place`, `pin_in_hole`,
//! `rotate_translate`): each expands into the operations it stands for,
//! through the same checks as the steps a user could write instead.

use super::super::ast::{Arms, Ident};
use super::super::consteval::Value;
use super::super::defaults::{HOLE_CLEARANCE, LIFT_CLEARANCE, RETREAT_DISTANCE};
use super::super::diag::{Diagnostic, Error};
use super::super::geometry::Rect;
use super::Lowering;
use super::clauses::{Force, Tail};
use super::ops::{StepCtx, off_upright};
use crate::program::{CarryKind, FixtureId, Pose, Primitive, Vec2};

impl Lowering<'_, '_> {
    /// Approach and grasp with both arms, as a primitive does for a free object.
    fn take(&mut self, s: StepCtx<'_>) -> bool {
        if self.held.is_some_and(|h| h.object == s.id) {
            return true;
        }
        let approach_tail = Tail::default();
        self.approach(
            Arms::Both,
            Value::Object(s.id),
            s.name.span,
            s.span,
            &approach_tail,
            s.primitive,
        );
        let grasp_tail = Tail {
            duration: None,
            friction: s.tail.friction,
            force: s.tail.force,
            ..Tail::default()
        };
        self.grasp(s.with_tail(&grasp_tail), None);
        self.held.is_some_and(|h| h.object == s.id)
    }

    /// Release and retreat both arms, as a primitive ends.
    fn let_go(&mut self, s: StepCtx<'_>) {
        let tail = Tail::default();
        self.release(s.with_tail(&tail));
        self.retreat(Arms::Both, RETREAT_DISTANCE, &tail, s.span, s.primitive);
    }

    /// Lifts the held object straight up by `height`, with only the force of
    /// the primitive's own clause.
    fn lift_up(&mut self, s: StepCtx<'_>, height: f64) {
        let tail = force_only(s.tail);
        let lift = Vec2::new(0.0, height);
        self.carry_by(s.with_tail(&tail), CarryKind::Lift, lift, 0.0);
    }

    /// Carries the held object to `point` with the default clauses.
    fn move_over(&mut self, s: StepCtx<'_>, point: Vec2) {
        let tail = Tail::default();
        self.carry_to(s.with_tail(&tail), CarryKind::Move, point, 0.0);
    }

    pub(super) fn pick_and_place(&mut self, s: StepCtx<'_>, to: Vec2) {
        let s = s.within(Primitive::PickAndPlace);
        let (id, name, span) = (s.id, s.name, s.span);
        let Some(rect) = self.rect(id) else { return };
        // The goal must be a resting place on a fixture.
        let goal = Rect {
            pose: Pose {
                position: to,
                angle: rect.pose.angle,
            },
            ..rect
        };
        let Some(fixture) = self.resting_place(id, name, &goal, span) else {
            return;
        };
        if !self.take(s) {
            return;
        }
        let Some(rect) = self.rect(id) else { return };
        let bottom = rect.bounds().min.y;
        let goal_bottom = goal.bounds().min.y;
        let transport = bottom.max(goal_bottom) + LIFT_CLEARANCE;
        if transport > bottom + 1e-9 {
            self.lift_up(s, transport - bottom);
        }
        self.move_over(s, Vec2::new(to.x, to.y + (transport - goal_bottom)));
        let fixture_name = Ident {
            name: self.owner_name(fixture),
            span,
        };
        let tail = Tail::default();
        self.place(
            s.with_tail(&tail),
            super::ops::PlaceOn::Fixture(fixture),
            &fixture_name,
        );
        self.let_go(s);
    }

    /// The fixture `goal` rests on, or the diagnostic that says why it does
    /// not rest on one.
    fn resting_place(
        &mut self,
        id: usize,
        name: &Ident,
        goal: &Rect,
        span: crate::span::Span,
    ) -> Option<FixtureId> {
        let to = goal.pose.position;
        let error = match self.support(id, goal) {
            Some((s, _)) if s.owner >= self.shapes.len() => Error::StackOnObject {
                object: name.name.clone(),
                other: self.owner_name(s.owner),
            },
            Some((s, gap)) if gap.abs() <= 0.01 => return Some(s.owner),
            Some((s, gap)) => Error::NotRestingAt {
                object: name.name.clone(),
                support: Some((self.owner_name(s.owner), to.y - gap)),
            },
            None => Error::NotRestingAt {
                object: name.name.clone(),
                support: None,
            },
        };
        self.diagnostics.push(Diagnostic::new(error, span));
        None
    }

    pub(super) fn pin_in_hole(
        &mut self,
        s: StepCtx<'_>,
        hole: FixtureId,
        hole_name: &Ident,
        depth: f64,
    ) {
        let s = s.within(Primitive::PinInHole);
        let (id, name, span) = (s.id, s.name, s.span);
        let Some((top, ..)) = self.hole_for(id, name, hole, hole_name, depth, span) else {
            return;
        };
        let resting = self.resting(id);
        if !self.take(s) {
            return;
        }
        let Some(rect) = self.rect(id) else { return };
        let bottom = rect.bounds().min.y;
        let clear = top.y + HOLE_CLEARANCE;
        if resting || bottom < clear {
            self.lift_up(s, (bottom + LIFT_CLEARANCE).max(clear) - bottom);
        }
        let Some(rect) = self.rect(id) else { return };
        let half_now = rect.pose.position.y - rect.bounds().min.y;
        self.move_over(s, Vec2::new(top.x, clear + half_now));
        // Align: turn upright above the hole, bottom at the clearance.
        let Some(rect) = self.rect(id) else { return };
        let turn = -off_upright(rect.pose.angle);
        let level = Rect {
            pose: Pose {
                angle: rect.pose.angle + turn,
                ..rect.pose
            },
            ..rect
        };
        let half_level = level.pose.position.y - level.bounds().min.y;
        let aligned = Pose {
            position: Vec2::new(top.x, clear + half_level),
            angle: rect.pose.angle + turn,
        };
        let plain = Tail::default();
        self.carry(s.with_tail(&plain), CarryKind::Align, aligned, None);
        let insert_tail = force_only(s.tail);
        self.insert(s.with_tail(&insert_tail), hole, hole_name, depth);
        self.let_go(s);
    }

    pub(super) fn rotate_translate(&mut self, s: StepCtx<'_>, to: Vec2, by: f64) {
        let s = s.within(Primitive::RotateTranslate);
        let resting = self.resting(s.id);
        if !self.take(s) {
            return;
        }
        if resting {
            self.lift_up(s, LIFT_CLEARANCE);
        }
        let motion = Tail {
            duration: s.tail.duration,
            path: s.tail.path,
            force: s.tail.force,
            ..Tail::default()
        };
        self.carry_to(s.with_tail(&motion), CarryKind::Move, to, by);
    }
}

/// A tail with only the force of the primitive's own clause.
fn force_only(tail: &Tail) -> Tail {
    Tail {
        force: tail.force.filter(|(f, _)| matches!(f, Force::Constant(_))),
        ..Tail::default()
    }
}
