//! Scene geometry every level reads the same way.

use super::{FixtureShape, Vec2};

/// Rim width of each side block of a hole, m.
pub const HOLE_RIM_WIDTH: f64 = 0.05;
/// Thickness of the floor block under a hole's opening, m.
pub const HOLE_FLOOR_THICKNESS: f64 = 0.02;

/// The tip angle that points link 3 into a face with outward normal `n`
/// (world frame): the link's direction (sin φ, −cos φ) is −n.
pub fn phi_into(n: Vec2) -> f64 {
    (-n.x).atan2(n.y)
}

/// An angle brought into (−π, π] by whole turns; one already there is
/// returned as it is, to the last bit.
pub fn wrap(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        return angle;
    }
    let a = angle.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

/// An axis-aligned solid box fixed in the world: a fixture's box, or one
/// of a hole's three, as the planner, the plant and the watchdog see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixtureBox {
    pub min: Vec2,
    pub max: Vec2,
}

impl FixtureBox {
    /// The box between two corners (in any order).
    pub fn new(a: Vec2, b: Vec2) -> FixtureBox {
        FixtureBox {
            min: a.inf(&b),
            max: a.sup(&b),
        }
    }

    /// A table top: `width` wide, `thickness` thick, its top surface centred at
    /// `top_centre`.
    pub fn slab(top_centre: Vec2, width: f64, thickness: f64) -> FixtureBox {
        FixtureBox::new(
            Vec2::new(top_centre.x - width / 2.0, top_centre.y - thickness),
            Vec2::new(top_centre.x + width / 2.0, top_centre.y),
        )
    }

    /// The three blocks of a hole `width` wide and `depth` deep whose opening
    /// is centred at `top_centre`: left wall, right wall (each
    /// [`HOLE_RIM_WIDTH`] wide, from the floor's bottom up to the opening) and
    /// the floor ([`HOLE_FLOOR_THICKNESS`] thick) under the opening.
    pub fn hole(top_centre: Vec2, width: f64, depth: f64) -> [FixtureBox; 3] {
        let left_x = top_centre.x - width / 2.0;
        let right_x = top_centre.x + width / 2.0;
        let floor_top = top_centre.y - depth;
        let bottom = floor_top - HOLE_FLOOR_THICKNESS;
        [
            FixtureBox::new(
                Vec2::new(left_x - HOLE_RIM_WIDTH, bottom),
                Vec2::new(left_x, top_centre.y),
            ),
            FixtureBox::new(
                Vec2::new(right_x, bottom),
                Vec2::new(right_x + HOLE_RIM_WIDTH, top_centre.y),
            ),
            FixtureBox::new(Vec2::new(left_x, bottom), Vec2::new(right_x, floor_top)),
        ]
    }

    /// The boxes of a script's fixture: a box is one, a hole its three
    /// ([`FixtureBox::hole`]), `width` wide if given (what the plant really
    /// has), else as the script says.
    pub fn of_shape(shape: &FixtureShape, width: Option<f64>) -> Vec<FixtureBox> {
        match *shape {
            FixtureShape::Box { min, max } => {
                vec![FixtureBox::new(
                    Vec2::new(min.x, min.y),
                    Vec2::new(max.x, max.y),
                )]
            }
            FixtureShape::Hole {
                top_center,
                width: written,
                depth,
            } => FixtureBox::hole(
                Vec2::new(top_center.x, top_center.y),
                width.unwrap_or(written),
                depth,
            )
            .to_vec(),
        }
    }

    /// The four corners, counterclockwise from `min`.
    pub fn corners(&self) -> [Vec2; 4] {
        [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ]
    }

    /// Finite corners, and some extent on both axes.
    pub fn is_valid(&self) -> bool {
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
    use std::f64::consts::{PI, TAU};

    #[test]
    fn wrap_lands_in_the_half_open_turn_and_keeps_what_is_there() {
        for a in [0.0, 1e-17, -1e-5, 0.3, -3.0, PI, -PI + 1e-12] {
            assert_eq!(wrap(a).to_bits(), a.to_bits(), "{a}");
        }
        assert_eq!(wrap(-PI), PI);
        for a in [3.5, -3.5, 10.0, -10.0, 7.0 * PI, 1e6] {
            let w = wrap(a);
            assert!(w > -PI && w <= PI, "{a} → {w}");
            let turns = (a - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{a} → {w}");
        }
        assert!(wrap(f64::NAN).is_nan());
    }

    #[test]
    fn hole_blocks_frame_the_opening() {
        let [left, right, floor] = FixtureBox::hole(Vec2::new(0.3, -0.7), 0.06, 0.05);
        assert!((left.max.x - 0.27).abs() < 1e-15 && (right.min.x - 0.33).abs() < 1e-15);
        assert!((left.min.x - (0.27 - HOLE_RIM_WIDTH)).abs() < 1e-15);
        assert!((left.max.y + 0.7).abs() < 1e-15 && (right.max.y + 0.7).abs() < 1e-15);
        assert!((floor.max.y + 0.75).abs() < 1e-15);
        assert!((floor.min.y + 0.75 + HOLE_FLOOR_THICKNESS).abs() < 1e-15);
        assert!((left.min.y - floor.min.y).abs() < 1e-15);
        assert!((floor.max.x - floor.min.x - 0.06).abs() < 1e-15);
    }
}
