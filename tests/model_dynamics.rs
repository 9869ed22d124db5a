//! The arm's dynamics against independent computations: the compound
//! pendulum, the mass matrix from the centre-of-mass Jacobians, the bias from
//! numerical derivatives of the Lagrangian, and forward/inverse consistency.

mod common;

use common::{FiniteMax, random_vector, rng};
use nalgebra::{Matrix2x3, Matrix3, Vector2, Vector3};

use duet::model::ArmModel;
use duet::robot::{Arm, ArmSide, Robot};

fn models() -> [(ArmSide, ArmModel, Arm); 2] {
    let robot = Robot::dual_planar();
    ArmSide::BOTH.map(|side| (side, ArmModel::of(&robot, side), *robot.arm(side)))
}

/// Jacobian of link j's centre of mass with respect to the absolute angles,
/// written out from the geometry (not from the model's coefficients).
fn com_jacobian(arm: &Arm, theta: &Vector3<f64>, j: usize) -> Matrix2x3<f64> {
    let mut jac = Matrix2x3::zeros();
    for k in 0..=j {
        let lever = if k < j {
            arm.links[k].length
        } else {
            arm.links[j].com
        };
        jac[(0, k)] = lever * theta[k].cos();
        jac[(1, k)] = lever * theta[k].sin();
    }
    jac
}

fn independent_mass_matrix(arm: &Arm, theta: &Vector3<f64>) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for j in 0..3 {
        let jc = com_jacobian(arm, theta, j);
        m += arm.links[j].mass * jc.transpose() * jc;
        m[(j, j)] += arm.links[j].inertia;
    }
    m
}

#[test]
fn a_single_link_is_a_compound_pendulum() {
    let mut robot = Robot::dual_planar();
    // Links 2 and 3 nearly massless: link 1 swings alone.
    for link in &mut robot.left.links[1..] {
        link.mass = 1e-12;
        link.inertia = 1e-15;
    }
    let model = ArmModel::of(&robot, ArmSide::Left);
    let l = robot.left.links[0];
    for theta1 in [0.3, 1.0, -2.0, 3.0] {
        let theta = Vector3::new(theta1, theta1 + 0.4, theta1 - 0.2);
        let acc = model.forward_dynamics(
            &theta,
            &Vector3::new(2.0, -1.0, 0.5),
            &Vector3::zeros(),
            None,
        );
        let pendulum = -l.mass * 9.81 * l.com * theta1.sin() / (l.inertia + l.mass * l.com * l.com);
        assert!(
            (acc[0] - pendulum).abs() < 1e-9 * pendulum.abs(),
            "{} vs {pendulum}",
            acc[0]
        );
    }
    // A torque at joint 1 alone drives it like a pendulum's pivot torque.
    let acc = model.forward_dynamics(
        &Vector3::zeros(),
        &Vector3::zeros(),
        &Vector3::new(2.0, 0.0, 0.0),
        None,
    );
    assert!((acc[0] - 2.0 / (l.inertia + l.mass * l.com * l.com)).abs() < 1e-9);
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_matches_the_geometry() {
    let mut rng = rng(99);
    let mut worst = 0.0f64;
    for (_, model, arm) in models() {
        let smallest_inertia = arm
            .links
            .iter()
            .map(|l| l.inertia)
            .fold(f64::INFINITY, f64::min);
        for _ in 0..500 {
            let theta = random_vector(&mut rng, -10.0, 10.0);
            let m = model.mass_matrix(&theta);
            assert_eq!(m, m.transpose());
            let eigen = m.symmetric_eigenvalues();
            // M = Σ m·JᵀJ + diag(J): no eigenvalue below the smallest J.
            assert!(eigen.min() >= smallest_inertia * (1.0 - 1e-12), "{eigen}");
            worst = worst.finite_max((m - independent_mass_matrix(&arm, &theta)).amax());
        }
    }
    assert!(
        worst < 1e-14,
        "mass matrix differs from Σ m JᵀJ + J by {worst}"
    );
}

#[test]
fn bias_is_the_lagrangian_derivative() {
    let mut rng = rng(7);
    let h = 1e-6;
    for (_, model, _) in models() {
        for _ in 0..50 {
            let theta = random_vector(&mut rng, -3.0, 3.0);
            let omega = random_vector(&mut rng, -4.0, 4.0);
            // c = Ṁω − ∂T/∂θ, both by central differences.
            let m_dot = (model.mass_matrix(&(theta + h * omega))
                - model.mass_matrix(&(theta - h * omega)))
                / (2.0 * h);
            let mut grad_t = Vector3::zeros();
            let mut grad_v = Vector3::zeros();
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = h;
                grad_t[k] = (model.kinetic_energy(&(theta + e), &omega)
                    - model.kinetic_energy(&(theta - e), &omega))
                    / (2.0 * h);
                grad_v[k] = (model.potential_energy(&(theta + e))
                    - model.potential_energy(&(theta - e)))
                    / (2.0 * h);
            }
            let bias = model.bias(&theta, &omega);
            let coriolis = m_dot * omega - grad_t;
            assert!(
                (bias.coriolis - coriolis).amax() < 1e-6,
                "{} vs {coriolis}",
                bias.coriolis
            );
            assert!(
                (bias.gravity - grad_v).amax() < 1e-6,
                "{} vs {grad_v}",
                bias.gravity
            );
        }
    }
}

#[test]
fn inverse_dynamics_undoes_forward_dynamics() {
    let mut rng = rng(42);
    let mut robot = Robot::dual_planar();
    for side in ArmSide::BOTH {
        robot.arm_mut(side).links[1].friction = 0.7;
    }
    let mut worst = 0.0f64;
    for side in ArmSide::BOTH {
        let model = ArmModel::of(&robot, side);
        for i in 0..1000 {
            let theta = random_vector(&mut rng, -6.0, 6.0);
            let omega = random_vector(&mut rng, -5.0, 5.0);
            let torque = random_vector(&mut rng, -50.0, 50.0);
            let wrench = random_vector(&mut rng, -20.0, 20.0);
            let wrench = (i % 2 == 0).then_some(&wrench);
            let acc = model.forward_dynamics(&theta, &omega, &torque, wrench);
            let back = model.inverse_dynamics(&theta, &omega, &acc, wrench);
            worst = worst.finite_max((back - torque).amax());
        }
    }
    eprintln!("inverse(forward(T)) − T: worst {worst:e} N·m");
    assert!(worst < 1e-10, "inverse(forward(T)) − T up to {worst} N·m");
}

#[test]
fn gravity_torque_holds_the_arm_still() {
    let mut rng = rng(3);
    for (_, model, _) in models() {
        for _ in 0..100 {
            let theta = random_vector(&mut rng, -3.2, 3.2);
            let hold = model.gravity_torque(&theta);
            let acc = model.forward_dynamics(&theta, &Vector3::zeros(), &hold, None);
            assert!(acc.amax() < 1e-12, "{acc}");
        }
    }
}

#[test]
fn tip_wrench_enters_as_jacobian_transpose_like_eq_21() {
    let (_, model, arm) = models()[0];
    let theta: Vector3<f64> = Vector3::new(0.4, -0.3, 1.1);
    let (fx, fy, mz) = (3.0, -2.0, 0.5);
    let wrench = Vector3::new(fx, fy, mz);
    // A static wrench is balanced by T = −S⁻¹·Jᵀ·F; eq. (21) written per link.
    let expected = Vector3::from_fn(|k, _| {
        let l = arm.links[k].length;
        (fx * theta[k].cos() + fy * theta[k].sin()) * l + if k == 2 { mz } else { 0.0 }
    });
    let generalized = ArmModel::torque_to_generalized(&model.inverse_dynamics(
        &theta,
        &Vector3::zeros(),
        &Vector3::zeros(),
        Some(&wrench),
    )) - model.bias(&theta, &Vector3::zeros()).gravity;
    assert!(
        (generalized + expected).amax() < 1e-12,
        "{generalized} vs −{expected}"
    );
}

#[test]
fn energy_is_half_omega_m_omega_plus_height() {
    let (_, model, arm) = models()[1];
    let theta: Vector3<f64> = Vector3::new(0.2, 1.3, -0.7);
    let omega = Vector3::new(1.0, -2.0, 3.0);
    let mut kinetic = 0.0;
    let mut potential = 0.0;
    let mut joint = arm.base;
    for j in 0..3 {
        let e: Vector2<f64> = Vector2::new(theta[j].sin(), -theta[j].cos());
        let com = joint + arm.links[j].com * e;
        let v = com_jacobian(&arm, &theta, j) * omega;
        kinetic += 0.5 * arm.links[j].mass * v.norm_squared()
            + 0.5 * arm.links[j].inertia * omega[j] * omega[j];
        potential += arm.links[j].mass * 9.81 * com.y;
        joint += arm.links[j].length * e;
    }
    assert!((model.kinetic_energy(&theta, &omega) - kinetic).abs() < 1e-13);
    assert!((model.potential_energy(&theta) - potential).abs() < 1e-13);
}
