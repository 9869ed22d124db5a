//! Fixed-step integrators over the plant's [`State`]: classical RK4 and the
//! cheaper semi-implicit (symplectic) Euler.

use nalgebra::Vector3;

use super::contact::Anchors;
use super::eval::{Extras, Forces, Held, Scene, State, Update};
use crate::model::Trig;

/// Where a step starts: the state, its arms' sines and cosines, the friction
/// anchors, and the forces a readout found there already, if it did.
pub(crate) struct Start<'a> {
    pub state: &'a State,
    pub trig: &'a [Trig; 2],
    pub anchors: &'a mut Anchors,
    pub sensed: Option<&'a Forces>,
}

/// How [`crate::plant::Plant::step`] advances the state: the script's
/// `sim { integrator }`, one type for both.
pub use crate::program::settings::IntegratorChoice as Integrator;

/// Work space of one step, kept in the plant so a step writes into memory
/// it already has.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    pub next: State,
    stage: State,
    rate: State,
}

/// One step of `dt` from `start` with torques held constant, into
/// `scratch.next`. The first evaluation, at the start, updates the
/// anchors (the update that ends the previous step, see
/// [`super::eval::Friction`]), unless a readout did it already and left its
/// forces; the rest of the step holds them.
#[inline]
pub(crate) fn advance(
    integrator: Integrator,
    scene: &Scene,
    mut start: Start<'_>,
    torques: &[Vector3<f64>; 2],
    dt: f64,
    scratch: &mut Scratch,
) {
    let state = start.state;
    let trig = start.trig;
    let n = scene.n_bodies;
    let mut extras = Extras::default();
    let Scratch { next, stage, rate } = scratch;
    next.arms = state.arms;
    next.bodies[..n].copy_from_slice(&state.bodies[..n]);
    match integrator {
        Integrator::Rk4 => {
            // next = state + dt/6·(k1 + 2·k2 + 2·k3 + k4), summed as the
            // stages come so that only one rate is kept.
            first_rate(scene, &mut start, torques, rate);
            next.accumulate(dt / 6.0, rate, n);
            let mut held = Held(start.anchors);
            for (h, weight) in [(0.5 * dt, dt / 3.0), (0.5 * dt, dt / 3.0), (dt, dt / 6.0)] {
                stage.set_scaled(state, h, rate, n);
                let stage_trig = stage.arm_trig_near(state, trig);
                scene.rates::<false>(stage, &stage_trig, torques, &mut held, &mut extras, rate);
                next.accumulate(weight, rate, n);
            }
        }
        Integrator::Euler => {
            first_rate(scene, &mut start, torques, rate);
            for (s, r) in next.arms.iter_mut().zip(&rate.arms) {
                s.omega += dt * r.omega;
                s.theta += dt * s.omega;
            }
            for (s, r) in next.bodies[..n].iter_mut().zip(&rate.bodies[..n]) {
                s.velocity += dt * r.velocity;
                s.omega += dt * r.omega;
                s.position += dt * s.velocity;
                s.angle += dt * s.omega;
            }
        }
    }
}

/// The rate at the state a step starts from: from the forces a readout
/// found there already (it did the anchor update), or evaluated afresh with
/// the update.
#[inline]
fn first_rate(scene: &Scene, start: &mut Start<'_>, torques: &[Vector3<f64>; 2], rate: &mut State) {
    let (state, trig) = (start.state, start.trig);
    match start.sensed {
        Some(forces) => scene.rates_from(state, forces, torques, rate),
        None => {
            let mut update = Update::new(start.anchors);
            let mut extras = Extras::default();
            scene.rates::<false>(state, trig, torques, &mut update, &mut extras, rate);
            update.finish();
        }
    }
}
