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

use nalgebra::Vector3;

use super::Plan;
use crate::model::ArmModel;

/// The planned coupling input of one arm's links at sample `k`: the planned
/// generalized force less each link's own inertia, gravity and tip-force
/// share, N·m.
pub fn coupling(plan: &Plan, model: &ArmModel, arm: usize, k: usize) -> Vector3<f64> {
    let track = &plan.samples.arms[arm];
    let q = ArmModel::torque_to_generalized(&Vector3::from(track.torque[k]));
    let (theta, alpha, f) = (track.theta[k], track.alpha[k], track.contact[k]);
    let mii = model.inertia_coefficients();
    let (g, gm, len) = (model.gravity(), model.gravity_moments(), model.lengths());
    Vector3::from_fn(|i, _| {
        let (s, c) = crate::model::sin_cos(theta[i]);
        q[i] - mii[(i, i)] * alpha[i] - g * gm[i] * s + len[i] * (f[0] * c + f[1] * s)
    })
}

/// The planned coupling input of every link at every sample, and Δ_iu per
/// phase and link (left 1–3, right 1–3, rad/s²).
pub fn unmeasured(
    plan: &Plan,
    models: &[ArmModel; 2],
    margin: f64,
) -> ([Vec<[f64; 3]>; 2], Vec<[f64; 6]>) {
    // The arms are independent here: one thread each.
    let [(left, peak_left), (right, peak_right)] = std::thread::scope(|scope| {
        let work = |a: usize| arm_coupling(plan, &models[a], a);
        let right = scope.spawn(move || work(1));
        let left = work(0);
        [
            left,
            right
                .join()
                .unwrap_or_else(|e| std::panic::resume_unwind(e)),
        ]
    });
    let peak: Vec<[f64; 6]> = peak_left
        .iter()
        .zip(&peak_right)
        .map(|(l, r)| [l[0], l[1], l[2], r[0], r[1], r[2]])
        .collect();
    let table = [left, right];
    let bounds = peak
        .iter()
        .map(|p| {
            std::array::from_fn(|k| {
                let model = &models[k / 3];
                let i = k % 3;
                let gravity = model.gravity() * model.gravity_moments()[i];
                margin * (gravity + p[k]) / model.inertia_coefficients()[(i, i)]
            })
        })
        .collect();
    (table, bounds)
}

/// One arm's coupling input at every sample, and per phase the largest
/// M_ii·|θ̈_i| + |c_i| of each link (NaN if any is).
fn arm_coupling(plan: &Plan, model: &ArmModel, a: usize) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let s = &plan.samples;
    let mut table = Vec::with_capacity(s.time.len());
    let mut peak = vec![[0.0f64; 3]; plan.phases.len()];
    let mii = model.inertia_coefficients();
    for k in 0..s.time.len() {
        let c = coupling(plan, model, a, k);
        table.push([c[0], c[1], c[2]]);
        let Some(p) = peak.get_mut(s.phase[k] as usize) else {
            continue;
        };
        for i in 0..3 {
            let load = mii[(i, i)] * s.arms[a].alpha[k][i].abs() + c[i].abs();
            // NaN must survive the max, once in and after.
            p[i] = if load.is_nan() || p[i].is_nan() {
                f64::NAN
            } else {
                p[i].max(load)
            };
        }
    }
    (table, peak)
}
