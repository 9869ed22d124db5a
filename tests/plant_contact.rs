//! Contacts as events the script relies on: a squeezed object holds or slides
//! depending on 2μF against mg, a dropped object comes to rest on a table,
//! and the energy books balance with torques and contacts.

use nalgebra::{Vector2, Vector3};

use duet::model::{ArmModel, Elbow, TipPose};
use duet::plant::{ArmState, FixtureBox, ObjectSpec, Plant, TipSensor};
use duet::robot::{ArmSide, Robot};

const BLOCK_CENTRE: Vector2<f64> = Vector2::new(0.3, -0.7);
const BLOCK_WIDTH: f64 = 0.1;

/// Holds each tip at a height and tip angle while pushing it sideways into
/// the object with `push` newtons: gravity compensation plus Jᵀ of a tip
/// wrench, PD on y and φ, force control with damping along x.
struct Squeeze {
    push: f64,
    height: [f64; 2],
    phi: [f64; 2],
}

impl Squeeze {
    fn torques(&self, plant: &Plant, side: ArmSide) -> Vector3<f64> {
        let model = plant.model(side);
        let arm = plant.arm(side);
        let pose = model.tip_pose(&arm.theta);
        let jac = model.jacobian(&arm.theta);
        let rate = jac * arm.omega;
        let a = side.index();
        let inward = if side == ArmSide::Left { 1.0 } else { -1.0 };
        let wrench = Vector3::new(
            inward * self.push - 20.0 * rate[0],
            2000.0 * (self.height[a] - pose.y) - 60.0 * rate[1],
            20.0 * (self.phi[a] - pose.phi) - 1.0 * rate[2],
        );
        let generalized =
            model.bias(&arm.theta, &Vector3::zeros()).gravity + jac.transpose() * wrench;
        ArmModel::generalized_to_torque(&generalized)
    }

    fn apply(&self, plant: &mut Plant) {
        for side in ArmSide::BOTH {
            let torque = self.torques(plant, side);
            plant
                .set_torques(side, torque)
                .unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

/// Both tips against the sides of a block, pressed in by push / stiffness.
fn grasp(robot: &Robot, block: ObjectSpec, fixtures: &[FixtureBox], push: f64) -> (Plant, Squeeze) {
    let mut plant = Plant::new(robot, &[block], fixtures).unwrap_or_else(|e| panic!("{e}"));
    let pad = robot.contact.pad_radius;
    let press = push / robot.contact.tip_stiffness;
    let half = BLOCK_WIDTH / 2.0;
    let poses = [
        TipPose::new(
            BLOCK_CENTRE.x - half - pad + press,
            BLOCK_CENTRE.y,
            std::f64::consts::FRAC_PI_2,
        ),
        TipPose::new(
            BLOCK_CENTRE.x + half + pad - press,
            BLOCK_CENTRE.y,
            -std::f64::consts::FRAC_PI_2,
        ),
    ];
    for (side, pose) in ArmSide::BOTH.into_iter().zip(poses) {
        let theta = plant
            .model(side)
            .inverse_kinematics(&pose, Elbow::default_for(side))
            .unwrap_or_else(|e| panic!("{e}"));
        plant.set_arm(
            side,
            ArmState {
                theta,
                omega: Vector3::zeros(),
            },
        );
    }
    let control = Squeeze {
        push,
        height: [BLOCK_CENTRE.y; 2],
        phi: [poses[0].phi, poses[1].phi],
    };
    (plant, control)
}

/// How far the block slid down between the tips (block centre relative to
/// the mean tip height) over `duration` seconds at step `dt`, and what the
/// tip sensors read at the end.
fn slip(push: f64, mass: f64, duration: f64, dt: f64) -> (f64, [TipSensor; 2]) {
    let robot = Robot::dual_planar();
    let block = ObjectSpec::new("block", BLOCK_WIDTH, 0.4, mass, BLOCK_CENTRE, 0.0);
    let (mut plant, control) = grasp(&robot, block, &[], push);
    let relative = |plant: &Plant| {
        let tips = ArmSide::BOTH.map(|side| plant.model(side).tip_pose(&plant.arm(side).theta).y);
        plant.object(0).map_or(f64::NAN, |o| o.position.y) - (tips[0] + tips[1]) / 2.0
    };
    let start = relative(&plant);
    for _ in 0..(duration / dt).round() as usize {
        control.apply(&mut plant);
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    let sensors = plant.tip_sensors();
    assert!(
        sensors.iter().all(|s| s.object == Some(0)),
        "the tips must still touch the block"
    );
    (start - relative(&plant), sensors)
}

#[test]
fn a_block_squeezed_with_enough_friction_creeps_less_than_the_bound() {
    let (push, mass, mu) = (10.0, 0.3, Robot::dual_planar().contact.grip_friction);
    let g = 9.81;
    assert!(2.0 * mu * push > mass * g);
    // docs/dynamics.md: held by regularized friction, the block creeps at
    // v = v_s·r/√(1 − r²) with r = m·g / (2·μ·F).
    let r = mass * g / (2.0 * mu * push);
    let creep = Robot::dual_planar().contact.slip_velocity * r / (1.0 - r * r).sqrt();
    let (slid, sensors) = slip(push, mass, 2.0, 5e-5);
    eprintln!(
        "held block slid {slid:e} m in 2 s; creep bound {:e} m",
        creep * 2.0
    );
    // Each tip is pushed back with the grip force and carries half the
    // weight: the block pulls it down.
    for (sensor, outward) in sensors.iter().zip([-1.0, 1.0]) {
        assert!((sensor.normal - push).abs() < 0.01 * push, "{sensor:?}");
        assert!(
            (sensor.normal_direction - Vector2::new(outward, 0.0)).norm() < 1e-3,
            "{sensor:?}"
        );
        assert!(
            (sensor.tangential.abs() - mass * g / 2.0).abs() < 0.01 * mass * g,
            "{sensor:?}"
        );
        let expected = Vector2::new(outward * push, -mass * g / 2.0);
        assert!((sensor.force - expected).norm() < 0.02 * push, "{sensor:?}");
    }
    assert!(
        slid < creep * 2.0 * 1.1 + 1e-5,
        "slid {slid} m, bound {} m",
        creep * 2.0
    );
    assert!(slid < 1e-3, "slid {slid} m");
    assert!(slid > 0.0);
}

/// docs/dynamics.md: past the friction's stability bound (8e-5 s for this
/// grip) the held block chatters but stays held, and its creep grows with
/// the step: 0.81 mm, 1.2 mm and 3.0 mm in 2 s at 8e-5, 1e-4 and 2e-4 s.
#[test]
fn a_step_past_the_friction_bound_chatters_but_holds() {
    let documented = [(8e-5, 0.81e-3), (1e-4, 1.2e-3), (2e-4, 3.0e-3)];
    let mut before = 0.0;
    for (dt, figure) in documented {
        let (slid, _) = slip(10.0, 0.3, 2.0, dt);
        eprintln!("dt {dt:e} s: slid {slid:e} m in 2 s");
        assert!(
            (slid - figure).abs() < 0.1 * figure,
            "dt {dt}: slid {slid} m, docs say {figure} m"
        );
        assert!(slid > before, "creep must grow with the step");
        before = slid;
    }
}

#[test]
fn a_block_squeezed_too_lightly_slides_down() {
    let (push, mass) = (2.0, 0.3);
    assert!(2.0 * 0.5 * push < mass * 9.81);
    let (slid, _) = slip(push, mass, 0.2, 5e-5);
    // Sliding against full friction: a = g − 2μF/m = 3.1 m/s², 6 cm in 0.2 s.
    let expected = 0.5 * (9.81 - 2.0 * 0.5 * push / mass) * 0.2 * 0.2;
    eprintln!("light grip: slid {slid} m in 0.2 s, {expected} m expected");
    assert!(
        (slid - expected).abs() < 0.15 * expected,
        "slid {slid} m, expected {expected} m"
    );
}

#[test]
fn a_dropped_block_comes_to_rest_on_the_table() {
    let robot = Robot::dual_planar();
    let (mass, size) = (0.5, 0.1);
    let table_top = -0.8;
    let table = FixtureBox::slab(Vector2::new(0.3, table_top), 0.6, 0.05);
    let block = ObjectSpec::new(
        "block",
        size,
        size,
        mass,
        Vector2::new(0.3, table_top + size / 2.0 + 0.02),
        0.05,
    );
    let mut plant = Plant::new(&robot, &[block], &[table]).unwrap_or_else(|e| panic!("{e}"));
    let dt = 1e-4;
    for _ in 0..15_000 {
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    let rest = plant.object(0).unwrap_or_default();
    let (s, c) = rest.angle.sin_cos();
    let lowest = (0..4)
        .map(|k| {
            let (sx, sy) = ([-1.0, 1.0, 1.0, -1.0][k], [-1.0, -1.0, 1.0, 1.0][k]);
            let local = Vector2::new(sx * size / 2.0, sy * size / 2.0);
            rest.position.y + s * local.x + c * local.y
        })
        .fold(f64::INFINITY, f64::min);
    let penetration = table_top - lowest;
    // docs/dynamics.md: at rest on two corners each carries m·g/2.
    let documented = mass * 9.81 / (2.0 * robot.contact.surface_stiffness);
    eprintln!("resting penetration {penetration:e} m, documented {documented:e} m");
    assert!(
        penetration > 0.5 * documented,
        "{penetration} m: not resting on the table"
    );
    assert!(
        penetration <= 1.05 * documented,
        "{penetration} m sinks deeper than {documented} m"
    );
    assert!(
        rest.velocity.norm() < 1e-5 && rest.omega.abs() < 1e-4,
        "{rest:?}"
    );
    assert!(
        rest.angle.abs() < 1e-3 || (rest.angle.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-3
    );
}

#[test]
fn energy_changes_by_actuator_power_minus_dissipation() {
    let mut robot = Robot::dual_planar();
    robot.left.links[1].friction = 0.3;
    robot.right.links[2].friction = 0.1;
    let table = FixtureBox::slab(Vector2::new(0.3, BLOCK_CENTRE.y - 0.05), 0.4, 0.05);
    let block = ObjectSpec::new(
        "block",
        BLOCK_WIDTH,
        BLOCK_WIDTH,
        0.3,
        BLOCK_CENTRE + Vector2::new(0.0, 0.002),
        0.0,
    );
    let (mut plant, mut control) = grasp(&robot, block, &[table], 6.0);
    // Landings switch the contact damping on within a step, an O(dt) error of
    // the trapezoidal sum per landing: the mismatch is 2.7e-4 at dt = 1e-4,
    // 1.2e-4 at 5e-5, 4.4e-6 at 2.5e-5.
    let dt = 2.5e-5;
    let (mut change, mut supplied, mut dissipated, mut actuated) = (0.0, 0.0, 0.0, 0.0);
    let (mut on_table, mut lifted) = (false, false);
    for n in 0..(1.0 / dt) as usize {
        // Lift and lower the block off the table and back, 2 Hz.
        let lift = 0.01 * (1.0 - (std::f64::consts::TAU * 2.0 * n as f64 * dt).cos());
        control.height = [BLOCK_CENTRE.y + lift; 2];
        control.apply(&mut plant);
        let (e0, p0) = (plant.energy().total(), plant.power());
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        // Torques are held over the step, so the end-of-step power uses them.
        let (e1, p1) = (plant.energy().total(), plant.power());
        change += e1 - e0;
        supplied += 0.5 * dt * ((p0.actuator - p0.dissipated) + (p1.actuator - p1.dissipated));
        dissipated += 0.5 * dt * (p0.dissipated + p1.dissipated);
        actuated += 0.5 * dt * (p0.actuator.abs() + p1.actuator.abs());
        // The block's bottom is BLOCK_WIDTH / 2 below its centre, the table
        // top at BLOCK_CENTRE.y − BLOCK_WIDTH / 2.
        let y = plant.object(0).map_or(f64::NAN, |o| o.position.y);
        on_table |= y < BLOCK_CENTRE.y;
        lifted |= y > BLOCK_CENTRE.y + 0.01;
    }
    let mismatch = (change - supplied).abs() / (dissipated + actuated);
    eprintln!(
        "energy change {change:.6} J, ∫(P_act − P_diss) {supplied:.6} J, dissipated {dissipated:.4} J, relative mismatch {mismatch:e}"
    );
    assert!(
        on_table && lifted,
        "the block must have been lifted off the table and put back"
    );
    assert!(dissipated > 1e-3, "only {dissipated} J dissipated");
    assert!(mismatch < 2e-5, "mismatch {mismatch}");
}

/// A peg dropped over a hole: centred, it falls to the floor; straddling the
/// left rim's inner corner, it stays on top of the socket.
fn drop_peg(offset: f64) -> (f64, Plant) {
    let top = Vector2::new(0.3, -0.8);
    let (width, depth) = (0.06, 0.05);
    let hole = FixtureBox::hole(top, width, depth);
    let peg_height = 0.08;
    let start = Vector2::new(top.x + offset, top.y + peg_height / 2.0 + 0.01);
    let peg = ObjectSpec::new("peg", 0.04, peg_height, 0.2, start, 0.0);
    let mut plant =
        Plant::new(&Robot::dual_planar(), &[peg], &hole).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..10_000 {
        plant.step(1e-4).unwrap_or_else(|e| panic!("{e}"));
    }
    let bottom = plant
        .object(0)
        .map_or(f64::NAN, |o| o.position.y - peg_height / 2.0);
    (bottom - top.y, plant)
}

#[test]
fn a_centred_peg_falls_into_the_hole_and_rests_on_its_floor() {
    let (bottom, plant) = drop_peg(0.0);
    assert!(
        (bottom + 0.05).abs() < 1e-4,
        "peg bottom {bottom} m from the opening, floor at −0.05 m"
    );
    assert!(plant.object(0).is_some_and(|o| o.velocity.norm() < 1e-4));
}

#[test]
fn a_peg_over_the_rim_corner_stays_on_top() {
    // The peg spans x ∈ [0.245, 0.285] and the left rim ends at 0.27: the
    // rim's corner holds the peg's bottom face, its centre of mass is over
    // the rim.
    let (bottom, plant) = drop_peg(-0.035);
    let peg = plant.object(0).unwrap_or_default();
    eprintln!("peg on the rim: {peg:?}, bottom {bottom}");
    assert!(
        bottom.abs() < 1e-4,
        "peg bottom {bottom} m from the rim top"
    );
    assert!(peg.angle.abs() < 1e-3, "{peg:?}");
    assert!(peg.velocity.norm() < 1e-4, "{peg:?}");
}

#[test]
fn a_block_dropped_on_another_stacks_on_it() {
    let robot = Robot::dual_planar();
    let table_top = -0.8;
    let table = FixtureBox::slab(Vector2::new(0.3, table_top), 0.6, 0.05);
    let lower = ObjectSpec::new(
        "lower",
        0.2,
        0.1,
        1.0,
        Vector2::new(0.3, table_top + 0.05),
        0.0,
    );
    let upper = ObjectSpec::new(
        "upper",
        0.06,
        0.06,
        0.2,
        Vector2::new(0.32, table_top + 0.15),
        0.0,
    );
    let mut plant = Plant::new(&robot, &[lower, upper], &[table]).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..15_000 {
        plant.step(1e-4).unwrap_or_else(|e| panic!("{e}"));
    }
    let [lower, upper] = [0, 1].map(|i| plant.object(i).unwrap_or_default());
    // The upper block stands on two corners (0.1 kg each) on the lower one,
    // which stands on two corners (0.6 kg each) on the table.
    let k = robot.contact.surface_stiffness;
    let lower_sink = 0.6 * 9.81 / k;
    let upper_sink = 0.1 * 9.81 / k;
    let expected = table_top + 0.1 - lower_sink + 0.03 - upper_sink;
    assert!(
        (lower.position.y - (table_top + 0.05 - lower_sink)).abs() < 2e-6,
        "{lower:?}"
    );
    assert!((upper.position.y - expected).abs() < 2e-6, "{upper:?}");
    assert!(
        upper.velocity.norm() < 1e-5 && (upper.position.x - 0.32).abs() < 1e-4,
        "{upper:?}"
    );
}
