//! The operations a step decodes into, with the checks each one makes on the
//! scene and the change it makes to it. The generic primitives are built
//! from them in `primitives.rs`.

use super::super::ast::{Arms, Ident};
use super::super::defaults::*;
use super::super::diag::{Diagnostic, Error, Role};
use super::super::geometry::{self, Rect};
use super::clauses::{Force, Tail};
use super::{Held, Lowering};
use crate::program::{
    ArmSide, CarryKind, FaceRef, FixtureId, FixtureShape, ForceProfile, ObjectId, OpKind, PathKind,
    Pose, Primitive, TipGoal, Vec2,
};
use crate::span::Span;

/// Default duration of a motion over `distance` metres and `turn` radians.
fn motion_duration(distance: f64, turn: f64) -> f64 {
    (QUINTIC_PEAK * distance / SPEED_LIMIT)
        .max(QUINTIC_PEAK * turn.abs() / TURN_RATE_LIMIT)
        .max(MIN_DURATION)
}

/// How far `angle` is from the nearest multiple of 90°.
/// What a `place` sets the object down on.
#[derive(Debug, Clone, Copy)]
pub(super) enum PlaceOn {
    Fixture(FixtureId),
    Object(ObjectId),
}

pub(super) fn tilt(angle: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    geometry::wrap(angle - (angle / q).round() * q)
}

/// How far `angle` is from upright (the declared orientation, or upside
/// down: a rectangle looks the same turned half a turn).
pub(super) fn off_upright(angle: f64) -> f64 {
    let half = std::f64::consts::PI;
    geometry::wrap(angle - (angle / half).round() * half)
}

/// One step's business with one object: the object and its name as
/// written, the step's clauses and span, and the primitive the step expands,
/// if any.
#[derive(Clone, Copy)]
pub(super) struct StepCtx<'a> {
    pub id: ObjectId,
    pub name: &'a Ident,
    pub tail: &'a Tail,
    pub span: Span,
    pub primitive: Option<Primitive>,
}

impl<'a> StepCtx<'a> {
    /// The same step with other clauses.
    pub fn with_tail<'b>(self, tail: &'b Tail) -> StepCtx<'b>
    where
        'a: 'b,
    {
        StepCtx {
            id: self.id,
            name: self.name,
            tail,
            span: self.span,
            primitive: self.primitive,
        }
    }

    /// Every field, for a body that reads them all.
    pub fn parts(self) -> (ObjectId, &'a Ident, &'a Tail, Span, Option<Primitive>) {
        (self.id, self.name, self.tail, self.span, self.primitive)
    }

    /// The same step as part of the primitive `p`.
    pub fn within(self, p: Primitive) -> StepCtx<'a> {
        StepCtx {
            primitive: Some(p),
            ..self
        }
    }
}

impl Lowering<'_, '_> {
    /// Where a tip goes to grasp object `id` from `side`: the middle of the
    /// face that looks towards the arm, raised if needed so that the pad
    /// clears the surface the object rests on, backed off by the standoff.
    pub(super) fn grasp_goal(&self, id: ObjectId, side: ArmSide) -> Option<TipGoal> {
        let rect = self.rect(id)?;
        let mut face = rect.face_for(id, side);
        let level = tilt(rect.pose.angle).abs() < LEVEL_TOLERANCE;
        if level
            && face.local_normal.x.abs() > 0.5
            && let Some((s, _)) = self.support(id, &rect)
        {
            let lowest = s.y + self.ctx.pad_radius + PAD_CLEARANCE;
            let contact = rect.to_world(face.local_point);
            if contact.y < lowest {
                let top = rect.face_half_length(face.local_normal);
                let raise = (lowest - contact.y).min(top);
                face.local_point.y += raise * rect.pose.angle.cos().signum();
            }
        }
        Some(self.tip_goal(&rect, face, self.ctx.pad_radius + STANDOFF))
    }

    fn tip_goal(&self, rect: &Rect, face: FaceRef, gap: f64) -> TipGoal {
        let contact = rect.to_world(face.local_point);
        let normal = rect.dir_to_world(face.local_normal);
        TipGoal {
            point: contact + normal * gap,
            face: Some(face),
        }
    }

    /// A point to approach: if it lies on a face of an object, the tip stops
    /// at the standoff outside that face, ready to grasp it there.
    pub(super) fn point_goal(&self, p: Vec2) -> TipGoal {
        for (id, rect) in self.rects.iter().enumerate() {
            let Some(rect) = rect else { continue };
            let local = rect.to_local(p);
            let (hw, hh) = (rect.width / 2.0, rect.height / 2.0);
            // A named corner lies on two faces, give or take rounding.
            let (ehw, ehh) = (hw + 1e-9, hh + 1e-9);
            let faces = [
                (Vec2::new(-1.0, 0.0), -local.x - hw, local.y.abs() <= ehh),
                (Vec2::new(1.0, 0.0), local.x - hw, local.y.abs() <= ehh),
                (Vec2::new(0.0, -1.0), -local.y - hh, local.x.abs() <= ehw),
                (Vec2::new(0.0, 1.0), local.y - hh, local.x.abs() <= ehw),
            ];
            for (normal, off, within) in faces {
                if within && off.abs() < 1e-3 {
                    let on_face = local - normal * off;
                    let face = FaceRef {
                        object: id,
                        local_point: on_face,
                        local_normal: normal,
                    };
                    return self.tip_goal(rect, face, self.ctx.pad_radius + STANDOFF);
                }
            }
        }
        TipGoal {
            point: p,
            face: None,
        }
    }

    /// Moves the tips named in `goals` (approach or retreat).
    pub(super) fn move_tips(
        &mut self,
        goals: [Option<TipGoal>; 2],
        span: Span,
        tail: &Tail,
        primitive: Option<Primitive>,
        approach: bool,
    ) {
        let mut distance: f64 = 0.0;
        let mut turn: f64 = 0.0;
        let mut by = [None, None];
        for side in ArmSide::BOTH {
            if let (Some(goal), Some(tip)) = (goals[side], self.tips[side]) {
                distance = distance.max((goal.point - tip).norm());
                by[side] = Some(goal.point - tip);
            }
            let Some(goal) = goals[side] else { continue };
            self.tips[side] = Some(goal.point);
            // Link 3 turns to point into the face the tip goes to.
            if let Some(f) = goal.face
                && let Some(rect) = self.rect(f.object)
            {
                let phi = geometry::phi_into(rect.dir_to_world(f.local_normal));
                let delta = geometry::wrap(phi - self.phis[side]);
                turn = turn.max(delta.abs());
                self.phis[side] += delta;
            }
            if approach {
                self.faces[side] = goal.face;
                if goal.face.is_some() {
                    self.touched[side] = goal.face;
                }
            } else {
                // Backed away: no longer at a face (the direction of a next
                // retreat is kept in `touched`).
                self.faces[side] = None;
            }
        }
        let duration = tail
            .duration
            .map_or(motion_duration(distance, turn), |d| d.0);
        let path = tail.path.unwrap_or(PathKind::Quintic);
        let kind = if approach {
            OpKind::Approach { tips: goals, path }
        } else {
            OpKind::Retreat { by, path }
        };
        self.push(kind, span, primitive, duration);
    }

    /// Where a tip meets the face of `id` it is to grasp, or why it cannot.
    fn contact(
        &mut self,
        id: ObjectId,
        rect: &Rect,
        side: ArmSide,
        name: &Ident,
    ) -> Option<FaceRef> {
        if let Some(face) = self.faces[side].filter(|f| f.object == id) {
            return Some(face);
        }
        let tip = self.tips[side]?;
        let face = rect.face_for(id, side);
        let local = rect.to_local(tip);
        let n = face.local_normal;
        let t = Vec2::new(-n.y, n.x);
        let half_n = face.local_point.dot(&n);
        let half_t = rect.face_half_length(n);
        let off = local.dot(&n) - half_n;
        let along = local.dot(&t);
        let pad = self.ctx.pad_radius;
        if off >= -1e-9 && off <= pad + MAX_GRASP_GAP && along.abs() <= half_t + 1e-9 {
            return Some(FaceRef {
                object: id,
                local_point: n * half_n + t * along,
                local_normal: n,
            });
        }
        let beyond = (along.abs() - half_t).max(0.0);
        let distance = ((off.max(0.0)).powi(2) + beyond.powi(2)).sqrt() - pad;
        self.state_error(Diagnostic::new(
            Error::NotAtFace {
                object: name.name.clone(),
                arm: side.name(),
                distance: distance.max(0.0),
            },
            name.span,
        ));
        None
    }

    fn check_grip(&mut self, id: ObjectId, force: f64, friction: f64, span: Span) {
        let Some(mass) = self.mass(id) else { return };
        let weight = mass * self.ctx.gravity;
        // A weight or a grip beyond any finite number carries nothing.
        let finite = weight.is_finite() && force.is_finite();
        if !finite || 2.0 * friction * force < weight {
            self.diagnostics.push(Diagnostic::new(
                Error::WeakGrip {
                    object: self.object_name(id),
                    force,
                    friction,
                    mass,
                    weight,
                    needed: weight / (2.0 * friction),
                    default_friction: self.ctx.friction,
                },
                span,
            ));
        }
    }

    pub(super) fn grasp(&mut self, s: StepCtx<'_>, head_force: Option<(f64, Span)>) {
        let (id, name, tail, span, primitive) = s.parts();
        if let Some(h) = self.held {
            if h.object == id {
                let d = Diagnostic::new(
                    Error::AlreadyHeld {
                        object: name.name.clone(),
                    },
                    name.span,
                )
                .with_related(h.span, Role::GraspedHere);
                self.state_error(d);
            } else {
                let held = self.object_name(h.object);
                self.state_error(Diagnostic::new(Error::ArmsBusy { held }, name.span));
            }
            return;
        }
        let (Some(rect), Some(object)) = (self.rect(id), self.world.objects[id].as_ref()) else {
            self.lost = true;
            return;
        };
        let friction = tail
            .friction
            .or(object.friction)
            .unwrap_or(self.ctx.friction);
        let weight = object.mass * self.ctx.gravity;
        let (force, force_span) = match (head_force, tail.force) {
            (Some(f), _) => f,
            (None, Some((Force::Constant(f), s))) => (f, s),
            (None, Some((Force::Ramp { to, .. }, s))) => {
                // A grasp squeezes up to one force over its second half: the
                // ramp is the mistake. The grasp still happens, to the force
                // the ramp ends at, so that the steps after it hold the object.
                self.diagnostics.push(Diagnostic::new(
                    Error::ClauseNotAllowed {
                        clause: "with force ramp",
                        step: "grasp",
                    },
                    s,
                ));
                (to, s)
            }
            (None, None) => (
                (GRIP_SAFETY * weight / (2.0 * friction)).max(MIN_GRIP),
                span,
            ),
        };
        let approached = ArmSide::BOTH
            .iter()
            .any(|s| self.faces[*s].is_some_and(|f| f.object == id));
        let contacts = if approached {
            let l = self.contact(id, &rect, ArmSide::Left, name);
            let r = self.contact(id, &rect, ArmSide::Right, name);
            l.zip(r)
        } else {
            let l = self.contact_quiet(id, &rect, ArmSide::Left);
            let r = self.contact_quiet(id, &rect, ArmSide::Right);
            if l.is_none() || r.is_none() {
                self.state_error(Diagnostic::new(
                    Error::NotApproached {
                        object: name.name.clone(),
                    },
                    name.span,
                ));
            }
            l.zip(r)
        };
        self.check_grip(id, force, friction, force_span);
        let Some((l, r)) = contacts else {
            self.lost = true;
            return;
        };
        let contacts = [l, r];
        for side in ArmSide::BOTH {
            let c = contacts[side];
            self.tips[side] = Some(self.tip_goal(&rect, c, self.ctx.pad_radius).point);
            self.faces[side] = Some(c);
            self.touched[side] = Some(c);
            let phi = geometry::phi_into(rect.dir_to_world(c.local_normal));
            self.phis[side] += geometry::wrap(phi - self.phis[side]);
        }
        self.held = Some(Held {
            object: id,
            span,
            force,
            friction,
            contacts,
            overlapping: false,
        });
        let duration = tail.duration.map_or(GRASP_DURATION, |d| d.0);
        self.push(
            OpKind::Grasp {
                object: id,
                pose: rect.pose,
                contacts,
                force,
                friction,
            },
            span,
            primitive,
            duration,
        );
    }

    /// Like `contact`, without reporting.
    fn contact_quiet(&mut self, id: ObjectId, rect: &Rect, side: ArmSide) -> Option<FaceRef> {
        let n = self.diagnostics.len();
        let lost = self.lost;
        self.lost = true;
        let dummy = Ident {
            name: String::new(),
            span: Span::default(),
        };
        let c = self.contact(id, rect, side, &dummy);
        self.lost = lost;
        self.diagnostics.truncate(n);
        c
    }

    pub(super) fn carry_by(&mut self, s: StepCtx<'_>, kind: CarryKind, shift: Vec2, turn: f64) {
        let id = s.id;
        let Some(from) = self.rect(id).map(|r| r.pose.position) else {
            return;
        };
        self.carry_to(s, kind, from + shift, turn);
    }

    pub(super) fn carry_to(&mut self, s: StepCtx<'_>, kind: CarryKind, point: Vec2, turn: f64) {
        let id = s.id;
        let Some(from) = self.rect(id).map(|r| r.pose) else {
            return;
        };
        let to = Pose {
            position: point,
            angle: from.angle + turn,
        };
        self.carry(s, kind, to, None);
    }

    /// Moves the held object `id` to `to` along a path, tips following.
    pub(super) fn carry(
        &mut self,
        s: StepCtx<'_>,
        kind: CarryKind,
        to: Pose,
        fixture: Option<FixtureId>,
    ) {
        let (id, name, tail, span, primitive) = s.parts();
        let verb = match kind {
            CarryKind::Lift => "lift",
            CarryKind::Move => "move",
            CarryKind::Rotate | CarryKind::Align => "rotate",
            CarryKind::Place => "place",
            CarryKind::Insert => "insert",
        };
        let Some(mut held) = self.holding(id, name, verb) else {
            return;
        };
        let Some(rect) = self.rect(id) else { return };
        let from = rect.pose;
        let duration = tail.duration.map_or_else(
            || motion_duration((to.position - from.position).norm(), to.angle - from.angle),
            |d| d.0,
        );
        let force = match tail.force {
            Some((Force::Constant(f), s)) => {
                self.check_grip(id, f, held.friction, s);
                ForceProfile::constant(f)
            }
            Some((Force::Ramp { from, to, over }, s)) => {
                self.check_grip(id, from.min(to), held.friction, s);
                if over > duration + 1e-12 {
                    let mut d = Diagnostic::new(Error::RampTooLong { over, duration }, s);
                    if let Some((_, ds)) = tail.duration {
                        d = d.with_related(ds, Role::StepLastsHere);
                    }
                    self.diagnostics.push(d);
                }
                ForceProfile {
                    start: from,
                    end: to,
                    ramp: over.min(duration),
                }
            }
            None => ForceProfile::constant(held.force),
        };
        held.force = force.end;
        for phi in &mut self.phis {
            *phi += to.angle - from.angle;
        }
        let moved = Rect { pose: to, ..rect };
        // What rests on it now loses its support when it moves.
        let riding: Vec<ObjectId> = (0..self.rects.len())
            .filter(|&k| k != id && self.rests_on(k, id))
            .collect();
        // Into a fixture or another object is a mistake of this step (a
        // place has checked where it sets down already).
        if kind != CarryKind::Place && !self.check_clear(id, &moved, span, 0) {
            held.overlapping = true;
        }
        self.rects[id] = Some(moved);
        let mut fallen = Vec::new();
        for k in riding {
            self.fall(k, span, Some(id));
            fallen.push((k, self.rect(k).map(|r| r.pose)));
        }
        let rests = self
            .support(id, &moved)
            .is_some_and(|(_, gap)| gap <= REST_TOLERANCE);
        for side in ArmSide::BOTH {
            let c = held.contacts[side];
            self.tips[side] = Some(self.tip_goal(&moved, c, self.ctx.pad_radius).point);
        }
        self.held = Some(held);
        self.push(
            OpKind::Carry {
                kind,
                object: id,
                from,
                to,
                path: tail.path.unwrap_or(PathKind::Quintic),
                force,
                fixture,
                rests,
                fallen,
            },
            span,
            primitive,
            duration,
        );
    }

    /// `place OBJ on TARGET`: lowers the held object straight down onto the
    /// top of a box fixture or of another object.
    pub(super) fn place(&mut self, s: StepCtx<'_>, on: PlaceOn, fixture_name: &Ident) {
        let StepCtx { id, name, span, .. } = s;
        if self.holding(id, name, "place").is_none() {
            return;
        }
        let Some(rect) = self.rect(id) else { return };
        let (min, max, fixture) = match on {
            PlaceOn::Fixture(fixture) => {
                let Some(shape) = self.shapes[fixture] else {
                    return;
                };
                let FixtureShape::Box { min, max } = shape else {
                    self.diagnostics.push(Diagnostic::new(
                        Error::PlaceOnHole {
                            fixture: fixture_name.name.clone(),
                        },
                        fixture_name.span,
                    ));
                    return;
                };
                (min, max, Some(fixture))
            }
            // Stacking: on the top of another object, which must be level.
            PlaceOn::Object(other) => {
                if other == id {
                    self.diagnostics.push(Diagnostic::new(
                        Error::PlaceOnItself {
                            object: name.name.clone(),
                        },
                        fixture_name.span,
                    ));
                    return;
                }
                let Some(base) = self.rect(other) else { return };
                if tilt(base.pose.angle).abs() > LEVEL_TOLERANCE {
                    self.state_error(Diagnostic::new(
                        Error::TiltedBase {
                            object: fixture_name.name.clone(),
                            angle: tilt(base.pose.angle),
                        },
                        fixture_name.span,
                    ));
                    return;
                }
                let b = base.bounds();
                (b.min, b.max, None)
            }
        };
        let x = rect.pose.position.x;
        if x < min.x || x > max.x {
            self.state_error(Diagnostic::new(
                Error::OffFixture {
                    object: name.name.clone(),
                    fixture: fixture_name.name.clone(),
                    x,
                    min: min.x,
                    max: max.x,
                },
                span,
            ));
            return;
        }
        let b = rect.bounds();
        if b.min.y < max.y - REST_TOLERANCE {
            self.state_error(Diagnostic::new(
                Error::BelowTop {
                    object: name.name.clone(),
                    fixture: fixture_name.name.clone(),
                },
                span,
            ));
            return;
        }
        let t = tilt(rect.pose.angle);
        if t.abs() > LEVEL_TOLERANCE {
            self.diagnostics.push(Diagnostic::new(
                Error::TiltedPlace {
                    object: name.name.clone(),
                    angle: t,
                },
                span,
            ));
        }
        let drop = b.min.y - max.y;
        let to = Pose {
            position: rect.pose.position - Vec2::new(0.0, drop),
            angle: rect.pose.angle,
        };
        let _ = self.check_clear(id, &Rect { pose: to, ..rect }, span, 0);
        self.carry(s, CarryKind::Place, to, fixture);
    }

    pub(super) fn release(&mut self, s: StepCtx<'_>) {
        let (id, name, tail, span, primitive) = s.parts();
        let Some(held) = self.holding(id, name, "release") else {
            return;
        };
        self.held = None;
        let duration = tail.duration.map_or(RELEASE_DURATION, |d| d.0);
        // Let go inside something: one error, unless the step that put it
        // there has said so.
        let clear = held.overlapping
            || self
                .rect(id)
                .is_none_or(|rect| self.check_clear(id, &rect, span, 0));
        let Some(rect) = self.rect(id) else { return };
        for side in ArmSide::BOTH {
            let c = held.contacts[side];
            let open = self.ctx.pad_radius + STANDOFF;
            self.tips[side] = Some(self.tip_goal(&rect, c, open).point);
        }
        if clear && !held.overlapping {
            self.fall(id, span, None);
        }
        let rest = self.rect(id).map(|r| r.pose);
        self.push(
            OpKind::Release {
                object: id,
                force: held.force,
                rest,
            },
            span,
            primitive,
            duration,
        );
    }

    /// Whether object `k` rests on object `id`.
    pub(super) fn rests_on(&self, k: ObjectId, id: ObjectId) -> bool {
        let owner = self.shapes.len() + id;
        self.rect(k)
            .and_then(|r| self.support(k, &r))
            .is_some_and(|(s, gap)| s.owner == owner && gap <= REST_TOLERANCE)
    }

    /// Object `id`, let go at step `span` or left without support by the
    /// move of object `under`, falls onto whatever is under it; a drop of
    /// more than [`DROP_WARNING`] (or any, when its support went) is
    /// reported there.
    pub(super) fn fall(&mut self, id: ObjectId, span: Span, under: Option<ObjectId>) {
        let Some(rect) = self.rect(id) else { return };
        let object = self.object_name(id);
        let support = self.support(id, &rect);
        let drop = support.map(|(s, gap)| (gap.max(0.0), self.owner_name(s.owner)));
        if let Some(under) = under {
            let under = self.object_name(under);
            if support.is_none_or(|(_, gap)| gap > REST_TOLERANCE) {
                self.diagnostics.push(Diagnostic::new(
                    Error::Unsupported {
                        object,
                        under,
                        drop,
                    },
                    span,
                ));
            }
        } else if let Some((s, gap)) = support {
            // More than 2 cm, not 2 cm give or take a rounding.
            if gap > DROP_WARNING * (1.0 + 1e-9) {
                // Part way into a hole: the depth that reaches its floor.
                let full_depth = match self.shapes.get(s.owner).copied().flatten() {
                    Some(FixtureShape::Hole {
                        top_center, depth, ..
                    }) if rect.bounds().min.y < top_center.y => Some(depth),
                    _ => None,
                };
                self.diagnostics.push(Diagnostic::new(
                    Error::Floating {
                        object,
                        drop: drop.clone(),
                        full_depth,
                    },
                    span,
                ));
            }
        } else {
            self.diagnostics.push(Diagnostic::new(
                Error::Floating {
                    object,
                    drop: None,
                    full_depth: None,
                },
                span,
            ));
        }
        match support {
            Some((_, gap)) => {
                let pose = Pose {
                    position: rect.pose.position - Vec2::new(0.0, gap.max(0.0)),
                    ..rect.pose
                };
                self.rects[id] = Some(Rect { pose, ..rect });
            }
            None => {
                // It falls out of the scene: later steps cannot use it.
                self.rects[id] = None;
                if let Some(g) = self.gone.get_mut(id) {
                    *g = Some(span);
                }
            }
        }
    }

    pub(super) fn retreat(
        &mut self,
        arms: Arms,
        by: f64,
        tail: &Tail,
        span: Span,
        primitive: Option<Primitive>,
    ) {
        if let Some(h) = self.held {
            let held = self.object_name(h.object);
            self.state_error(Diagnostic::new(Error::ArmsBusy { held }, span));
            return;
        }
        let sides = arms.sides();
        let mut goals = [None, None];
        for &side in sides {
            let Some(tip) = self.tips[side] else { continue };
            // Straight back from the face the tip last touched, else up.
            let dir = self.touched[side]
                .and_then(|f| self.rect(f.object).map(|r| r.dir_to_world(f.local_normal)))
                .unwrap_or(Vec2::new(0.0, 1.0));
            goals[side] = Some(TipGoal {
                point: tip + dir * by,
                face: None,
            });
        }
        self.move_tips(goals, span, tail, primitive, false);
    }
}
