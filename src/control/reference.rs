//! A link's reference model, eq. (4)–(5), integrated exactly at the control
//! period.
//!
//! The model is ẍ̂ + 2ζω ẋ̂ + ω² x̂ = ω² r. Between two control ticks the
//! reference input is taken as the straight line from r_k to r_{k+1}
//! (first-order hold), because the planner's r is a smooth function sampled
//! at the ticks; the model's state then advances by the exact solution of
//! the linear system over one period,
//!
//! ```text
//!   z_{k+1} = Φ z_k + Γ₀ r_k + Γ₁ (r_{k+1} − r_k),
//! ```
//!
//! with Φ, Γ₀, Γ₁ read off the exponential of the augmented matrix
//! [[Â, B̂, 0], [0, 0, 1/T], [0, 0, 0]]·T. No Euler step: a constant r held
//! forever gives the model's analytic step response at every tick.

use nalgebra::{Matrix4, Vector2};

/// The exact one-period propagator of a reference model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discrete {
    /// ω, ζ and the period T the propagator was made for.
    pub omega: f64,
    pub zeta: f64,
    pub period: f64,
    phi: [[f64; 2]; 2],
    gamma0: [f64; 2],
    gamma1: [f64; 2],
}

/// A reference model's state (x̂, ẋ̂).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelState {
    pub position: f64,
    pub rate: f64,
}

impl Discrete {
    /// The propagator of the model with natural frequency `omega` (rad/s)
    /// and damping ratio `zeta` over one period `period` (s).
    pub fn new(omega: f64, zeta: f64, period: f64) -> Discrete {
        let w2 = omega * omega;
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0, 1.0, 0.0, 0.0,
            -w2, -2.0 * zeta * omega, w2, 0.0,
            0.0, 0.0, 0.0, 1.0 / period,
            0.0, 0.0, 0.0, 0.0,
        );
        let e = expm(&(a * period));
        Discrete {
            omega,
            zeta,
            period,
            phi: [[e[(0, 0)], e[(0, 1)]], [e[(1, 0)], e[(1, 1)]]],
            gamma0: [e[(0, 2)], e[(1, 2)]],
            gamma1: [e[(0, 3)], e[(1, 3)]],
        }
    }

    /// The model's acceleration at state `z` under input `r`.
    #[inline]
    pub fn acceleration(&self, z: &ModelState, r: f64) -> f64 {
        self.omega * self.omega * (r - z.position) - 2.0 * self.zeta * self.omega * z.rate
    }

    /// The state one period after `z`, the input going from `r` to `r_next`.
    #[inline]
    pub fn advance(&self, z: &ModelState, r: f64, r_next: f64) -> ModelState {
        let p = &self.phi;
        let dr = r_next - r;
        ModelState {
            position: p[0][0] * z.position
                + p[0][1] * z.rate
                + self.gamma0[0] * r
                + self.gamma1[0] * dr,
            rate: p[1][0] * z.position
                + p[1][1] * z.rate
                + self.gamma0[1] * r
                + self.gamma1[1] * dr,
        }
    }
}

/// The matrix exponential by scaling and squaring of a Taylor series: the
/// argument here is small (ω·T ≲ 1), so 18 terms after scaling to a norm
/// below ½ are exact to rounding.
fn expm(a: &Matrix4<f64>) -> Matrix4<f64> {
    let norm = a.abs().row_sum().max();
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 && squarings < 60 {
        scale *= 0.5;
        squarings += 1;
    }
    let x = a * scale;
    let mut term = Matrix4::identity();
    let mut sum = Matrix4::identity();
    for k in 1..=18 {
        term = term * x / k as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// (x̂, ẋ̂) as a vector, for callers doing linear algebra.
impl From<ModelState> for Vector2<f64> {
    fn from(z: ModelState) -> Vector2<f64> {
        Vector2::new(z.position, z.rate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_step_follows_the_analytic_response_at_every_tick() {
        // Critically damped: x(t) = r·(1 − (1 + ωt)·e^(−ωt)).
        let (w, t_s) = (31.4, 1e-3);
        let d = Discrete::new(w, 1.0, t_s);
        let mut z = ModelState::default();
        let mut worst: f64 = 0.0;
        for k in 1..=2000 {
            z = d.advance(&z, 0.7, 0.7);
            let t = k as f64 * t_s;
            let exact = 0.7 * (1.0 - (1.0 + w * t) * (-w * t).exp());
            let rate = 0.7 * w * w * t * (-w * t).exp();
            worst = worst
                .max((z.position - exact).abs())
                .max((z.rate - rate).abs());
            assert!(z.position.is_finite());
        }
        assert!(worst < 1e-12, "worst {worst:e}");
    }

    #[test]
    fn a_ramp_input_is_integrated_exactly_not_held() {
        // r = t from rest, underdamped: compare with a fine RK4 solution.
        let (w, zeta, t_s) = (20.0, 0.6, 2e-3);
        let d = Discrete::new(w, zeta, t_s);
        let mut z = ModelState::default();
        for k in 0..500 {
            let t = k as f64 * t_s;
            z = d.advance(&z, t, t + t_s);
        }
        let (mut x, mut v, h) = (0.0f64, 0.0f64, 1e-5);
        let f = |t: f64, x: f64, v: f64| (v, w * w * (t - x) - 2.0 * zeta * w * v);
        for k in 0..100_000 {
            let t = k as f64 * h;
            let k1 = f(t, x, v);
            let k2 = f(t + h / 2.0, x + h / 2.0 * k1.0, v + h / 2.0 * k1.1);
            let k3 = f(t + h / 2.0, x + h / 2.0 * k2.0, v + h / 2.0 * k2.1);
            let k4 = f(t + h, x + h * k3.0, v + h * k3.1);
            x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        assert!((z.position - x).abs() < 1e-10, "{} vs {x}", z.position);
        assert!((z.rate - v).abs() < 1e-9, "{} vs {v}", z.rate);
    }
}
