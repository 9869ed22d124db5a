//! The bound Δ_iu of what interaction compensation leaves out, per phase and
//! link (eq. (16)): the measured tip force's share is cancelled exactly and
//! the planned coupling is fed forward, so what is left is model error on the
//! rest. With the margin μ_m (`controller vss { margin }`) read as the
//! relative model error to tolerate,
//!
//! ```text
//!   Δ_iu = μ_m · (g·γ_i + max over the phase of (M_ii·|θ̈_i| + |c_i|)) / M_ii
//! ```
//!
//! where g·γ_i is the largest gravity moment link i can carry (at 90°) and
//! c_i the planned coupling input. docs/planning.md gives the derivation.

use crate::model::{ArmModel, Trig};
use crate::robot::Links;

/// The planned coupling input of one arm's links at one sample: the planned
/// actuator share `u` of the generalized forces less each link's own
/// inertia M_ii·θ̈_i, gravity g·γ_i·sin θ_i and tip-force share
/// −L_i·(F_x cos θ_i + F_y sin θ_i), N·m; `f` is the force on the tip.
pub fn coupling(
    model: &ArmModel,
    trig: &Trig,
    alpha: &[f64; 3],
    u: &[f64; 3],
    f: &[f64; 2],
) -> [f64; 3] {
    let mii = model.inertia_coefficients();
    let (g, gm, len) = (model.gravity(), model.gravity_moments(), model.lengths());
    std::array::from_fn(|i| {
        let (s, c) = (trig.s[i], trig.c[i]);
        u[i] - mii[(i, i)] * alpha[i] - g * gm[i] * s + len[i] * (f[0] * c + f[1] * s)
    })
}

/// M_ii·|θ̈_i| + |c_i| of each link: what Δ_iu bounds a share of.
pub fn load(model: &ArmModel, alpha: &[f64; 3], coupling: &[f64; 3]) -> [f64; 3] {
    let mii = model.inertia_coefficients();
    std::array::from_fn(|i| mii[(i, i)] * alpha[i].abs() + coupling[i].abs())
}

/// Δ_iu of one phase, per link, rad/s², from the phase's largest load on
/// each link (the sampler's `PhaseStats::peak_load`, NaN if any is).
pub fn unmeasured(peak_load: &Links<f64>, models: &[ArmModel; 2], margin: f64) -> Links<f64> {
    Links::from_fn(|l| {
        let model = &models[l.arm];
        let gravity = model.gravity() * model.gravity_moments()[l.index];
        margin * (gravity + peak_load[l]) / model.link_inertias()[l.index]
    })
}
