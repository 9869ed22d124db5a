//! What the arms act on: rigid rectangular objects. The fixed boxes they
//! rest on and slide into are the scene's (`program::geometry::FixtureBox`).

use nalgebra::Vector2;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn object_inertia_is_that_of_a_plate() {
        let o = ObjectSpec::new("peg", 0.1, 0.3, 1.2, Vector2::zeros(), 0.0);
        assert!((o.inertia() - 1.2 * 0.1 / 12.0).abs() < 1e-15);
    }
}
