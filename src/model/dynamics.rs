//! Lagrangian dynamics of the arm in absolute angles:
//! M(θ)·θ̈ + c(θ, ω) + g(θ) = S·(T + T_friction) + Jᵀ·F,
//! with M_ab = μ_ab·cos(θa − θb), c_a = Σ_b μ_ab·sin(θa − θb)·ω_b² and
//! g_a = g·γ_a·sin θ_a (derivation in `docs/dynamics.md`).

use nalgebra::{Matrix3, Vector3};

use super::{ArmModel, Trig};

/// The velocity- and configuration-dependent terms h = c + g of the equation
/// of motion, as generalized forces on the absolute angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bias {
    /// Coriolis and centrifugal part c(θ, ω) (only centrifugal: in absolute
    /// angles every term is μ_ab·sin(θa − θb)·ω_b²).
    pub coriolis: Vector3<f64>,
    /// Gravity part g(θ) = ∂V/∂θ.
    pub gravity: Vector3<f64>,
}

impl Bias {
    pub fn total(&self) -> Vector3<f64> {
        self.coriolis + self.gravity
    }
}

/// Everything about one arm state the plant and the planner use, computed
/// with one sine and cosine per angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    pub trig: Trig,
    pub mass: Matrix3<f64>,
    pub bias: Bias,
    /// Rows x, y, φ; columns θ1, θ2, θ3.
    pub jacobian: Matrix3<f64>,
    /// Tip position (x, y).
    pub tip: nalgebra::Vector2<f64>,
}

/// Solves M·x = b for a symmetric positive definite 3×3 M by LDLᵀ in closed
/// form. Every pivot of the arm's M is at least the smallest link inertia, so
/// finite inputs give finite outputs.
#[inline]
pub(crate) fn solve_spd3(m: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    // Three reciprocals instead of six divisions.
    let r1 = 1.0 / m[(0, 0)];
    let l21 = m[(1, 0)] * r1;
    let l31 = m[(2, 0)] * r1;
    let d2 = m[(1, 1)] - l21 * m[(1, 0)];
    let r2 = 1.0 / d2;
    let l32 = (m[(2, 1)] - l31 * m[(1, 0)]) * r2;
    let r3 = 1.0 / (m[(2, 2)] - l31 * m[(2, 0)] - l32 * l32 * d2);
    let y1 = b[0];
    let y2 = b[1] - l21 * y1;
    let y3 = b[2] - l31 * y1 - l32 * y2;
    let x3 = y3 * r3;
    let x2 = y2 * r2 - l32 * x3;
    let x1 = y1 * r1 - l21 * x2 - l31 * x3;
    Vector3::new(x1, x2, x3)
}

impl ArmModel {
    #[inline]
    pub fn mass_matrix_trig(&self, t: &Trig) -> Matrix3<f64> {
        let mu = &self.inertia_coeff;
        let m01 = mu[(0, 1)] * t.cos_diff(0, 1);
        let m02 = mu[(0, 2)] * t.cos_diff(0, 2);
        let m12 = mu[(1, 2)] * t.cos_diff(1, 2);
        Matrix3::new(
            mu[(0, 0)],
            m01,
            m02,
            m01,
            mu[(1, 1)],
            m12,
            m02,
            m12,
            mu[(2, 2)],
        )
    }

    /// M(θ) in absolute-angle coordinates: T_kin = ½·ωᵀ·M·ω.
    pub fn mass_matrix(&self, theta: &Vector3<f64>) -> Matrix3<f64> {
        self.mass_matrix_trig(&Trig::new(theta))
    }

    #[inline]
    pub fn bias_trig(&self, t: &Trig, omega: &Vector3<f64>) -> Bias {
        let mu = &self.inertia_coeff;
        let w2 = omega.component_mul(omega);
        let s01 = mu[(0, 1)] * t.sin_diff(0, 1);
        let s02 = mu[(0, 2)] * t.sin_diff(0, 2);
        let s12 = mu[(1, 2)] * t.sin_diff(1, 2);
        let g = self.gravity;
        let gm = &self.gravity_moment;
        Bias {
            coriolis: Vector3::new(
                s01 * w2[1] + s02 * w2[2],
                -s01 * w2[0] + s12 * w2[2],
                -s02 * w2[0] - s12 * w2[1],
            ),
            gravity: Vector3::new(g * gm[0] * t.s[0], g * gm[1] * t.s[1], g * gm[2] * t.s[2]),
        }
    }

    /// The bias h(θ, ω) = c(θ, ω) + g(θ), split in its two parts.
    pub fn bias(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> Bias {
        self.bias_trig(&Trig::new(theta), omega)
    }

    /// Mass matrix, bias, Jacobian and tip position at one state.
    #[inline]
    pub fn terms(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> Terms {
        self.terms_trig(&Trig::new(theta), omega)
    }

    /// [`ArmModel::terms`] from precomputed sines and cosines of θ.
    #[inline]
    pub fn terms_trig(&self, trig: &Trig, omega: &Vector3<f64>) -> Terms {
        let trig = *trig;
        Terms {
            trig,
            mass: self.mass_matrix_trig(&trig),
            bias: self.bias_trig(&trig, omega),
            jacobian: self.jacobian_trig(&trig),
            tip: self.tip_position_trig(&trig),
        }
    }

    /// Q = S·T: joint torques to generalized forces on the absolute angles,
    /// Q_a = T_a − T_{a+1}, because T_j turns link j forward and link j−1 back.
    #[inline]
    pub fn torque_to_generalized(torque: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(torque[0] - torque[1], torque[1] - torque[2], torque[2])
    }

    /// T = S⁻¹·Q: T_a = Q_a + … + Q_3.
    #[inline]
    pub fn generalized_to_torque(q: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(q[0] + q[1] + q[2], q[1] + q[2], q[2])
    }

    /// Joint torques of viscous friction, −b_j·q̇_j on the relative joint rates.
    #[inline]
    pub fn friction_torque(&self, omega: &Vector3<f64>) -> Vector3<f64> {
        let b = &self.friction;
        Vector3::new(
            -b[0] * omega[0],
            -b[1] * (omega[1] - omega[0]),
            -b[2] * (omega[2] - omega[1]),
        )
    }

    /// The joint torques that hold the arm still at θ against gravity: S⁻¹·g(θ).
    pub fn gravity_torque(&self, theta: &Vector3<f64>) -> Vector3<f64> {
        ArmModel::generalized_to_torque(&self.bias(theta, &Vector3::zeros()).gravity)
    }

    /// θ̈ from the state, the joint torques and a tip wrench (Fx, Fy, Mz) that
    /// the environment applies to the tip; joint friction included.
    pub fn forward_dynamics(
        &self,
        theta: &Vector3<f64>,
        omega: &Vector3<f64>,
        torque: &Vector3<f64>,
        tip_wrench: Option<&Vector3<f64>>,
    ) -> Vector3<f64> {
        let terms = self.terms(theta, omega);
        let mut q = ArmModel::torque_to_generalized(&(torque + self.friction_torque(omega)));
        if let Some(f) = tip_wrench {
            q += terms.jacobian.transpose() * f;
        }
        solve_spd3(&terms.mass, &(q - terms.bias.total()))
    }

    /// The joint torques that give acceleration θ̈ at this state while the
    /// environment applies `tip_wrench` to the tip; joint friction compensated.
    pub fn inverse_dynamics(
        &self,
        theta: &Vector3<f64>,
        omega: &Vector3<f64>,
        theta_ddot: &Vector3<f64>,
        tip_wrench: Option<&Vector3<f64>>,
    ) -> Vector3<f64> {
        let terms = self.terms(theta, omega);
        let mut q = terms.mass * theta_ddot + terms.bias.total();
        if let Some(f) = tip_wrench {
            q -= terms.jacobian.transpose() * f;
        }
        ArmModel::generalized_to_torque(&q) - self.friction_torque(omega)
    }

    /// ½·ωᵀ·M(θ)·ω, J.
    pub fn kinetic_energy(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> f64 {
        0.5 * omega.dot(&(self.mass_matrix(theta) * omega))
    }

    #[inline]
    pub(crate) fn potential_energy_trig(&self, t: &Trig) -> f64 {
        let gm = &self.gravity_moment;
        self.gravity
            * (self.total_mass() * self.base.y - gm[0] * t.c[0] - gm[1] * t.c[1] - gm[2] * t.c[2])
    }

    /// Gravitational potential energy Σ m_j·g·y_cj, J (zero at y = 0).
    pub fn potential_energy(&self, theta: &Vector3<f64>) -> f64 {
        self.potential_energy_trig(&Trig::new(theta))
    }

    /// Power delivered by joint torques: Σ T_j·q̇_j, W.
    #[inline]
    pub fn joint_power(torque: &Vector3<f64>, omega: &Vector3<f64>) -> f64 {
        torque[0] * omega[0] + torque[1] * (omega[1] - omega[0]) + torque[2] * (omega[2] - omega[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ldlt_solves_a_known_system() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let x = Vector3::new(1.0, -2.0, 3.0);
        let solved = solve_spd3(&m, &(m * x));
        assert!((solved - x).norm() < 1e-14, "{solved}");
    }

    #[test]
    fn torque_map_round_trips() {
        let t = Vector3::new(3.0, -1.5, 0.25);
        let q = ArmModel::torque_to_generalized(&t);
        assert_eq!(q, Vector3::new(4.5, -1.75, 0.25));
        assert_eq!(ArmModel::generalized_to_torque(&q), t);
    }
}
