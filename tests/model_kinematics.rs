//! Kinematics: the Jacobian and its rate against finite differences, the
//! inverse kinematics round trip, the elbow default of the dual arm, reach and
//! singularity.

mod common;

use common::{FiniteMax, random_vector, rng};
use nalgebra::{Vector2, Vector3};

use duet::model::{ArmModel, Elbow, IkError, TipPose};
use duet::robot::{ArmSide, Robot};

fn model(side: ArmSide) -> ArmModel {
    ArmModel::of(&Robot::dual_planar(), side)
}

#[test]
fn forward_kinematics_follows_the_paper_convention() {
    let m = model(ArmSide::Right);
    let theta = Vector3::new(0.3, -1.2, 2.0);
    let [l1, l2, l3] = m.lengths();
    let x = 0.6 + l1 * 0.3f64.sin() + l2 * (-1.2f64).sin() + l3 * 2.0f64.sin();
    let y = -l1 * 0.3f64.cos() - l2 * (-1.2f64).cos() - l3 * 2.0f64.cos();
    let pose = m.tip_pose(&theta);
    assert!((pose.x - x).abs() < 1e-15 && (pose.y - y).abs() < 1e-15 && pose.phi == 2.0);
    let joints = m.joint_positions(&theta);
    assert_eq!(joints[0], Vector2::new(0.6, 0.0));
    assert!((joints[3] - pose.position()).norm() < 1e-15);
    assert!(((joints[2] - joints[1]).norm() - l2).abs() < 1e-15);
    // Hanging straight down.
    let down = m.tip_pose(&Vector3::zeros());
    assert!((down.x - 0.6).abs() < 1e-15 && (down.y + 1.05).abs() < 1e-15);
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = rng(11);
    let h = 1e-6;
    let mut worst = 0.0f64;
    for side in ArmSide::BOTH {
        let m = model(side);
        for _ in 0..200 {
            let theta = random_vector(&mut rng, -4.0, 4.0);
            let omega = random_vector(&mut rng, -3.0, 3.0);
            let jac = m.jacobian(&theta);
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = h;
                let column = (m.tip_pose(&(theta + e)).to_vector()
                    - m.tip_pose(&(theta - e)).to_vector())
                    / (2.0 * h);
                worst = worst.finite_max((column - jac.column(k)).amax());
            }
            // J̇·ω as the rate of J·ω along ω.
            let jdot = (m.jacobian(&(theta + h * omega)) - m.jacobian(&(theta - h * omega)))
                / (2.0 * h)
                * omega;
            assert!((jdot - m.jacobian_dot_omega(&theta, &omega)).amax() < 1e-7);
        }
    }
    eprintln!("Jacobian against central differences: worst {worst:e}");
    assert!(worst < 1e-9, "Jacobian off by {worst}");
}

#[test]
fn inverse_kinematics_round_trips_to_a_nanometre() {
    let mut rng = rng(5);
    let mut worst = 0.0f64;
    let mut solved = 0;
    for side in ArmSide::BOTH {
        let m = model(side);
        for _ in 0..2000 {
            let theta = random_vector(&mut rng, -3.1, 3.1);
            let pose = m.tip_pose(&theta);
            for elbow in [Elbow::Positive, Elbow::Negative] {
                let Ok(ik) = m.inverse_kinematics(&pose, elbow) else {
                    panic!("a pose the arm reached must be reachable: {pose:?}");
                };
                let back = m.tip_pose(&ik);
                worst = worst.finite_max((back.position() - pose.position()).norm());
                assert_eq!(Elbow::of(&ik), elbow);
                assert_eq!(ik[2], pose.phi);
                solved += 1;
            }
            // The solution in the same elbow as θ is θ itself, up to turns.
            let near = m.inverse_kinematics_near(&pose, Elbow::of(&theta), &theta);
            if let Ok(near) = near
                && m.singularity_measure(&theta) > 1e-3
            {
                assert!((near - theta).amax() < 1e-8, "{near} vs {theta}");
            }
        }
    }
    assert_eq!(solved, 8000);
    eprintln!("IK round trip: worst tip error {worst:e} m");
    assert!(worst < 1e-9, "IK round trip off by {worst} m");
}

#[test]
fn unreachable_poses_say_how_far_they_are() {
    let m = model(ArmSide::Left);
    // Wrist 1.2 m straight below the base: beyond L1 + L2 = 0.9 m.
    let pose = TipPose::new(0.0, -1.4, 0.0);
    match m.inverse_kinematics(&pose, Elbow::Positive) {
        Err(IkError::Unreachable {
            distance,
            reach_min,
            reach_max,
            margin,
        }) => {
            assert!((distance - 1.2).abs() < 1e-12);
            assert!((reach_min - 0.1).abs() < 1e-12 && (reach_max - 0.9).abs() < 1e-12);
            assert_eq!(margin, 0.0);
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // Wrist 0.85 m away: reachable, but not with a 0.1 m margin.
    let pose = TipPose::new(0.0, -1.05, 0.0);
    assert!((m.check_reach(&pose, 0.0).unwrap_or(0.0) - 0.05).abs() < 1e-12);
    assert!(matches!(
        m.check_reach(&pose, 0.1),
        Err(IkError::Unreachable { margin, .. }) if margin == 0.1
    ));
    assert!(matches!(
        m.inverse_kinematics(&TipPose::new(f64::NAN, 0.0, 0.0), Elbow::Positive),
        Err(IkError::NonFinite { .. })
    ));
}

#[test]
fn default_elbows_point_away_from_each_other_over_the_shared_workspace() {
    let left = model(ArmSide::Left);
    let right = model(ArmSide::Right);
    let mut checked = 0;
    // Tips facing each other across an object 0.06 m wide at each grid point.
    for i in 0..=10 {
        for k in 0..=7 {
            let centre = Vector2::new(0.05 + 0.05 * i as f64, -0.55 - 0.05 * k as f64);
            let poses = [
                (
                    ArmSide::Left,
                    left,
                    TipPose::new(centre.x - 0.03, centre.y, std::f64::consts::FRAC_PI_2),
                ),
                (
                    ArmSide::Right,
                    right,
                    TipPose::new(centre.x + 0.03, centre.y, -std::f64::consts::FRAC_PI_2),
                ),
            ];
            for (side, m, pose) in poses {
                let Ok(theta) = m.inverse_kinematics(&pose, Elbow::default_for(side)) else {
                    continue;
                };
                let [base, elbow, wrist, _] = m.joint_positions(&theta);
                // Which side of the base-to-wrist line the elbow is on:
                // negative cross product = the −x side for a line going down.
                let d = wrist - base;
                let e = elbow - base;
                let cross = d.x * e.y - d.y * e.x;
                match side {
                    ArmSide::Left => assert!(cross < 0.0, "left elbow at {elbow} for {pose:?}"),
                    ArmSide::Right => assert!(cross > 0.0, "right elbow at {elbow} for {pose:?}"),
                }
                checked += 1;
            }
        }
    }
    // 2 × 88 poses; the right arm cannot reach the far lower-left corner.
    assert!(checked >= 150, "only {checked} reachable poses");
}

#[test]
fn singularity_measure_is_the_normalized_jacobian_determinant() {
    let mut rng = rng(99);
    for side in ArmSide::BOTH {
        let m = model(side);
        let [l1, l2, _] = m.lengths();
        for _ in 0..100 {
            let theta = random_vector(&mut rng, -3.0, 3.0);
            let det = m.jacobian(&theta).determinant();
            assert!((det - m.jacobian_det(&theta)).abs() < 1e-14);
            assert!((det.abs() / (l1 * l2) - m.singularity_measure(&theta)).abs() < 1e-13);
        }
        // Stretched straight: singular.
        assert!(m.singularity_measure(&Vector3::new(0.4, 0.4, 1.0)) < 1e-15);
        assert!(
            (m.singularity_measure(&Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0)) - 1.0)
                .abs()
                < 1e-15
        );
    }
}

#[test]
fn joint_angles_are_relative_and_limits_apply_to_them() {
    let theta = Vector3::new(0.5, 1.25, 0.75);
    let q = ArmModel::joint_angles(&theta);
    assert_eq!(q, Vector3::new(0.5, 0.75, -0.5));
    assert_eq!(ArmModel::absolute_angles(&q), theta);
    let mut robot = Robot::dual_planar();
    robot.left.links[2].limits = Some(duet::robot::JointLimits {
        min: -0.4,
        max: 0.4,
    });
    let m = ArmModel::of(&robot, ArmSide::Left);
    match m.check_limits(&theta) {
        Err(e) => assert_eq!(
            (e.joint, e.angle, e.min, e.max),
            (duet::robot::LinkIndex::LAST, -0.5, -0.4, 0.4)
        ),
        Ok(()) => panic!("joint 3 at −0.5 rad is outside [−0.4, 0.4]"),
    }
    assert!(m.check_limits(&Vector3::new(0.5, 1.25, 1.5)).is_ok());
}
