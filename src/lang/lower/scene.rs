//! The symbolic scene as the lowering sees it: where each object is, what
//! it rests on, and the checks that nothing overlaps or floats.

use super::super::defaults::*;
use super::super::diag::{Diagnostic, Error};
use super::super::geometry::{self, Rect, Surface};
use super::Lowering;
use super::ops::tilt;
use crate::program::ObjectId;
use crate::span::Span;

impl Lowering<'_, '_> {
    pub(super) fn rect(&self, id: ObjectId) -> Option<Rect> {
        self.rects.get(id).copied().flatten()
    }

    pub(super) fn mass(&self, id: ObjectId) -> Option<f64> {
        self.world.objects.get(id)?.as_ref().map(|o| o.mass)
    }

    /// Every surface something could rest on, except the top of `exclude`.
    /// Owners are numbered fixtures first, then objects.
    pub(super) fn surfaces(&self, exclude: ObjectId) -> Vec<Surface> {
        let mut out = Vec::new();
        for (i, shape) in self.shapes.iter().enumerate() {
            for s in shape.iter().flat_map(geometry::solids) {
                out.push(Surface {
                    y: s.max.y,
                    x_min: s.min.x,
                    x_max: s.max.x,
                    owner: i,
                });
            }
        }
        for (i, r) in self.rects.iter().enumerate() {
            if let Some(r) =
                r.filter(|r| i != exclude && tilt(r.pose.angle).abs() < LEVEL_TOLERANCE)
            {
                let b = r.bounds();
                out.push(Surface {
                    y: b.max.y,
                    x_min: b.min.x,
                    x_max: b.max.x,
                    owner: self.shapes.len() + i,
                });
            }
        }
        out
    }

    pub(super) fn owner_name(&self, owner: usize) -> String {
        let f = self.shapes.len();
        if owner < f {
            self.world.fixtures[owner]
                .as_ref()
                .map_or_else(String::new, |x| x.name.clone())
        } else {
            self.object_name(owner - f)
        }
    }

    /// The surface under `rect` and the gap down to it.
    pub(super) fn support(&self, id: ObjectId, rect: &Rect) -> Option<(Surface, f64)> {
        let s = geometry::support_below(rect, &self.surfaces(id))?;
        Some((s, rect.bounds().min.y - s.y))
    }

    pub(super) fn resting(&self, id: ObjectId) -> bool {
        self.rect(id)
            .and_then(|r| self.support(id, &r))
            .is_some_and(|(_, gap)| gap <= REST_TOLERANCE)
    }

    /// Reports every fixture and object that `rect` (object `id`) overlaps;
    /// of the other objects only those numbered from `others_from` on.
    pub(super) fn check_clear(
        &mut self,
        id: ObjectId,
        rect: &Rect,
        span: Span,
        others_from: usize,
    ) -> bool {
        let corners = rect.corners();
        let mut hits: Vec<(String, f64)> = Vec::new();
        for (i, shape) in self.shapes.iter().enumerate() {
            let depth = shape
                .iter()
                .flat_map(geometry::solids)
                .map(|s| geometry::penetration(&corners, &s.corners()))
                .fold(f64::NEG_INFINITY, f64::max);
            if depth > OVERLAP_TOLERANCE {
                hits.push((self.owner_name(i), depth));
            }
        }
        for (j, other) in self.rects.iter().enumerate().skip(others_from) {
            if let Some(o) = other.filter(|_| j != id) {
                let depth = geometry::penetration(&corners, &o.corners());
                if depth > OVERLAP_TOLERANCE {
                    hits.push((self.object_name(j), depth));
                }
            }
        }
        let object = self.object_name(id);
        let clear = hits.is_empty();
        for (other, depth) in hits {
            self.state_error(Diagnostic::new(
                Error::Overlap {
                    object: object.clone(),
                    other,
                    depth,
                },
                span,
            ));
        }
        clear
    }

    /// Objects start resting where they are put: not inside anything, not
    /// in the air.
    pub(super) fn check_placement(&mut self) {
        for id in 0..self.rects.len() {
            let (Some(rect), Some(object)) = (self.rect(id), self.world.objects[id].as_ref())
            else {
                continue;
            };
            let span = object.at_span;
            // Each pair of objects once.
            // Something put inside another thing is not also "floating".
            if self.check_clear(id, &rect, span, id + 1) {
                self.check_floating(id, &rect, span);
            }
        }
    }

    pub(super) fn check_floating(&mut self, id: ObjectId, rect: &Rect, span: Span) {
        let object = self.object_name(id);
        match self.support(id, rect) {
            None => self.state_error(Diagnostic::new(
                Error::Floating {
                    object,
                    drop: None,
                    full_depth: None,
                },
                span,
            )),
            Some((s, gap)) if gap > REST_TOLERANCE => {
                let onto = self.owner_name(s.owner);
                self.state_error(Diagnostic::new(
                    Error::Floating {
                        object,
                        drop: Some((gap, onto)),
                        full_depth: None,
                    },
                    span,
                ));
            }
            Some(_) => {}
        }
    }
}
