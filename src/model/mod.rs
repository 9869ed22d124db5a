//! Kinematics and dynamics of one planar three-link arm, as pure functions of
//! its parameters: shared by the planner and the simulated plant.
//!
//! Conventions (the method's section 5, and `docs/dynamics.md`):
//! - The state is the absolute link angles θ = (θ1, θ2, θ3), each measured
//!   counterclockwise from the downward vertical, and their rates ω = θ̇.
//!   Link j points along e_j = (sin θ_j, −cos θ_j), so the tip is at
//!   x = bx + Σ L_j sin θ_j, y = by − Σ L_j cos θ_j, and its angle is φ = θ3.
//! - Joint torque T_j acts at joint j, +T_j on link j and −T_j on link j−1
//!   (or the base). The generalized forces on the absolute angles are
//!   Q = S·T (see [`ArmModel::torque_to_generalized`]).
//! - Relative joint angles are q_j = θ_j − θ_{j−1}, with θ_0 = 0.
//! - A tip wrench F = (Fx, Fy, Mz) is what the environment applies to the tip;
//!   it enters the dynamics as Jᵀ·F, eq. (21).
//!
//! Everything is fixed-size nalgebra values; nothing allocates.

mod dynamics;
mod ik;
mod kinematics;
mod load;
mod trig;

pub(crate) use dynamics::solve_spd3;
pub use dynamics::{Bias, Terms};
pub use ik::{Elbow, IkError};
pub use kinematics::{LimitError, TipPose};
pub use load::{home_reachable, load_robot, robot_from_toml};
pub use trig::sin_cos;

use nalgebra::{Matrix3, Vector2};

use crate::robot::{Arm, ArmSide, JointLimits, Robot};

/// One arm's parameters with the constant parts of its dynamics precomputed.
/// Cheap to copy; every method is a pure function of `self` and its inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmModel {
    base: Vector2<f64>,
    length: [f64; 3],
    mass: [f64; 3],
    friction: [f64; 3],
    torque_limit: [f64; 3],
    limits: [Option<JointLimits>; 3],
    gravity: f64,
    /// M_ab = inertia_coeff[a][b]·cos(θa − θb): the mass matrix without its
    /// configuration dependence.
    inertia_coeff: Matrix3<f64>,
    /// γ_a = m_a·l_a + L_a·Σ_{j>a} m_j: gravity acts as g·γ_a·sin θ_a.
    gravity_moment: [f64; 3],
}

impl ArmModel {
    /// The model of `arm` under gravity `gravity` (m/s² along −y).
    pub fn new(arm: &Arm, gravity: f64) -> ArmModel {
        let l = &arm.links;
        let len = [l[0].length, l[1].length, l[2].length];
        let com = [l[0].com, l[1].com, l[2].com];
        let m = [l[0].mass, l[1].mass, l[2].mass];
        // r[j][k]: the lever of θ̇_k in the velocity of link j's centre of mass.
        let lever = |j: usize, k: usize| match k.cmp(&j) {
            std::cmp::Ordering::Less => len[k],
            std::cmp::Ordering::Equal => com[j],
            std::cmp::Ordering::Greater => 0.0,
        };
        let mut inertia_coeff = Matrix3::zeros();
        for a in 0..3 {
            for b in 0..3 {
                let mut sum: f64 = (0..3).map(|j| m[j] * lever(j, a) * lever(j, b)).sum();
                if a == b {
                    sum += l[a].inertia;
                }
                inertia_coeff[(a, b)] = sum;
            }
        }
        let gravity_moment = [0, 1, 2].map(|a| (0..3).map(|j| m[j] * lever(j, a)).sum());
        ArmModel {
            base: arm.base,
            length: len,
            mass: m,
            friction: [l[0].friction, l[1].friction, l[2].friction],
            torque_limit: [l[0].torque_limit, l[1].torque_limit, l[2].torque_limit],
            limits: [l[0].limits, l[1].limits, l[2].limits],
            gravity,
            inertia_coeff,
            gravity_moment,
        }
    }

    /// The model of one arm of `robot`.
    pub fn of(robot: &Robot, side: ArmSide) -> ArmModel {
        ArmModel::new(robot.arm(side), robot.gravity)
    }

    pub fn base(&self) -> Vector2<f64> {
        self.base
    }

    /// L1, L2, L3, m.
    pub fn lengths(&self) -> [f64; 3] {
        self.length
    }

    /// Total mass of the three links, kg.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Actuator torque limits of joints 1–3, N·m.
    pub fn torque_limits(&self) -> [f64; 3] {
        self.torque_limit
    }

    /// Viscous friction coefficients of joints 1–3, N·m·s/rad.
    pub fn friction(&self) -> [f64; 3] {
        self.friction
    }

    /// The constant coefficients of the mass matrix (see `docs/dynamics.md`).
    pub fn inertia_coefficients(&self) -> Matrix3<f64> {
        self.inertia_coeff
    }

    /// M_ii of each link: the constant diagonal of the mass matrix in
    /// absolute angles, kg·m².
    pub fn link_inertias(&self) -> [f64; 3] {
        let m = &self.inertia_coeff;
        [m[(0, 0)], m[(1, 1)], m[(2, 2)]]
    }

    /// γ_a of `docs/dynamics.md`: the gravity torque on θ_a is g·γ_a·sin θ_a.
    pub fn gravity_moments(&self) -> [f64; 3] {
        self.gravity_moment
    }
}

/// Sines and cosines of the three absolute angles, computed once per state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    pub s: [f64; 3],
    pub c: [f64; 3],
}

impl Trig {
    #[inline]
    pub fn new(theta: &nalgebra::Vector3<f64>) -> Trig {
        let (s0, c0) = sin_cos(theta[0]);
        let (s1, c1) = sin_cos(theta[1]);
        let (s2, c2) = sin_cos(theta[2]);
        Trig {
            s: [s0, s1, s2],
            c: [c0, c1, c2],
        }
    }

    /// The sines and cosines at `theta` from those at a nearby `base`
    /// (`self`): for each angle within 1/256 rad of its base, by the
    /// angle-sum formula with the short series of sin δ and cos δ; farther
    /// angles get a full [`sin_cos`]. RK4's stages sit this close to the
    /// step's start, and this is a third of the cost.
    #[inline]
    pub fn near(&self, base: &nalgebra::Vector3<f64>, theta: &nalgebra::Vector3<f64>) -> Trig {
        // Within 1/256 the first terms left out, δ⁷/5040 and δ⁶/720, are
        // below 3e-21 and 6e-18: under half an ulp of sin δ and of cos δ.
        const SIXTH: f64 = 1.0 / 6.0;
        const TWENTIETH: f64 = 1.0 / 20.0;
        const TWELFTH: f64 = 1.0 / 12.0;
        let mut out = *self;
        for j in 0..3 {
            // Exact when the two are within a factor of two (Sterbenz).
            let d = theta[j] - base[j];
            if d.abs() <= 1.0 / 256.0 {
                let d2 = d * d;
                let sin_d = d * (1.0 - d2 * SIXTH * (1.0 - d2 * TWENTIETH));
                let cos_d = 1.0 - 0.5 * d2 * (1.0 - d2 * TWELFTH);
                out.s[j] = self.s[j] * cos_d + self.c[j] * sin_d;
                out.c[j] = self.c[j] * cos_d - self.s[j] * sin_d;
            } else {
                (out.s[j], out.c[j]) = sin_cos(theta[j]);
            }
        }
        out
    }

    /// cos(θa − θb) from the products, without another cosine.
    #[inline]
    pub fn cos_diff(&self, a: usize, b: usize) -> f64 {
        self.c[a] * self.c[b] + self.s[a] * self.s[b]
    }

    /// sin(θa − θb).
    #[inline]
    pub fn sin_diff(&self, a: usize, b: usize) -> f64 {
        self.s[a] * self.c[b] - self.c[a] * self.s[b]
    }
}

#[cfg(test)]
mod tests {
    use super::Trig;
    use nalgebra::Vector3;

    #[test]
    fn shifted_sines_match_direct_ones() {
        let base = Vector3::new(0.3, -2.0, 5.0);
        let trig = Trig::new(&base);
        for shift in [1e-9, 1e-4, -3e-3, 1.0 / 256.0, -0.0039, 0.015, 0.2, -1.0] {
            let theta = base.add_scalar(shift);
            let near = trig.near(&base, &theta);
            let direct = Trig::new(&theta);
            for j in 0..3 {
                assert!(
                    (near.s[j] - direct.s[j]).abs() < 4e-16,
                    "sin, shift {shift}"
                );
                assert!(
                    (near.c[j] - direct.c[j]).abs() < 4e-16,
                    "cos, shift {shift}"
                );
            }
        }
    }
}
