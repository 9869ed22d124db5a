//! Scene geometry every level reads the same way.

use super::Vec2;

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

#[cfg(test)]
mod tests {
    use super::wrap;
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
}
