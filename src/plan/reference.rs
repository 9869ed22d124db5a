//! Each link's local reference model, eq. (4) of the method, and the
//! reference input r_i that makes it follow the planned joint trajectory.
//!
//! The model of link i is a second-order system in its absolute angle,
//!
//! ```text
//!   d/dt [θ̂ ]   [  0     1  ] [θ̂ ]   [ 0  ]
//!        [θ̂̇] = [ −ω²  −2ζω ] [θ̂̇] + [ ω² ] r      (Â, B̂ of eq. (4))
//! ```
//!
//! so θ̂̈ = ω²(r − θ̂) − 2ζω θ̂̇. Inverting it along the plan (θ̂ = θ):
//!
//! ```text
//!   r = θ + (2ζ/ω) θ̇ + θ̈/ω²
//! ```
//!
//! Started on the plan's state, the model driven by this r reproduces θ(t).

use nalgebra::{Matrix2, Vector2, Vector3};

/// The reference model every link uses: natural frequency ω (rad/s) and
/// damping ratio ζ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceModel {
    pub omega: f64,
    pub zeta: f64,
}

impl ReferenceModel {
    /// Â of eq. (4).
    pub fn a(&self) -> Matrix2<f64> {
        let w = self.omega;
        Matrix2::new(0.0, 1.0, -w * w, -2.0 * self.zeta * w)
    }

    /// B̂ of eq. (4).
    pub fn b(&self) -> Vector2<f64> {
        Vector2::new(0.0, self.omega * self.omega)
    }

    /// The reference input of each of three links for a planned state.
    pub fn input(
        &self,
        theta: &Vector3<f64>,
        omega: &Vector3<f64>,
        alpha: &Vector3<f64>,
    ) -> Vector3<f64> {
        let w = self.omega;
        theta + omega * (2.0 * self.zeta / w) + alpha / (w * w)
    }

    /// The model's rate at state `x` = (θ̂, θ̂̇) under input `r`.
    pub fn rate(&self, x: &Vector2<f64>, r: f64) -> Vector2<f64> {
        self.a() * x + self.b() * r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_input_makes_the_model_follow_a_given_motion() {
        // θ(t) = sin(3t): the model's acceleration under r equals θ̈.
        let m = ReferenceModel {
            omega: 31.4,
            zeta: 0.9,
        };
        for t in [0.0, 0.3, 1.1] {
            let (th, w, a) = (
                (3.0f64 * t).sin(),
                3.0 * (3.0f64 * t).cos(),
                -9.0 * (3.0f64 * t).sin(),
            );
            let r = m.input(
                &Vector3::repeat(th),
                &Vector3::repeat(w),
                &Vector3::repeat(a),
            )[0];
            let rate = m.rate(&Vector2::new(th, w), r);
            assert!((rate[0] - w).abs() < 1e-12);
            assert!((rate[1] - a).abs() < 1e-9);
        }
    }
}
