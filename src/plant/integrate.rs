//! Fixed-step integrators over the plant's [`State`]: classical RK4 and the
//! cheaper semi-implicit (symplectic) Euler.

use nalgebra::Vector3;

use super::contact::Anchors;
use super::eval::{Extras, Held, Scene, State, Update};
use crate::model::Trig;

/// How [`crate::plant::Plant::step`] advances the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta: four evaluations per step, global
    /// error O(dt⁴).
    #[default]
    Rk4,
    /// Velocities first, then positions with the new velocities: one
    /// evaluation per step, global error O(dt), energy bounded for
    /// conservative motion.
    SemiImplicitEuler,
}

/// Work space of one step, kept in the plant so a step writes into memory
/// it already has.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    pub next: State,
    stage: State,
    rate: State,
}

impl Integrator {
    /// One step of `dt` from `state` with torques held constant, into
    /// `scratch.next`; `trig` holds the sines and cosines of `state`'s arm
    /// angles. The first evaluation, at `state`, updates `anchors`
    /// (the update that ends the previous step, see
    /// [`super::eval::Friction`]); the rest of the step holds them.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn advance(
        self,
        scene: &Scene,
        state: &State,
        trig: &[Trig; 2],
        torques: &[Vector3<f64>; 2],
        anchors: &mut Anchors,
        dt: f64,
        scratch: &mut Scratch,
    ) {
        let n = scene.n_bodies;
        let mut extras = Extras::default();
        let Scratch { next, stage, rate } = scratch;
        next.arms = state.arms;
        next.bodies[..n].copy_from_slice(&state.bodies[..n]);
        match self {
            Integrator::Rk4 => {
                // next = state + dt/6·(k1 + 2·k2 + 2·k3 + k4), summed as the
                // stages come so that only one rate is kept.
                let mut update = Update::new(anchors);
                scene.rates::<false>(state, trig, torques, &mut update, &mut extras, rate);
                update.finish();
                next.accumulate(dt / 6.0, rate, n);
                let mut held = Held(anchors);
                for (h, weight) in [(0.5 * dt, dt / 3.0), (0.5 * dt, dt / 3.0), (dt, dt / 6.0)] {
                    stage.set_scaled(state, h, rate, n);
                    let stage_trig = stage.arm_trig_near(state, trig);
                    scene.rates::<false>(stage, &stage_trig, torques, &mut held, &mut extras, rate);
                    next.accumulate(weight, rate, n);
                }
            }
            Integrator::SemiImplicitEuler => {
                let mut update = Update::new(anchors);
                scene.rates::<false>(state, trig, torques, &mut update, &mut extras, rate);
                update.finish();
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
}
