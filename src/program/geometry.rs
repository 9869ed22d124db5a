//! Scene geometry every level reads the same way.

use super::Vec2;

/// The tip angle that points link 3 into a face with outward normal `n`
/// (world frame): the link's direction (sin φ, −cos φ) is −n.
pub fn phi_into(n: Vec2) -> f64 {
    (-n.x).atan2(n.y)
}

/// An angle brought into (−π, π].
pub fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI {
        a - std::f64::consts::TAU
    } else {
        a
    }
}
