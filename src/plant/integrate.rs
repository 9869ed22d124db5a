//! Fixed-step integrators over the plant's [`State`]: classical RK4 and the
//! cheaper semi-implicit (symplectic) Euler.

use nalgebra::Vector3;

use super::eval::{Extras, Scene, State};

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

impl Integrator {
    /// One step of `dt` from `state` with torques held constant.
    #[inline]
    pub(crate) fn advance(
        self,
        scene: &Scene,
        state: &State,
        torques: &[Vector3<f64>; 2],
        dt: f64,
    ) -> State {
        let n = scene.n_bodies;
        let mut scratch = Extras::default();
        let mut f = |s: &State| scene.rates::<false>(s, torques, &mut scratch);
        match self {
            Integrator::Rk4 => {
                let k1 = f(state);
                let k2 = f(&state.add_scaled(0.5 * dt, &k1, n));
                let k3 = f(&state.add_scaled(0.5 * dt, &k2, n));
                let k4 = f(&state.add_scaled(dt, &k3, n));
                let mut sum = k1.add_scaled(2.0, &k2, n);
                sum = sum.add_scaled(2.0, &k3, n);
                sum = sum.add_scaled(1.0, &k4, n);
                state.add_scaled(dt / 6.0, &sum, n)
            }
            Integrator::SemiImplicitEuler => {
                let rate = f(state);
                let mut next = *state;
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
                next
            }
        }
    }
}
