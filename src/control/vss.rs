//! The local controller of one link: model-reference sliding-mode control,
//! eq. (6)–(16) of the method, in the form derived in docs/control.md.
//!
//! Link i's own model is M_ii·θ̈_i = u_i + w_i: u_i is the generalized force
//! on its absolute angle and w_i everything else (gravity, the tip force's
//! share, the coupling to the other links, joint friction, model error).
//! With e = x̂ − θ and σ = ė + λ·e, the equivalent-control law
//!
//! ```text
//!   u_i = M_ii·(ẍ̂ + λ·ė) + ŵ_i + δ_i·sat(σ/φ_i)
//! ```
//!
//! gives σ̇ = (ŵ_i − w_i)/M_ii − (δ_i/M_ii)·sat(σ/φ_i): the reaching condition
//! σ·σ̇ < 0 holds outside the layer whenever δ_i exceeds what ŵ_i leaves out.
//! ŵ_i is the interaction compensation of eq. (16): gravity and the tip
//! force's share depend on the link's own angle alone, and the coupling to
//! the other links comes as the planned input (reference information).
//!
//! Everything a controller may use is in [`LinkInput`] and its own
//! [`LinkConstants`]: the step function cannot see another link or the plant.

use nalgebra::Vector2;

use super::reference::{Discrete, ModelState};

/// What a link knows about itself, fixed for the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkConstants {
    /// M_ii, the constant diagonal of the mass matrix in absolute angles, kg·m².
    pub inertia: f64,
    /// g·γ_i: gravity acts on θ_i as −g·γ_i·sin θ_i, N·m.
    pub gravity_moment: f64,
    /// L_i, m: the tip force F enters as L_i·(F_x cos θ_i + F_y sin θ_i).
    pub length: f64,
}

/// Which law a link controller applies (Level III picks it from the
/// script's `controller vss { law }`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// u = M(ẍ̂ + λė) + ŵ + δ·sat(σ/φ).
    Equivalent,
    /// Eq. (9) with the gains of eq. (11)–(13) and δ of eq. (15), sgn()
    /// switching, the bracketed sums of (11)–(12) taken in absolute value.
    Literal,
}

/// The tuning of a link controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// λ of σ = ė + λe, 1/s.
    pub surface: f64,
    /// κ of the layer width φ_i = κ·δ_i·T_s/M_ii; 0 is pure switching.
    pub boundary: f64,
    pub law: Law,
    /// Whether ŵ_i (gravity, tip force, feedforward) is cancelled; which
    /// tip force it cancels is Level III's to route.
    pub compensate: bool,
}

/// A measured angle with its sine and cosine, read together: gravity and
/// the tip force act on a link through them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angle {
    /// rad.
    pub rad: f64,
    pub sin: f64,
    pub cos: f64,
}

impl Angle {
    pub fn new(rad: f64) -> Angle {
        let (sin, cos) = crate::model::sin_cos(rad);
        Angle { rad, sin, cos }
    }
}

impl Default for Angle {
    fn default() -> Angle {
        Angle::new(0.0)
    }
}

/// What Level III hands link i at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkInput {
    /// The link's own measured absolute angle and rate (rad/s).
    pub theta: Angle,
    pub omega: f64,
    /// The reference input r_i now and at the next tick, rad.
    pub reference: f64,
    pub reference_next: f64,
    /// The planned coupling input: what the plan needs on this link beyond
    /// its own inertia, gravity and tip force, N·m.
    pub feedforward: f64,
    /// The force on the arm's tip, N (routed from the tip sensor).
    pub tip_force: Vector2<f64>,
    /// Δ_i, the bound of what the compensation leaves out, rad/s².
    pub bound: f64,
}

/// What a link controller did at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkOutput {
    /// u_i, N·m.
    pub input: f64,
    pub sigma: f64,
    /// The reference model's state at this tick.
    pub model: ModelState,
    /// φ_i, rad/s.
    pub boundary: f64,
}

/// One link's controller and its reference model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkController {
    constants: LinkConstants,
    gains: Gains,
    model: Discrete,
    state: ModelState,
}

#[inline]
fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

#[inline]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl LinkController {
    /// A controller whose reference model starts at (θ, θ̇).
    pub fn new(
        constants: LinkConstants,
        gains: Gains,
        model: Discrete,
        theta: f64,
        omega: f64,
    ) -> LinkController {
        LinkController {
            constants,
            gains,
            model,
            state: ModelState {
                position: theta,
                rate: omega,
            },
        }
    }

    pub fn model_state(&self) -> ModelState {
        self.state
    }

    /// The link's input for this tick; the reference model moves on to the
    /// next tick.
    #[inline]
    pub fn step(&mut self, input: &LinkInput) -> LinkOutput {
        let c = &self.constants;
        let g = &self.gains;
        let z = self.state;
        let e = z.position - input.theta.rad;
        let e_dot = z.rate - input.omega;
        let sigma = e_dot + g.surface * e;
        let delta = c.inertia * input.bound;
        let (u, phi) = match g.law {
            Law::Equivalent => {
                let (s, c_th) = (input.theta.sin, input.theta.cos);
                let compensation = if g.compensate {
                    c.gravity_moment * s
                        - c.length * (input.tip_force.x * c_th + input.tip_force.y * s)
                        + input.feedforward
                } else {
                    0.0
                };
                let phi = g.boundary * delta * self.model.period / c.inertia;
                let switch = if phi > 0.0 {
                    sat(sigma / phi)
                } else {
                    sgn(sigma)
                };
                let accel = self.model.acceleration(&z, input.reference);
                (
                    c.inertia * (accel + g.surface * e_dot) + compensation + delta * switch,
                    phi,
                )
            }
            Law::Literal => (self.literal(input, e, e_dot, sigma), 0.0),
        };
        self.state = self
            .model
            .advance(&z, input.reference, input.reference_next);
        LinkOutput {
            input: u,
            sigma,
            model: z,
            boundary: phi,
        }
    }

    /// Eq. (9) with (11)–(13) and (15) for Â = [[0, 1], [−ω², −2ζω]],
    /// B̂ = (0, ω²), A = [[0, 1], [a₂₁, 0]] with a₂₁ = −g·γ·sin θ/(M·θ),
    /// B = (0, 1/M) and C = (λ, 1), so (C·B)⁻¹ = M.
    fn literal(&self, input: &LinkInput, e: f64, e_dot: f64, sigma: f64) -> f64 {
        let c = &self.constants;
        let lambda = self.gains.surface;
        let (w, zeta) = (self.model.omega, self.model.zeta);
        let m = c.inertia;
        let a21 = if input.theta.rad.abs() > 1e-9 {
            -c.gravity_moment * input.theta.sin / (m * input.theta.rad)
        } else {
            -c.gravity_moment / m
        };
        // Σ_j c_j·â_jℓ and Σ_j c_j·(â_jℓ − a_jℓ), ℓ = 1, 2.
        let ke = [-w * w, lambda - 2.0 * zeta * w];
        let kx = [-w * w - a21, -2.0 * zeta * w];
        let es = [e, e_dot];
        let xs = [input.theta.rad, input.omega];
        let mut u = 0.0;
        for l in 0..2 {
            u += m * ke[l].abs() * sgn(es[l] * sigma) * es[l];
            u += m * kx[l].abs() * sgn(xs[l] * sigma) * xs[l];
        }
        u += m * w * w * sgn(input.reference * sigma) * input.reference;
        u + input.bound * m * (1.0 + lambda * lambda).sqrt() * sgn(sigma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single link M·θ̈ = u + w(t) under the controller at 1 kHz, the
    /// plant integrated finely with the input held.
    fn single_link(law: Law, boundary: f64, theta0: f64) -> (Vec<f64>, Vec<f64>, f64, f64) {
        let (m, period, substeps) = (0.05, 1e-3, 50);
        let constants = LinkConstants {
            inertia: m,
            gravity_moment: 0.0,
            length: 0.3,
        };
        let gains = Gains {
            surface: 20.0,
            boundary,
            law,
            compensate: true,
        };
        let model = Discrete::new(31.4, 1.0, period);
        let mut c = LinkController::new(constants, gains, model, 0.0, 0.0);
        let bound = 40.0;
        let (mut th, mut om) = (theta0, 0.0);
        let (mut sigmas, mut layers) = (Vec::new(), Vec::new());
        for k in 0..3000 {
            let t = k as f64 * period;
            // The reference: a slow swing; the disturbance: 60 % of the bound.
            let r = |t: f64| 0.3 * (2.0 * t).sin();
            let input = LinkInput {
                theta: Angle::new(th),
                omega: om,
                reference: r(t),
                reference_next: r(t + period),
                bound,
                ..LinkInput::default()
            };
            let out = c.step(&input);
            sigmas.push(out.sigma);
            layers.push(out.boundary);
            let h = period / substeps as f64;
            for j in 0..substeps {
                let w = 0.6 * bound * m * (7.0 * (t + j as f64 * h)).sin();
                om += h * (out.input + w) / m;
                th += h * om;
            }
        }
        (sigmas, layers, m, bound)
    }

    #[test]
    fn sigma_reaches_the_layer_in_finite_time_and_stays() {
        let (sigmas, layers, m, bound) = single_link(Law::Equivalent, 1.5, 0.5);
        let sigma0 = sigmas[0].abs();
        assert!(sigma0 > 5.0, "the run starts off the surface: {sigma0}");
        // |σ| falls at least at (δ − |w|)/M = 0.4·Δ outside the layer.
        let bound_time = sigma0 / (0.4 * bound);
        let reached = sigmas
            .iter()
            .zip(&layers)
            .position(|(s, phi)| s.abs() <= *phi)
            .unwrap_or(usize::MAX);
        assert!(
            (reached as f64) * 1e-3 <= bound_time + 2e-3,
            "reached at tick {reached}, bound {bound_time} s"
        );
        let worst = sigmas[reached..]
            .iter()
            .zip(&layers[reached..])
            .map(|(s, phi)| s.abs() / phi)
            .fold(0.0f64, |a, b| if b.is_nan() { b } else { a.max(b) });
        assert!(worst <= 1.0, "σ left the layer afterwards: {worst}·φ");
        assert!((layers[0] - 1.5 * m * bound * 1e-3 / m).abs() < 1e-15);
    }

    #[test]
    fn pure_switching_has_no_layer_and_still_reaches() {
        let (sigmas, layers, _, _) = single_link(Law::Equivalent, 0.0, 0.5);
        assert!(layers.iter().all(|&phi| phi == 0.0));
        // Chattering about σ = 0 within what one tick of δ/M can move it.
        let late = sigmas[500..].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(late < 40.0 * 1e-3 * 2.0, "{late}");
    }

    #[test]
    fn compensation_cancels_gravity_and_the_tip_force_exactly() {
        let constants = LinkConstants {
            inertia: 0.1,
            gravity_moment: 2.0,
            length: 0.4,
        };
        let gains = Gains {
            surface: 10.0,
            boundary: 1.0,
            law: Law::Equivalent,
            compensate: true,
        };
        let model = Discrete::new(10.0, 1.0, 1e-3);
        let theta = 0.7;
        let mut on = LinkController::new(constants, gains, model, theta, 0.0);
        let mut off = LinkController::new(
            constants,
            Gains {
                compensate: false,
                ..gains
            },
            model,
            theta,
            0.0,
        );
        let input = LinkInput {
            theta: Angle::new(theta),
            reference: theta,
            reference_next: theta,
            feedforward: 0.25,
            tip_force: Vector2::new(3.0, -1.0),
            ..LinkInput::default()
        };
        let du = on.step(&input).input - off.step(&input).input;
        let want = 2.0 * theta.sin() - 0.4 * (3.0 * theta.cos() - theta.sin()) + 0.25;
        assert!((du - want).abs() < 1e-14, "{du} vs {want}");
    }
}
