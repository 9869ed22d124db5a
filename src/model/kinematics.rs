//! Forward kinematics: joint and tip positions, the tip Jacobian and its rate,
//! the singularity measure, relative joint angles and their limits.

use miette::Diagnostic;
use nalgebra::{Matrix3, Vector2, Vector3};
use serde::Serialize;
use thiserror::Error;

use super::{ArmModel, Trig};
use crate::robot::LinkIndex;

/// Position and angle of the tip (the end of link 3): φ = θ3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TipPose {
    pub x: f64,
    pub y: f64,
    pub phi: f64,
}

impl TipPose {
    pub fn new(x: f64, y: f64, phi: f64) -> TipPose {
        TipPose { x, y, phi }
    }

    pub fn position(&self) -> Vector2<f64> {
        Vector2::new(self.x, self.y)
    }

    /// (x, y, φ), the coordinates the Jacobian's rows refer to.
    pub fn to_vector(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.phi)
    }

    pub fn from_vector(v: &Vector3<f64>) -> TipPose {
        TipPose::new(v[0], v[1], v[2])
    }
}

/// A relative joint angle outside the robot file's limits.
#[derive(Debug, Clone, Copy, PartialEq, Error, Diagnostic)]
#[error("joint {joint} is at {angle:.4} rad, outside its limits [{min:.4}, {max:.4}] rad")]
#[diagnostic(
    code(duet::model::joint_limit),
    help("joint limits apply to the relative angle q_j = θ_j − θ_(j−1); see docs/robot.md")
)]
pub struct LimitError {
    pub joint: LinkIndex,
    pub angle: f64,
    pub min: f64,
    pub max: f64,
}

impl ArmModel {
    /// Joint 1 (the base), joint 2, joint 3 and the tip, in the world frame.
    pub fn joint_positions(&self, theta: &Vector3<f64>) -> [Vector2<f64>; 4] {
        self.joint_positions_trig(&Trig::new(theta))
    }

    /// [`ArmModel::joint_positions`] from precomputed sines and cosines.
    #[inline]
    pub fn joint_positions_trig(&self, t: &Trig) -> [Vector2<f64>; 4] {
        let mut points = [self.base; 4];
        for j in 0..3 {
            points[j + 1] = points[j] + self.length[j] * Vector2::new(t.s[j], -t.c[j]);
        }
        points
    }

    /// Tip position from precomputed sines and cosines.
    #[inline]
    pub fn tip_position_trig(&self, t: &Trig) -> Vector2<f64> {
        let l = &self.length;
        Vector2::new(
            self.base.x + l[0] * t.s[0] + l[1] * t.s[1] + l[2] * t.s[2],
            self.base.y - l[0] * t.c[0] - l[1] * t.c[1] - l[2] * t.c[2],
        )
    }

    pub fn tip_pose(&self, theta: &Vector3<f64>) -> TipPose {
        let p = self.tip_position_trig(&Trig::new(theta));
        TipPose::new(p.x, p.y, theta[2])
    }

    /// Tip Jacobian: rows x, y, φ; columns θ1, θ2, θ3 (absolute angles).
    #[inline]
    pub fn jacobian_trig(&self, t: &Trig) -> Matrix3<f64> {
        let l = &self.length;
        Matrix3::new(
            l[0] * t.c[0],
            l[1] * t.c[1],
            l[2] * t.c[2],
            l[0] * t.s[0],
            l[1] * t.s[1],
            l[2] * t.s[2],
            0.0,
            0.0,
            1.0,
        )
    }

    /// Tip Jacobian ∂(x, y, φ)/∂(θ1, θ2, θ3).
    pub fn jacobian(&self, theta: &Vector3<f64>) -> Matrix3<f64> {
        self.jacobian_trig(&Trig::new(theta))
    }

    /// J̇(θ, ω)·ω, so that the tip acceleration is J·θ̈ + J̇·ω.
    #[inline]
    pub fn jacobian_dot_omega_trig(&self, t: &Trig, omega: &Vector3<f64>) -> Vector3<f64> {
        let l = &self.length;
        let w2 = omega.component_mul(omega);
        Vector3::new(
            -(l[0] * t.s[0] * w2[0] + l[1] * t.s[1] * w2[1] + l[2] * t.s[2] * w2[2]),
            l[0] * t.c[0] * w2[0] + l[1] * t.c[1] * w2[1] + l[2] * t.c[2] * w2[2],
            0.0,
        )
    }

    pub fn jacobian_dot_omega(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian_dot_omega_trig(&Trig::new(theta), omega)
    }

    /// Tip velocity (ẋ, ẏ, φ̇) = J·ω.
    pub fn tip_velocity(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian(theta) * omega
    }

    /// det J = L1·L2·sin(θ2 − θ1): zero when links 1 and 2 are aligned or
    /// folded back, where the tip cannot move along them.
    pub fn jacobian_det(&self, theta: &Vector3<f64>) -> f64 {
        let (s, _) = super::sin_cos(theta[1] - theta[0]);
        self.length[0] * self.length[1] * s
    }

    /// Distance to singularity: |det J| / (L1·L2) = |sin(θ2 − θ1)|, in [0, 1];
    /// 0 at a singular configuration, 1 with links 1 and 2 at right angles.
    pub fn singularity_measure(&self, theta: &Vector3<f64>) -> f64 {
        super::sin_cos(theta[1] - theta[0]).0.abs()
    }

    /// Relative joint angles q_j = θ_j − θ_{j−1} (q_1 = θ_1).
    pub fn joint_angles(theta: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(theta[0], theta[1] - theta[0], theta[2] - theta[1])
    }

    /// Absolute angles from relative joint angles: θ_j = q_1 + … + q_j.
    pub fn absolute_angles(q: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(q[0], q[0] + q[1], q[0] + q[1] + q[2])
    }

    /// Checks the relative joint angles against the robot file's limits;
    /// the first joint out of range is the error.
    pub fn check_limits(&self, theta: &Vector3<f64>) -> Result<(), LimitError> {
        let q = ArmModel::joint_angles(theta);
        for joint in LinkIndex::ALL {
            if let Some(lim) = self.limits[joint]
                && !(q[joint] >= lim.min && q[joint] <= lim.max)
            {
                return Err(LimitError {
                    joint,
                    angle: q[joint],
                    min: lim.min,
                    max: lim.max,
                });
            }
        }
        Ok(())
    }
}
