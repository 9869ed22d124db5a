//! Passive arms conserve energy under RK4, and halving the step shows each
//! integrator's order.

mod common;

use common::FiniteMax;

use nalgebra::Vector3;

use duet::plant::{ArmState, Integrator, Plant};
use duet::robot::{ArmSide, Robot};

fn passive(left: ArmState, right: ArmState, integrator: Integrator) -> Plant {
    let mut plant = Plant::new(&Robot::dual_planar(), &[], &[])
        .unwrap_or_else(|e| panic!("{e}"))
        .with_integrator(integrator);
    plant.set_arm(ArmSide::Left, left);
    plant.set_arm(ArmSide::Right, right);
    plant
}

fn state(theta: [f64; 3], omega: [f64; 3]) -> ArmState {
    ArmState {
        theta: Vector3::from(theta),
        omega: Vector3::from(omega),
    }
}

/// Energy of both arms hanging still: the least the plant can have.
fn rest_energy() -> f64 {
    passive(ArmState::default(), ArmState::default(), Integrator::Rk4)
        .energy()
        .total()
}

#[test]
fn passive_arms_keep_their_energy_for_ten_seconds() {
    let starts = [
        (
            state([1.0, -0.5, 2.0], [0.0, 1.0, -2.0]),
            state([-0.8, 0.3, 1.5], [1.0, 0.0, 3.0]),
        ),
        (
            state([2.5, 2.0, -1.0], [0.0, 0.0, 0.0]),
            state([0.1, -2.8, 0.4], [-2.0, 1.5, 0.0]),
        ),
        (
            state([0.2, 0.3, 0.1], [0.5, -0.5, 0.5]),
            state([3.0, 0.0, -3.0], [0.0, 2.0, -4.0]),
        ),
    ];
    let floor = rest_energy();
    for (left, right) in starts {
        let mut plant = passive(left, right, Integrator::Rk4);
        let e0 = plant.energy().total();
        let mut worst = 0.0f64;
        for step in 1..=100_000 {
            plant.step(1e-4).unwrap_or_else(|e| panic!("{e}"));
            if step % 100 == 0 {
                worst = worst.finite_max((plant.energy().total() - e0).abs());
            }
        }
        // Relative to the energy above the resting state, the part that moves.
        let drift = worst / (e0 - floor);
        eprintln!("relative energy drift {drift:e}");
        assert!(
            drift < 1e-6,
            "relative energy drift {drift:e} from {left:?}, {right:?}"
        );
        assert!((plant.time() - 10.0).abs() < 1e-9);
    }
}

/// Both arms' angles and rates after `t` seconds with step `dt`.
fn final_state(integrator: Integrator, dt: f64, t: f64) -> nalgebra::SVector<f64, 12> {
    let mut plant = passive(
        state([0.6, -0.3, 0.9], [0.0, 1.0, -1.0]),
        state([-0.5, 0.3, 0.8], [1.0, 0.0, 1.5]),
        integrator,
    );
    let steps = (t / dt).round() as usize;
    for _ in 0..steps {
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    let [l, r] = ArmSide::BOTH.map(|side| plant.arm(side));
    nalgebra::SVector::<f64, 12>::from_iterator(
        l.theta
            .iter()
            .chain(&l.omega)
            .chain(&r.theta)
            .chain(&r.omega)
            .copied(),
    )
}

/// log2 of the ratio of successive differences under step halving.
fn observed_order(integrator: Integrator, dt: f64) -> f64 {
    let coarse = final_state(integrator, dt, 1.0);
    let middle = final_state(integrator, dt / 2.0, 1.0);
    let fine = final_state(integrator, dt / 4.0, 1.0);
    ((coarse - middle).norm() / (middle - fine).norm()).log2()
}

#[test]
fn rk4_is_fourth_order() {
    // 4.11 here; it tends to 4 as the step shrinks (4.43 at 2e-2).
    let order = observed_order(Integrator::Rk4, 1e-3);
    eprintln!("RK4 observed order {order}");
    assert!((order - 4.0).abs() < 0.2, "observed order {order}");
}

#[test]
fn semi_implicit_euler_is_first_order() {
    let order = observed_order(Integrator::Euler, 1e-3);
    eprintln!("semi-implicit Euler observed order {order}");
    assert!((order - 1.0).abs() < 0.05, "observed order {order}");
}

#[test]
fn semi_implicit_euler_drifts_more_than_rk4() {
    let run = |integrator| {
        let mut plant = passive(
            state([1.0, -0.5, 2.0], [0.0, 1.0, -2.0]),
            ArmState::default(),
            integrator,
        );
        let e0 = plant.energy().total();
        let mut worst = 0.0f64;
        for _ in 0..2000 {
            plant.step(1e-3).unwrap_or_else(|e| panic!("{e}"));
            worst = worst.finite_max((plant.energy().total() - e0).abs());
        }
        worst
    };
    let (rk4, euler) = (run(Integrator::Rk4), run(Integrator::Euler));
    assert!(
        rk4 * 100.0 < euler,
        "RK4 drift {rk4:e} J, Euler {euler:e} J"
    );
}

#[test]
fn energy_rate_is_actuator_power_minus_friction_at_every_instant() {
    let mut robot = Robot::dual_planar();
    for side in ArmSide::BOTH {
        robot.arm_mut(side).links[0].friction = 0.4;
        robot.arm_mut(side).links[2].friction = 0.05;
    }
    let mut plant = Plant::new(&robot, &[], &[]).unwrap_or_else(|e| panic!("{e}"));
    plant.set_arm(ArmSide::Left, state([1.0, -0.5, 2.0], [0.0, 1.0, -2.0]));
    let torque = Vector3::new(12.0, -6.0, 1.5);
    for side in ArmSide::BOTH {
        plant
            .set_torques(side, torque)
            .unwrap_or_else(|e| panic!("{e}"));
    }
    let dt = 1e-4;
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    let mut energies = vec![plant.energy().total()];
    let mut rates = vec![plant.power()];
    for _ in 0..2000 {
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        energies.push(plant.energy().total());
        rates.push(plant.power());
    }
    // Central differences of E against P_act − P_diss at the same instant.
    for k in 1..energies.len() - 1 {
        let de_dt = (energies[k + 1] - energies[k - 1]) / (2.0 * dt);
        let p = rates[k].actuator - rates[k].dissipated;
        worst = worst.finite_max((de_dt - p).abs());
        scale = scale.finite_max(rates[k].actuator.abs() + rates[k].dissipated);
        assert!(rates[k].dissipated > 0.0);
    }
    assert!(
        worst < 1e-5 * scale,
        "dE/dt − P off by {worst} W of {scale} W"
    );
}

#[test]
fn coulomb_friction_dissipates_and_a_disturbance_does_work_at_every_instant() {
    let mut plant = Plant::new(&Robot::dual_planar(), &[], &[]).unwrap_or_else(|e| panic!("{e}"));
    plant.set_arm(ArmSide::Left, state([1.0, -0.5, 2.0], [0.0, 1.0, -2.0]));
    plant.set_arm(ArmSide::Right, state([0.3, 0.8, 1.2], [0.5, -0.2, 0.05]));
    plant
        .set_joint_friction(ArmSide::Left, [0.8, 0.0, 0.3])
        .unwrap_or_else(|e| panic!("{e}"));
    plant
        .set_joint_friction(ArmSide::Right, [0.5, 0.5, 0.5])
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        plant
            .set_joint_friction(ArmSide::Left, [0.1, -0.2, 0.0])
            .is_err()
    );
    assert!(
        plant
            .set_joint_friction(ArmSide::Left, [f64::NAN, 0.0, 0.0])
            .is_err()
    );
    for side in ArmSide::BOTH {
        plant
            .set_torques(side, Vector3::new(8.0, -4.0, 1.0))
            .unwrap_or_else(|e| panic!("{e}"));
    }
    plant.set_disturbance(ArmSide::Right, Vector3::new(-3.0, 2.0, 0.4));
    let dt = 1e-4;
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    let mut energies = vec![plant.energy().total()];
    let mut rates = vec![plant.power()];
    for _ in 0..2000 {
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        energies.push(plant.energy().total());
        rates.push(plant.power());
    }
    let mut disturbance = 0.0f64;
    for k in 1..energies.len() - 1 {
        let de_dt = (energies[k + 1] - energies[k - 1]) / (2.0 * dt);
        let r = rates[k];
        let p = r.actuator + r.disturbance - r.dissipated;
        worst = worst.finite_max((de_dt - p).abs());
        scale = scale.finite_max(r.actuator.abs() + r.disturbance.abs() + r.dissipated);
        disturbance = disturbance.finite_max(r.disturbance.abs());
        // Coulomb friction only ever takes energy (no viscous friction here).
        assert!(r.dissipated >= 0.0, "{r:?}");
    }
    assert!(disturbance > 0.1, "the disturbance did no work");
    assert!(
        worst < 1e-5 * scale,
        "dE/dt − P off by {worst} W of {scale} W"
    );
}
