//! Loading a robot file: the robot room reads and validates it, and the
//! kinematics here check that each arm can start at its home pose.

use std::path::Path;

use super::{ArmModel, Elbow, TipPose};
use crate::robot::{Arm, ArmSide, Robot, RobotFileError};

/// Whether `arm` (under `gravity`) can reach its home pose.
pub fn home_reachable(arm: &Arm, side: ArmSide, gravity: f64) -> Result<(), String> {
    let model = ArmModel::new(arm, gravity);
    let pose = TipPose::from_vector(&arm.home);
    model
        .inverse_kinematics(&pose, Elbow::default_for(side))
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Parses and validates a robot file; `name` is what reports call it.
pub fn robot_from_toml(source: &str, name: &str) -> Result<Robot, RobotFileError> {
    Robot::from_toml_with(source, name, home_reachable)
}

/// Reads, parses and validates a robot file.
pub fn load_robot(path: &Path) -> Result<Robot, RobotFileError> {
    Robot::load_with(path, home_reachable)
}
