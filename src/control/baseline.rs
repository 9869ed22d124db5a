//! The two baselines the sliding-mode law is measured against, in the same
//! framework: independent joint PD with gravity compensation (each joint
//! sees its own relative angle; gravity from the arm's measured pose), and
//! centralized computed torque (the whole arm's nominal model and the tip
//! force Level III hands it: the sensor's or the plan's). Both act on one
//! arm and return joint torques.

use nalgebra::Vector3;

use crate::model::ArmModel;

/// What an arm-level baseline is handed at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmInput {
    /// Measured absolute angles and rates.
    pub theta: Vector3<f64>,
    pub omega: Vector3<f64>,
    /// Reference absolute angles, rates and accelerations.
    pub theta_ref: Vector3<f64>,
    pub omega_ref: Vector3<f64>,
    pub alpha_ref: Vector3<f64>,
    /// The force on the tip to feed forward, N (computed torque only): the
    /// filtered reading or the plan's, as Level III chooses.
    pub tip_force: [f64; 2],
}

/// Natural frequency ω_n (rad/s) and damping ratio of a second-order error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bandwidth {
    pub omega: f64,
    pub zeta: f64,
}

/// Joint PD with gravity compensation, gains K_p = I_j·ω_n², K_d = 2ζω_n·I_j
/// on each joint's inertia I_j (the diagonal of the joint-space mass matrix
/// at the start pose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointPd {
    kp: Vector3<f64>,
    kd: Vector3<f64>,
}

impl JointPd {
    pub fn new(model: &ArmModel, start: &Vector3<f64>, bandwidth: Bandwidth) -> JointPd {
        // θ = P·q with P lower-triangular ones, so M_q = Pᵀ·M·P and its
        // diagonal j is the sum of M over rows and columns j..3.
        let m = model.mass_matrix(start);
        let inertia = Vector3::from_fn(|j, _| {
            let mut s = 0.0;
            for a in j..3 {
                for b in j..3 {
                    s += m[(a, b)];
                }
            }
            s
        });
        let w = bandwidth.omega;
        JointPd {
            kp: inertia * (w * w),
            kd: inertia * (2.0 * bandwidth.zeta * w),
        }
    }

    pub fn torques(&self, model: &ArmModel, input: &ArmInput) -> Vector3<f64> {
        let q = ArmModel::joint_angles(&input.theta);
        let q_ref = ArmModel::joint_angles(&input.theta_ref);
        let qd = ArmModel::joint_angles(&input.omega);
        let qd_ref = ArmModel::joint_angles(&input.omega_ref);
        model.gravity_torque(&input.theta)
            + self.kp.component_mul(&(q_ref - q))
            + self.kd.component_mul(&(qd_ref - qd))
    }
}

/// Computed torque: T = inverse dynamics of θ̈_ref + K_d·ė + K_p·e with the
/// nominal model, the measured state and the tip force it is handed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorque {
    kp: f64,
    kd: f64,
}

impl ComputedTorque {
    pub fn new(bandwidth: Bandwidth) -> ComputedTorque {
        let w = bandwidth.omega;
        ComputedTorque {
            kp: w * w,
            kd: 2.0 * bandwidth.zeta * w,
        }
    }

    pub fn torques(&self, model: &ArmModel, input: &ArmInput) -> Vector3<f64> {
        let accel = input.alpha_ref
            + (input.omega_ref - input.omega) * self.kd
            + (input.theta_ref - input.theta) * self.kp;
        let f = Vector3::new(input.tip_force[0], input.tip_force[1], 0.0);
        model.inverse_dynamics(&input.theta, &input.omega, &accel, Some(&f))
    }
}
