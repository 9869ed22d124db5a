//! Closed-form inverse kinematics of the planar 3R arm for a tip pose, and
//! reach checks.
//!
//! With the tip angle φ given, θ3 = φ and the wrist (joint 3) sits at
//! w = tip − L3·(sin φ, −cos φ); what is left is a two-link problem from the
//! base to w, solved by the law of cosines, with two mirror solutions told
//! apart by the sign of the relative elbow angle q2 = θ2 − θ1.

use miette::Diagnostic;
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::{ArmModel, TipPose};
use crate::robot::ArmSide;

/// Which of the two inverse-kinematics solutions: the sign of the relative
/// elbow angle q2 = θ2 − θ1, taken in (−π, π].
///
/// For an arm reaching down, `Positive` puts the elbow on the −x side of the
/// line from the base to the wrist, `Negative` on the +x side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// q2 ≥ 0: link 2 turned counterclockwise from link 1.
    Positive,
    /// q2 ≤ 0: link 2 turned clockwise from link 1.
    Negative,
}

impl Elbow {
    /// The elbows point away from each other: the left arm's toward −x, the
    /// right arm's toward +x, when both reach down between their bases.
    pub fn default_for(side: ArmSide) -> Elbow {
        match side {
            ArmSide::Left => Elbow::Positive,
            ArmSide::Right => Elbow::Negative,
        }
    }

    /// The elbow a configuration is in: the sign of sin(θ2 − θ1), so whole
    /// turns between the links do not count (aligned links count as `Positive`).
    pub fn of(theta: &Vector3<f64>) -> Elbow {
        if super::sin_cos(theta[1] - theta[0]).0 >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        }
    }

    fn sign(self) -> f64 {
        match self {
            Elbow::Positive => 1.0,
            Elbow::Negative => -1.0,
        }
    }
}

/// Why a tip pose has no inverse kinematics. Distances are of the wrist point
/// (joint 3), which must lie in the ring between |L1 − L2| and L1 + L2 around
/// the base, shrunk by `margin` on both sides.
#[derive(Debug, Clone, Copy, PartialEq, Error, Diagnostic)]
pub enum IkError {
    #[error(
        "the wrist is {distance:.4} m from the base, outside the reachable ring {reach_min:.4} m to {reach_max:.4} m{}",
        if *margin > 0.0 { format!(" less a margin of {margin} m") } else { String::new() }
    )]
    #[diagnostic(
        code(duet::model::unreachable),
        help("move the target closer to the arm's base, or change the tip angle")
    )]
    Unreachable {
        distance: f64,
        reach_min: f64,
        reach_max: f64,
        margin: f64,
    },
    #[error("the tip pose ({x}, {y}, {phi}) has a coordinate that is not a finite number")]
    #[diagnostic(code(duet::model::nonfinite_pose))]
    NonFinite { x: f64, y: f64, phi: f64 },
}

impl ArmModel {
    /// The wrist point (joint 3) for a tip pose.
    pub fn wrist_for(&self, pose: &TipPose) -> Vector2<f64> {
        let (s, c) = super::sin_cos(pose.phi);
        Vector2::new(pose.x - self.length[2] * s, pose.y + self.length[2] * c)
    }

    /// (|L1 − L2|, L1 + L2): the ring of wrist distances the arm can reach.
    pub fn wrist_reach(&self) -> (f64, f64) {
        let [l1, l2, _] = self.length;
        ((l1 - l2).abs(), l1 + l2)
    }

    /// Checks that a tip pose is reachable with its wrist at least `margin`
    /// inside the reachable ring; returns the clearance (≥ margin) if it is.
    pub fn check_reach(&self, pose: &TipPose, margin: f64) -> Result<f64, IkError> {
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.phi.is_finite()) {
            return Err(IkError::NonFinite {
                x: pose.x,
                y: pose.y,
                phi: pose.phi,
            });
        }
        let distance = (self.wrist_for(pose) - self.base).norm();
        let (reach_min, reach_max) = self.wrist_reach();
        let clearance = (distance - reach_min).min(reach_max - distance);
        if clearance >= margin {
            Ok(clearance)
        } else {
            Err(IkError::Unreachable {
                distance,
                reach_min,
                reach_max,
                margin,
            })
        }
    }

    /// Absolute angles that put the tip at `pose`, with θ3 = φ and θ1 in
    /// (−π, π] around the direction from the base to the wrist.
    pub fn inverse_kinematics(
        &self,
        pose: &TipPose,
        elbow: Elbow,
    ) -> Result<Vector3<f64>, IkError> {
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.phi.is_finite()) {
            return Err(IkError::NonFinite {
                x: pose.x,
                y: pose.y,
                phi: pose.phi,
            });
        }
        let [l1, l2, _] = self.length;
        let d = self.wrist_for(pose) - self.base;
        let distance = d.norm();
        let (reach_min, reach_max) = self.wrist_reach();
        if distance < reach_min || distance > reach_max {
            return Err(IkError::Unreachable {
                distance,
                reach_min,
                reach_max,
                margin: 0.0,
            });
        }
        let cos_q2 = ((d.norm_squared() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let sin_q2 = elbow.sign() * (1.0 - cos_q2 * cos_q2).max(0.0).sqrt();
        let q2 = sin_q2.atan2(cos_q2);
        // θ1 = α − β, with α the direction of the wrist as an absolute angle
        // (e(α) = d/|d|) and β the angle of the wrist seen from link 1:
        // tan β = L2 sin q2 / (L1 + L2 cos q2). One atan2 of the difference's
        // sine and cosine (both scaled by |d|·|(·)|, which atan2 ignores).
        let (bs, bc) = (l2 * sin_q2, l1 + l2 * cos_q2);
        let (a_s, a_c) = (d.x, -d.y);
        let theta1 = (a_s * bc - a_c * bs).atan2(a_c * bc + a_s * bs);
        Ok(Vector3::new(theta1, theta1 + q2, pose.phi))
    }

    /// Like [`ArmModel::inverse_kinematics`], with θ1 and θ2 shifted by whole
    /// turns to lie within π of `near` (θ3 = φ is kept as given), so a
    /// trajectory through the solution does not unwind a turn.
    pub fn inverse_kinematics_near(
        &self,
        pose: &TipPose,
        elbow: Elbow,
        near: &Vector3<f64>,
    ) -> Result<Vector3<f64>, IkError> {
        let mut theta = self.inverse_kinematics(pose, elbow)?;
        let tau = std::f64::consts::TAU;
        for j in 0..2 {
            theta[j] += ((near[j] - theta[j]) / tau).round() * tau;
        }
        Ok(theta)
    }
}
