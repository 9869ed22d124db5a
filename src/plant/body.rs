//! What the arms act on: rigid rectangular objects and the fixed boxes
//! (tables, the blocks of a hole) they can rest on and slide into.

use nalgebra::Vector2;

use crate::program::FixtureShape;

/// Rim width of each side block of a hole, m.
pub const HOLE_RIM_WIDTH: f64 = 0.05;
/// Thickness of the floor block under a hole's opening, m.
pub const HOLE_FLOOR_THICKNESS: f64 = 0.02;

/// A rigid rectangle in the plane, as the script declares it.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSpec {
    /// Name used in messages.
    pub name: String,
    /// Extent along the object's own x axis, m.
    pub width: f64,
    /// Extent along the object's own y axis, m.
    pub height: f64,
    /// kg; the moment of inertia is m·(w² + h²)/12.
    pub mass: f64,
    /// Initial pose and velocities.
    pub state: BodyState,
}

impl ObjectSpec {
    /// An object at rest at `position` turned by `angle` (rad, counterclockwise).
    pub fn new(
        name: &str,
        width: f64,
        height: f64,
        mass: f64,
        position: Vector2<f64>,
        angle: f64,
    ) -> ObjectSpec {
        ObjectSpec {
            name: name.to_string(),
            width,
            height,
            mass,
            state: BodyState {
                position,
                angle,
                ..BodyState::default()
            },
        }
    }

    /// Moment of inertia about the centre, kg·m².
    pub fn inertia(&self) -> f64 {
        self.mass * (self.width * self.width + self.height * self.height) / 12.0
    }
}

/// Pose and velocity of a rigid body in the plane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// Centre, m.
    pub position: Vector2<f64>,
    /// Counterclockwise from the world's x axis, rad.
    pub angle: f64,
    /// Velocity of the centre, m/s.
    pub velocity: Vector2<f64>,
    /// rad/s.
    pub omega: f64,
}

/// An axis-aligned solid box fixed in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixtureBox {
    pub min: Vector2<f64>,
    pub max: Vector2<f64>,
}

impl FixtureBox {
    /// The box between two corners (in any order).
    pub fn new(a: Vector2<f64>, b: Vector2<f64>) -> FixtureBox {
        FixtureBox {
            min: a.inf(&b),
            max: a.sup(&b),
        }
    }

    /// A table top: `width` wide, `thickness` thick, its top surface centred at
    /// `top_centre`.
    pub fn slab(top_centre: Vector2<f64>, width: f64, thickness: f64) -> FixtureBox {
        FixtureBox::new(
            Vector2::new(top_centre.x - width / 2.0, top_centre.y - thickness),
            Vector2::new(top_centre.x + width / 2.0, top_centre.y),
        )
    }

    /// The three blocks of a hole `width` wide and `depth` deep whose opening
    /// is centred at `top_centre`: left wall, right wall (each
    /// [`HOLE_RIM_WIDTH`] wide, from the floor's bottom up to the opening) and
    /// the floor ([`HOLE_FLOOR_THICKNESS`] thick) under the opening.
    pub fn hole(top_centre: Vector2<f64>, width: f64, depth: f64) -> [FixtureBox; 3] {
        let left_x = top_centre.x - width / 2.0;
        let right_x = top_centre.x + width / 2.0;
        let floor_top = top_centre.y - depth;
        let bottom = floor_top - HOLE_FLOOR_THICKNESS;
        [
            FixtureBox::new(
                Vector2::new(left_x - HOLE_RIM_WIDTH, bottom),
                Vector2::new(left_x, top_centre.y),
            ),
            FixtureBox::new(
                Vector2::new(right_x, bottom),
                Vector2::new(right_x + HOLE_RIM_WIDTH, top_centre.y),
            ),
            FixtureBox::new(
                Vector2::new(left_x, bottom),
                Vector2::new(right_x, floor_top),
            ),
        ]
    }

    /// The boxes of a script's fixture: a box is one, a hole its three
    /// ([`FixtureBox::hole`]), `width` wide if given (what the plant really
    /// has), else as the script says.
    pub fn of_shape(shape: &FixtureShape, width: Option<f64>) -> Vec<FixtureBox> {
        match *shape {
            FixtureShape::Box { min, max } => {
                vec![FixtureBox::new(
                    Vector2::new(min.x, min.y),
                    Vector2::new(max.x, max.y),
                )]
            }
            FixtureShape::Hole {
                top_center,
                width: written,
                depth,
            } => FixtureBox::hole(
                Vector2::new(top_center.x, top_center.y),
                width.unwrap_or(written),
                depth,
            )
            .to_vec(),
        }
    }

    /// The four corners, counterclockwise from `min`.
    pub fn corners(&self) -> [Vector2<f64>; 4] {
        [
            self.min,
            Vector2::new(self.max.x, self.min.y),
            self.max,
            Vector2::new(self.min.x, self.max.y),
        ]
    }

    pub(crate) fn is_valid(&self) -> bool {
        self.min
            .iter()
            .chain(self.max.iter())
            .all(|v| v.is_finite())
            && self.min.x < self.max.x
            && self.min.y < self.max.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hole_blocks_frame_the_opening() {
        let [left, right, floor] = FixtureBox::hole(Vector2::new(0.3, -0.7), 0.06, 0.05);
        assert!((left.max.x - 0.27).abs() < 1e-15 && (right.min.x - 0.33).abs() < 1e-15);
        assert!((left.min.x - (0.27 - HOLE_RIM_WIDTH)).abs() < 1e-15);
        assert!((left.max.y + 0.7).abs() < 1e-15 && (right.max.y + 0.7).abs() < 1e-15);
        assert!((floor.max.y + 0.75).abs() < 1e-15);
        assert!((floor.min.y + 0.75 + HOLE_FLOOR_THICKNESS).abs() < 1e-15);
        assert!((left.min.y - floor.min.y).abs() < 1e-15);
        assert!((floor.max.x - floor.min.x - 0.06).abs() < 1e-15);
    }

    #[test]
    fn object_inertia_is_that_of_a_plate() {
        let o = ObjectSpec::new("peg", 0.1, 0.3, 1.2, Vector2::zeros(), 0.0);
        assert!((o.inertia() - 1.2 * 0.1 / 12.0).abs() < 1e-15);
    }
}
