//! Inserting a held object into a hole: the checks every insertion makes
//! (the object fits, the depth does, it is aligned and above the opening)
//! and the carry that pushes it in.

use super::super::ast::Ident;
use super::super::defaults::*;
use super::super::diag::{Diagnostic, Error};
use super::super::geometry::Rect;
use super::Lowering;
use super::ops::*;
use crate::program::{CarryKind, FixtureId, FixtureShape, ObjectId, Pose, Vec2};
use crate::span::Span;

impl Lowering<'_, '_> {
    /// The hole of fixture `hole`, with the checks every insertion makes:
    /// the object fits and the depth does.
    pub(super) fn hole_for(
        &mut self,
        id: ObjectId,
        name: &Ident,
        hole: FixtureId,
        hole_name: &Ident,
        depth: f64,
        span: Span,
    ) -> Option<(Vec2, f64, f64, f64)> {
        let shape = self.shapes[hole]?;
        let FixtureShape::Hole {
            top_center,
            width,
            depth: hole_depth,
        } = shape
        else {
            self.diagnostics.push(Diagnostic::new(
                Error::NotAHole {
                    fixture: hole_name.name.clone(),
                },
                hole_name.span,
            ));
            return None;
        };
        let rect = self.rect(id)?;
        // Upright, the object's width across the hole.
        let level = Rect {
            pose: Pose {
                angle: rect.pose.angle - off_upright(rect.pose.angle),
                ..rect.pose
            },
            ..rect
        };
        let b = level.bounds();
        let object_width = b.max.x - b.min.x;
        let mut ok = true;
        if object_width >= width {
            self.diagnostics.push(Diagnostic::new(
                Error::HoleTooNarrow {
                    object: name.name.clone(),
                    width: object_width,
                    hole: hole_name.name.clone(),
                    hole_width: width,
                },
                span,
            ));
            ok = false;
        }
        if depth > hole_depth + 1e-12 {
            self.diagnostics.push(Diagnostic::new(
                Error::HoleTooShallow {
                    depth,
                    hole: hole_name.name.clone(),
                    hole_depth,
                },
                span,
            ));
            ok = false;
        }
        ok.then_some((
            top_center,
            width - object_width,
            (b.max.y - b.min.y) / 2.0,
            hole_depth,
        ))
    }

    pub(super) fn insert(
        &mut self,
        s: StepCtx<'_>,
        hole: FixtureId,
        hole_name: &Ident,
        depth: f64,
    ) {
        let StepCtx { id, name, span, .. } = s;
        if self.holding(id, name, "insert").is_none() {
            return;
        }
        let Some((top, play, half_h, hole_depth)) =
            self.hole_for(id, name, hole, hole_name, depth, span)
        else {
            return;
        };
        let Some(rect) = self.rect(id) else { return };
        let t = off_upright(rect.pose.angle);
        if t.abs() > LEVEL_TOLERANCE {
            self.state_error(Diagnostic::new(
                Error::Tilted {
                    object: name.name.clone(),
                    angle: t,
                },
                span,
            ));
            return;
        }
        let offset = (rect.pose.position.x - top.x).abs();
        if offset > play / 2.0 {
            self.state_error(Diagnostic::new(
                Error::Misaligned {
                    object: name.name.clone(),
                    offset,
                    allowed: play / 2.0,
                },
                span,
            ));
            return;
        }
        // From above the rim, or already part way in: not from below.
        let bottom = rect.bounds().min.y;
        // Put inside the hole's walls by the step before (reported there),
        // it is not a second mistake.
        let inside = self.held.is_some_and(|h| h.overlapping);
        if bottom < top.y - hole_depth - REST_TOLERANCE && !inside {
            self.state_error(Diagnostic::new(
                Error::BelowTop {
                    object: name.name.clone(),
                    fixture: hole_name.name.clone(),
                },
                span,
            ));
            return;
        }
        let to = Pose {
            position: Vec2::new(rect.pose.position.x, top.y - depth + half_h),
            angle: rect.pose.angle,
        };
        self.carry(s, CarryKind::Insert, to, Some(hole));
    }
}
