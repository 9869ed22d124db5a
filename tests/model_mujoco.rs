//! duet's arm dynamics against MuJoCo on 80 arm states
//! (tests/fixtures/mujoco_reference.json, made by tools/mujoco_reference.py).
//!
//! MuJoCo's coordinates are the relative hinge angles q, with θ = P·q for P
//! the lower-triangular matrix of ones; its joint torques are duet's T. So
//! M_q = Pᵀ·M_θ·P, bias_q = Pᵀ·h_θ and θ̈ = P·q̈.

mod common;

use nalgebra::Matrix3;
use serde_json::Value;

use common::{FiniteMax, field, matrix, vector};
use duet::model::ArmModel;
use duet::robot::{ArmSide, Robot};

const REFERENCE: &str = include_str!("fixtures/mujoco_reference.json");

/// Largest difference relative to the largest entry of the reference; fails
/// on a NaN or an infinity on either side.
fn relative(ours: &[f64], theirs: &[f64]) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    let scale = theirs.iter().fold(1e-300f64, |m, v| m.finite_max(v.abs()));
    ours.iter()
        .zip(theirs)
        .fold(0.0f64, |m, (a, b)| m.finite_max((a - b).abs()))
        / scale
}

#[test]
fn mass_matrix_bias_and_accelerations_agree_with_mujoco() {
    let reference: Value = serde_json::from_str(REFERENCE).unwrap_or_else(|e| panic!("{e}"));
    let robot = Robot::dual_planar();
    assert_eq!(reference["gravity"].as_f64(), Some(robot.gravity));
    let p = Matrix3::new(1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0);
    let cases = field(&reference, "cases")
        .as_array()
        .map_or(&[][..], Vec::as_slice);
    assert_eq!(cases.len(), 80);
    let (mut worst_m, mut worst_h, mut worst_a) = (0.0f64, 0.0f64, 0.0f64);
    for case in cases {
        for key in ["arm", "q", "qdot", "tau", "mass_matrix_q", "bias_q", "qacc"] {
            field(case, key);
        }
        let side = match case["arm"].as_str() {
            Some("left") => ArmSide::Left,
            Some("right") => ArmSide::Right,
            other => panic!("bad arm {other:?}"),
        };
        let model = ArmModel::of(&robot, side);
        let theta = p * vector(&case["q"]);
        let omega = p * vector(&case["qdot"]);
        let torque = vector(&case["tau"]);

        let m_q = p.transpose() * model.mass_matrix(&theta) * p;
        worst_m = worst_m.finite_max(relative(
            m_q.as_slice(),
            matrix(&case["mass_matrix_q"]).as_slice(),
        ));
        let h_q = p.transpose() * model.bias(&theta, &omega).total();
        worst_h = worst_h.finite_max(relative(h_q.as_slice(), vector(&case["bias_q"]).as_slice()));
        let acc = model.forward_dynamics(&theta, &omega, &torque, None);
        let mujoco_acc = p * vector(&case["qacc"]);
        worst_a = worst_a.finite_max(relative(acc.as_slice(), mujoco_acc.as_slice()));
    }
    eprintln!("relative difference from MuJoCo: M {worst_m:e}, bias {worst_h:e}, θ̈ {worst_a:e}");
    assert!(worst_m < 1e-9, "mass matrix off by {worst_m:e}");
    assert!(worst_h < 1e-9, "bias off by {worst_h:e}");
    assert!(worst_a < 1e-9, "accelerations off by {worst_a:e}");
}
