//! Plane geometry of the scene as the language sees it: the rectangles of
//! objects, the solids of fixtures, named points, faces, overlaps and what an
//! object rests on. Used for the static checks and to expand the generic
//! primitives; the simulated plant has its own contact geometry.

use super::defaults::{HOLE_FLOOR, HOLE_RIM, REST_TOLERANCE};
use crate::program::{ArmSide, FaceRef, FixtureShape, ObjectId, Pose, Vec2};

pub use crate::program::geometry::{phi_into, wrap};

/// A solid axis-aligned rectangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec2,
    pub max: Vec2,
}

impl Aabb {
    pub fn corners(&self) -> [Vec2; 4] {
        [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ]
    }
}

/// The solid parts of a fixture: a box is one; a hole is a left and a right
/// block and a floor.
pub fn solids(shape: &FixtureShape) -> Vec<Aabb> {
    match *shape {
        FixtureShape::Box { min, max } => vec![Aabb {
            min: Vec2::new(min.x.min(max.x), min.y.min(max.y)),
            max: Vec2::new(min.x.max(max.x), min.y.max(max.y)),
        }],
        FixtureShape::Hole {
            top_center: c,
            width,
            depth,
        } => {
            let (l, r) = (c.x - width / 2.0, c.x + width / 2.0);
            let bottom = c.y - depth;
            vec![
                Aabb {
                    min: Vec2::new(l - HOLE_RIM, bottom - HOLE_FLOOR),
                    max: Vec2::new(l, c.y),
                },
                Aabb {
                    min: Vec2::new(r, bottom - HOLE_FLOOR),
                    max: Vec2::new(r + HOLE_RIM, c.y),
                },
                Aabb {
                    min: Vec2::new(l, bottom - HOLE_FLOOR),
                    max: Vec2::new(r, bottom),
                },
            ]
        }
    }
}

/// A rectangle of size `w × h` at `pose`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub pose: Pose,
    pub width: f64,
    pub height: f64,
}

impl Rect {
    /// A point given in the rectangle's own frame, in the world.
    pub fn to_world(self, local: Vec2) -> Vec2 {
        let (s, c) = self.pose.angle.sin_cos();
        self.pose.position + Vec2::new(c * local.x - s * local.y, s * local.x + c * local.y)
    }

    /// A direction given in the rectangle's own frame, in the world.
    pub fn dir_to_world(&self, local: Vec2) -> Vec2 {
        let (s, c) = self.pose.angle.sin_cos();
        Vec2::new(c * local.x - s * local.y, s * local.x + c * local.y)
    }

    /// A world point in the rectangle's own frame.
    pub fn to_local(self, world: Vec2) -> Vec2 {
        let (s, c) = self.pose.angle.sin_cos();
        let d = world - self.pose.position;
        Vec2::new(c * d.x + s * d.y, -s * d.x + c * d.y)
    }

    pub fn corners(&self) -> [Vec2; 4] {
        let (hw, hh) = (self.width / 2.0, self.height / 2.0);
        [
            self.to_world(Vec2::new(-hw, -hh)),
            self.to_world(Vec2::new(hw, -hh)),
            self.to_world(Vec2::new(hw, hh)),
            self.to_world(Vec2::new(-hw, hh)),
        ]
    }

    /// The axis-aligned box around the rectangle.
    pub fn bounds(&self) -> Aabb {
        let c = self.corners();
        let mut min = c[0];
        let mut max = c[0];
        for p in &c[1..] {
            min = min.inf(p);
            max = max.sup(p);
        }
        Aabb { min, max }
    }

    /// The face whose outward normal points most towards the arm's side
    /// (−x for the left arm), at mid-height of that face.
    pub fn face_for(&self, object: ObjectId, side: ArmSide) -> FaceRef {
        let want = match side {
            ArmSide::Left => Vec2::new(-1.0, 0.0),
            ArmSide::Right => Vec2::new(1.0, 0.0),
        };
        let (hw, hh) = (self.width / 2.0, self.height / 2.0);
        let faces = [
            (Vec2::new(-hw, 0.0), Vec2::new(-1.0, 0.0)),
            (Vec2::new(hw, 0.0), Vec2::new(1.0, 0.0)),
            (Vec2::new(0.0, -hh), Vec2::new(0.0, -1.0)),
            (Vec2::new(0.0, hh), Vec2::new(0.0, 1.0)),
        ];
        let mut best = faces[0];
        for f in faces {
            if self.dir_to_world(f.1).dot(&want) > self.dir_to_world(best.1).dot(&want) {
                best = f;
            }
        }
        FaceRef {
            object,
            local_point: best.0,
            local_normal: best.1,
        }
    }

    /// Half the length of a face (along the face), given its outward normal.
    pub fn face_half_length(&self, local_normal: Vec2) -> f64 {
        if local_normal.x.abs() > 0.5 {
            self.height / 2.0
        } else {
            self.width / 2.0
        }
    }
}

/// Named points of a rectangle: `left`, `right`, `top`, `bottom`, `center`
/// and the four corners.
pub const RECT_POINTS: &[&str] = &[
    "center",
    "left",
    "right",
    "top",
    "bottom",
    "top_left",
    "top_right",
    "bottom_left",
    "bottom_right",
];

/// Named points of a hole: `center` and `top` (the middle of the opening),
/// `bottom` (the middle of its floor), `left` and `right` (the edges of the
/// opening).
pub const HOLE_POINTS: &[&str] = &["center", "top", "bottom", "left", "right"];

pub fn rect_point(rect: &Rect, member: &str) -> Option<Vec2> {
    let (hw, hh) = (rect.width / 2.0, rect.height / 2.0);
    let local = match member {
        "center" => Vec2::new(0.0, 0.0),
        "left" => Vec2::new(-hw, 0.0),
        "right" => Vec2::new(hw, 0.0),
        "top" => Vec2::new(0.0, hh),
        "bottom" => Vec2::new(0.0, -hh),
        "top_left" => Vec2::new(-hw, hh),
        "top_right" => Vec2::new(hw, hh),
        "bottom_left" => Vec2::new(-hw, -hh),
        "bottom_right" => Vec2::new(hw, -hh),
        _ => return None,
    };
    Some(rect.to_world(local))
}

pub fn fixture_point(shape: &FixtureShape, member: &str) -> Option<Vec2> {
    match *shape {
        FixtureShape::Box { .. } => {
            let b = solids(shape)[0];
            let rect = Rect {
                pose: Pose {
                    position: (b.min + b.max) / 2.0,
                    angle: 0.0,
                },
                width: b.max.x - b.min.x,
                height: b.max.y - b.min.y,
            };
            rect_point(&rect, member)
        }
        FixtureShape::Hole {
            top_center: c,
            width,
            depth,
        } => match member {
            "center" | "top" => Some(c),
            "bottom" => Some(Vec2::new(c.x, c.y - depth)),
            "left" => Some(Vec2::new(c.x - width / 2.0, c.y)),
            "right" => Some(Vec2::new(c.x + width / 2.0, c.y)),
            _ => None,
        },
    }
}

/// How deep two convex polygons overlap (the smallest push that separates
/// them), or a value ≤ 0 when they are apart. Separating-axis test.
pub fn penetration(a: &[Vec2; 4], b: &[Vec2; 4]) -> f64 {
    let mut depth = f64::INFINITY;
    for poly in [a, b] {
        for i in 0..4 {
            let edge = poly[(i + 1) % 4] - poly[i];
            let n = Vec2::new(-edge.y, edge.x);
            let len = n.norm();
            if len < 1e-15 {
                continue;
            }
            let n = n / len;
            let (amin, amax) = project(a, n);
            let (bmin, bmax) = project(b, n);
            let overlap = amax.min(bmax) - amin.max(bmin);
            depth = depth.min(overlap);
        }
    }
    depth
}

fn project(poly: &[Vec2; 4], n: Vec2) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in poly {
        let d = p.dot(&n);
        lo = lo.min(d);
        hi = hi.max(d);
    }
    (lo, hi)
}

/// A surface something can rest on: the top edge of a solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    pub y: f64,
    pub x_min: f64,
    pub x_max: f64,
    /// Index into the caller's list of owners.
    pub owner: usize,
}

/// The highest surface under `rect` (its top at or below the rectangle's
/// lowest point, allowing [`REST_TOLERANCE`]) whose span overlaps the
/// rectangle's footprint.
pub fn support_below(rect: &Rect, surfaces: &[Surface]) -> Option<Surface> {
    let b = rect.bounds();
    surfaces
        .iter()
        .filter(|s| s.x_max > b.min.x + 1e-9 && s.x_min < b.max.x - 1e-9)
        .filter(|s| s.y <= b.min.y + REST_TOLERANCE)
        .max_by(|a, c| a.y.total_cmp(&c.y))
        .copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x: f64, y: f64, angle: f64, w: f64, h: f64) -> Rect {
        Rect {
            pose: Pose::new(x, y, angle),
            width: w,
            height: h,
        }
    }

    #[test]
    fn overlap_depth_of_squares() {
        let a = rect(0.0, 0.0, 0.0, 2.0, 2.0).corners();
        let b = rect(1.5, 0.0, 0.0, 2.0, 2.0).corners();
        assert!((penetration(&a, &b) - 0.5).abs() < 1e-12);
        let c = rect(3.0, 0.0, 0.0, 2.0, 2.0).corners();
        assert!(penetration(&a, &c) < 0.0);
        // A diamond touching a square's side with its corner overlaps by
        // the corner's reach past the side.
        let d = rect(
            1.0 + 2f64.sqrt() - 0.1,
            0.0,
            std::f64::consts::FRAC_PI_4,
            2.0,
            2.0,
        );
        assert!((penetration(&a, &d.corners()) - 0.1).abs() < 1e-9);
    }

    #[test]
    fn frames_round_trip_and_faces_face_the_arms() {
        let r = rect(0.3, -0.7, 0.4, 0.1, 0.06);
        let p = Vec2::new(0.31, -0.69);
        assert!((r.to_world(r.to_local(p)) - p).norm() < 1e-15);
        let left = r.face_for(0, ArmSide::Left);
        assert_eq!(left.local_normal, Vec2::new(-1.0, 0.0));
        // Turned by more than 45 degrees, the bottom face looks right.
        let turned = rect(0.0, 0.0, 1.0, 0.1, 0.06);
        assert_eq!(
            turned.face_for(0, ArmSide::Right).local_normal,
            Vec2::new(0.0, -1.0)
        );
    }

    #[test]
    fn a_hole_is_two_blocks_and_a_floor() {
        let s = solids(&FixtureShape::Hole {
            top_center: Vec2::new(0.4, -0.78),
            width: 0.05,
            depth: 0.06,
        });
        assert_eq!(s.len(), 3);
        assert!((s[0].max.x - 0.375).abs() < 1e-12);
        assert!((s[1].min.x - 0.425).abs() < 1e-12);
        assert!((s[2].max.y - (-0.84)).abs() < 1e-12);
    }

    #[test]
    fn support_is_the_highest_surface_below() {
        let surfaces = [
            Surface {
                y: -0.9,
                x_min: 0.0,
                x_max: 1.0,
                owner: 0,
            },
            Surface {
                y: -0.76,
                x_min: 0.05,
                x_max: 0.55,
                owner: 1,
            },
        ];
        let on_table = rect(0.22, -0.70, 0.0, 0.08, 0.12);
        assert_eq!(
            support_below(&on_table, &surfaces).map(|s| s.owner),
            Some(1)
        );
        let off_table = rect(0.8, -0.70, 0.0, 0.08, 0.12);
        assert_eq!(
            support_below(&off_table, &surfaces).map(|s| s.owner),
            Some(0)
        );
    }
}
