//! Contacts as events the script relies on: a squeezed object holds or slides
//! depending on 2μF against mg, a dropped object comes to rest on a table,
//! and the energy books balance with torques and contacts.

use nalgebra::{Vector2, Vector3};

use duet::model::{ArmModel, Elbow, TipPose};
use duet::plant::{ArmState, ObjectSpec, Plant, TipSensor};
use duet::program::geometry::FixtureBox;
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
        let inward = if side == ArmSide::Left { 1.0 } else { -1.0 };
        let wrench = Vector3::new(
            inward * self.push - 20.0 * rate[0],
            2000.0 * (self.height[side] - pose.y) - 60.0 * rate[1],
            20.0 * (self.phi[side] - pose.phi) - 1.0 * rate[2],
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

/// Puts one arm still with its tip at `pose` (default elbow).
fn place_tip(plant: &mut Plant, side: ArmSide, pose: &TipPose) {
    let theta = plant
        .model(side)
        .inverse_kinematics(pose, Elbow::default_for(side))
        .unwrap_or_else(|e| panic!("{e}"));
    plant.set_arm(
        side,
        ArmState {
            theta,
            omega: Vector3::zeros(),
        },
    );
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
        place_tip(&mut plant, side, &pose);
    }
    let control = Squeeze {
        push,
        height: [BLOCK_CENTRE.y; 2],
        phi: [poses[0].phi, poses[1].phi],
    };
    (plant, control)
}

/// The plant steps docs/dynamics.md measures: from the old default 0.1 ms to
/// one step per 1 kHz control period.
const STEPS: [f64; 4] = [1e-4, 2.5e-4, 5e-4, 1e-3];

/// The steps at which a light object resting on corners (a 0.2 kg block on
/// another, a peg on a rim) must come to rest: all of them. Without the cap
/// on a surface contact's tangential damper (docs/dynamics.md, "The step")
/// it keeps rocking at 5e-4 s and 1e-3 s (|ω| ≈ 0.01 and 0.1 rad/s).
const SETTLING_STEPS: [f64; 4] = STEPS;

/// A block squeezed between the tips for some time at one step.
struct Held {
    /// How far the block sank relative to the mean tip height, halfway
    /// through and at the end, m.
    sag_halfway: f64,
    sag: f64,
    /// Σ of both tips' [`Plant::grip_slip`], m.
    slid: f64,
    /// Both tips' normal forces added, averaged over the steps, N.
    grip: f64,
    /// [`Plant::energy`]'s elastic energy at the end, J.
    elastic: f64,
    /// Where the block ends, m, and how fast it moves then, m/s.
    position: Vector2<f64>,
    velocity: Vector2<f64>,
    sensors: [TipSensor; 2],
}

fn squeeze(push: f64, mass: f64, duration: f64, dt: f64) -> Held {
    let robot = Robot::dual_planar();
    let block = ObjectSpec::new("block", BLOCK_WIDTH, 0.4, mass, BLOCK_CENTRE, 0.0);
    let (mut plant, control) = grasp(&robot, block, &[], push);
    let relative = |plant: &Plant| {
        let tips = ArmSide::BOTH.map(|side| plant.model(side).tip_pose(&plant.arm(side).theta).y);
        plant.object(0).map_or(f64::NAN, |o| o.position.y) - (tips[0] + tips[1]) / 2.0
    };
    let start = relative(&plant);
    let steps = (duration / dt).round() as usize;
    let mut sag_halfway = f64::NAN;
    let mut grip = 0.0;
    for n in 0..steps {
        if n == steps / 2 {
            sag_halfway = start - relative(&plant);
        }
        control.apply(&mut plant);
        let before: f64 = plant.tip_sensors().iter().map(|s| s.normal).sum();
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        let after: f64 = plant.tip_sensors().iter().map(|s| s.normal).sum();
        grip += 0.5 * (before + after) / steps as f64;
    }
    let sensors = plant.tip_sensors();
    assert!(
        sensors.iter().all(|s| s.object == Some(0)),
        "the tips must still touch the block"
    );
    Held {
        sag_halfway,
        sag: start - relative(&plant),
        slid: ArmSide::BOTH
            .map(|side| plant.grip_slip(side, 0).unwrap_or(f64::NAN))
            .iter()
            .sum(),
        grip,
        elastic: plant.energy().elastic,
        position: plant
            .object(0)
            .map_or(Vector2::repeat(f64::NAN), |o| o.position),
        velocity: plant
            .object(0)
            .map_or(Vector2::repeat(f64::NAN), |o| o.velocity),
        sensors,
    }
}

/// docs/dynamics.md: a grip with 2·μ·F > m·g holds the block still at every
/// step up to 1 ms. It sags by the anchor springs' stretch, m·g / (2·k) —
/// elastic, not sliding — and stops there.
#[test]
fn a_block_squeezed_with_enough_friction_holds_without_creep_at_every_step() {
    let (push, mass, mu) = (10.0, 0.3, Robot::dual_planar().contact.grip_friction);
    let g = 9.81;
    assert!(2.0 * mu * push > mass * g);
    let stretch = mass * g / (2.0 * Robot::dual_planar().contact.tip_stiffness);
    let mut ends = Vec::new();
    for dt in STEPS {
        let held = squeeze(push, mass, 2.0, dt);
        let creep = held.sag - held.sag_halfway;
        eprintln!(
            "dt {dt:e} s: sag {:.4} µm (springs {:.4} µm), creep over the last 1 s {:e} m, slid {:e} m, block at ({:.7}, {:.7})",
            held.sag * 1e6,
            stretch * 1e6,
            creep,
            held.slid,
            held.position.x,
            held.position.y
        );
        assert!(creep.abs() < 1e-6, "dt {dt}: crept {creep} m");
        assert!(held.slid < 1e-6, "dt {dt}: slid {} m", held.slid);
        assert!(
            (held.sag - stretch).abs() < 0.02 * stretch,
            "dt {dt}: sagged {} m, springs stretch {stretch} m",
            held.sag
        );
        // Each tip is pushed back with the grip force and carries half the
        // weight: the block pulls it down.
        for (sensor, outward) in held.sensors.iter().zip([-1.0, 1.0]) {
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
        // The springs store ½·k·δ² normal and ½·k·s² along the anchor at
        // each tip, with k·δ = F and k·s = m·g / 2.
        let k = Robot::dual_planar().contact.tip_stiffness;
        let stored = 2.0 * 0.5 * (push * push + (mass * g / 2.0).powi(2)) / k;
        assert!(
            (held.elastic - stored).abs() < 1e-3 * stored,
            "dt {dt}: elastic energy {} J, springs store {stored} J",
            held.elastic
        );
        ends.push((dt, held.position, held.sag));
    }
    // Converged: the same final state whatever the step.
    for (dt, position, sag) in &ends {
        let (_, reference, reference_sag) = ends[0];
        eprintln!(
            "dt {dt:e} s: block {:e} m from where it ends at {:e} s, sag {:e} m apart",
            (position - reference).norm(),
            STEPS[0],
            sag - reference_sag
        );
        assert!(
            (position - reference).norm() < 1e-5 && (sag - reference_sag).abs() < 1e-5,
            "dt {dt}: block at {position:?}, {reference:?} at {}",
            STEPS[0]
        );
    }
}

#[test]
fn a_block_squeezed_too_lightly_slides_down() {
    let (push, mass, mu, g) = (2.0, 0.3, 0.5, 9.81);
    assert!(2.0 * mu * push < mass * g);
    for dt in [1e-4, 1e-3] {
        let held = squeeze(push, mass, 0.2, dt);
        // Sliding against full friction μ·Σf_n: a = g − μ·Σf_n / m, about
        // 3.1 m/s², 0.63 m/s after 0.2 s. Σf_n as the sensors read it: the
        // arms' own motion makes the grip dip below 2·F while the block
        // starts. The friction takes about 2 ms to build up from the fresh
        // anchors (through the damper), 1.2 % of the speed here.
        let speed = -held.velocity.y;
        let expected = (g - mu * held.grip / mass) * 0.2;
        eprintln!(
            "light grip, dt {dt:e} s: falls at {speed} m/s after 0.2 s with a mean grip of {} N, {expected} m/s expected; tips slid {} m",
            held.grip, held.slid
        );
        assert!(
            (speed - expected).abs() < 0.025 * expected,
            "dt {dt}: falls at {speed} m/s, expected {expected} m/s"
        );
        assert!((held.grip - 2.0 * push).abs() < 0.1 * push);
        // Both tips slide the whole way, relative to the tips.
        assert!(
            (held.slid / 2.0 - held.sag).abs() < 0.01 * held.sag,
            "dt {dt}: slid {} m, sank {} m",
            held.slid,
            held.sag
        );
    }
}

/// A 0.1 m, 0.5 kg block resting on a table (sunk by its resting
/// penetration), its centre at x = 0.3.
fn block_on_table(velocity: f64) -> (Plant, f64) {
    let robot = Robot::dual_planar();
    let (mass, size, table_top) = (0.5, 0.1, -0.75);
    let table = FixtureBox::slab(Vector2::new(0.3, table_top), 0.6, 0.05);
    let sink = mass * 9.81 / (2.0 * robot.contact.surface_stiffness);
    let mut block = ObjectSpec::new(
        "block",
        size,
        size,
        mass,
        Vector2::new(0.3, table_top + size / 2.0 - sink),
        0.0,
    );
    block.state.velocity.x = velocity;
    let plant = Plant::new(&robot, &[block], &[table]).unwrap_or_else(|e| panic!("{e}"));
    (plant, robot.contact.surface_friction * mass * 9.81)
}

/// docs/dynamics.md: a block sliding on a table decelerates at μ·g and
/// stops after v₀² / (2·μ·g), then stays (20 µm short: the anchor springs,
/// stretched to the cone while it slid, pull it back as it stops).
#[test]
fn a_block_sliding_on_a_table_stops_at_the_coulomb_distance() {
    let v0 = 0.2;
    let mu = Robot::dual_planar().contact.surface_friction;
    let g = 9.81;
    let distance = v0 * v0 / (2.0 * mu * g);
    for dt in STEPS {
        let (mut plant, _) = block_on_table(v0);
        let x = |plant: &Plant| plant.object(0).map_or(f64::NAN, |o| o.position.x);
        let start = x(&plant);
        let mut halfway = f64::NAN;
        let mut stopped = f64::NAN;
        let steps = (0.5 / dt).round() as usize;
        for n in 1..=steps {
            plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
            if n == (0.025 / dt).round() as usize {
                halfway = plant.object(0).map_or(f64::NAN, |o| o.velocity.x);
            }
            if n == (0.2 / dt).round() as usize {
                stopped = x(&plant);
            }
        }
        let slid = x(&plant) - start;
        eprintln!(
            "dt {dt:e} s: {halfway} m/s after 25 ms ({} expected), slid {slid:e} m ({distance:e} expected), moved {:e} m after stopping",
            v0 - mu * g * 0.025,
            x(&plant) - stopped
        );
        let expected = v0 - mu * g * 0.025;
        assert!(
            (halfway - expected).abs() < 0.01 * expected,
            "dt {dt}: {halfway} m/s after 25 ms, expected {expected} m/s"
        );
        assert!(
            (slid - distance).abs() < 0.01 * distance,
            "dt {dt}: slid {slid} m, expected {distance} m"
        );
        assert!(
            (x(&plant) - stopped).abs() < 1e-6,
            "dt {dt}: crept after stopping"
        );
        assert!(plant.object(0).is_some_and(|o| o.velocity.norm() < 1e-4));
    }
}

/// The left tip pushes the resting block sideways at mid-height with
/// `push` newtons for `duration` seconds; how far the block moved, m, by
/// then and at a quarter of it.
fn push_on_table(push: f64, duration: f64, dt: f64) -> (f64, f64) {
    let (mut plant, _) = block_on_table(0.0);
    let robot = Robot::dual_planar();
    let centre = plant.object(0).map_or(Vector2::zeros(), |o| o.position);
    let pose = TipPose::new(
        centre.x - 0.05 - robot.contact.pad_radius + push / robot.contact.tip_stiffness,
        centre.y,
        std::f64::consts::FRAC_PI_2,
    );
    place_tip(&mut plant, ArmSide::Left, &pose);
    let control = Squeeze {
        push,
        height: [centre.y; 2],
        phi: [pose.phi; 2],
    };
    let x = |plant: &Plant| plant.object(0).map_or(f64::NAN, |o| o.position.x) - centre.x;
    let steps = (duration / dt).round() as usize;
    let mut quarter = f64::NAN;
    for n in 0..steps {
        if n == steps / 4 {
            quarter = x(&plant);
        }
        let torque = control.torques(&plant, ArmSide::Left);
        plant
            .set_torques(ArmSide::Left, torque)
            .unwrap_or_else(|e| panic!("{e}"));
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    assert!(plant.tip_sensor(ArmSide::Left).object == Some(0));
    (quarter, x(&plant))
}

/// A push below μ·m·g only strains the springs: F / (2·k) along the table
/// at the two corners, as much again from the block leaning over on them
/// (the push at mid-height loads the far corner by F·h/w more); above it
/// the block slides.
#[test]
fn a_block_on_a_table_holds_against_a_push_below_friction_and_slides_above() {
    let (_, limit) = block_on_table(0.0);
    let k = Robot::dual_planar().contact.surface_stiffness;
    for dt in STEPS {
        let push = 0.8 * limit;
        let (quarter, end) = push_on_table(push, 1.0, dt);
        eprintln!(
            "dt {dt:e} s: pushed with {push} N (friction {limit} N): moved {end:e} m, {:e} m in the last 3/4",
            end - quarter
        );
        assert!(
            (end - quarter).abs() < 1e-6,
            "dt {dt}: crept {} m",
            end - quarter
        );
        assert!(
            end > 0.0 && end < 1.25 * 2.0 * push / (2.0 * k),
            "dt {dt}: moved {end} m"
        );
    }
    for dt in [1e-4, 1e-3] {
        let push = 1.5 * limit;
        let (_, end) = push_on_table(push, 0.5, dt);
        eprintln!("dt {dt:e} s: pushed with {push} N: slid {end} m in 0.5 s");
        assert!(end > 5e-3, "dt {dt}: slid only {end} m");
    }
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
    for dt in STEPS {
        let mut plant = Plant::new(&robot, std::slice::from_ref(&block), &[table])
            .unwrap_or_else(|e| panic!("{e}"));
        for _ in 0..(1.5 / dt).round() as usize {
            plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        }
        let rest = plant.object(0).unwrap_or_default();
        check_rest(&robot, rest, table_top, size, mass);
    }
}

/// The block of the drop test lies still, flat, sunk by its resting
/// penetration.
fn check_rest(robot: &Robot, rest: duet::plant::BodyState, table_top: f64, size: f64, mass: f64) {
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
        let slid =
            |plant: &Plant| ArmSide::BOTH.map(|side| plant.grip_slip(side, 0).unwrap_or(0.0));
        let (e0, p0, w0, s0) = (
            plant.energy().total(),
            plant.power(),
            plant.slip_dissipation(),
            slid(&plant),
        );
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        // Torques are held over the step, so the end-of-step power uses
        // them. The anchors are too, but the end-of-step power is read after
        // their update, which dissipates in a jump; a tip that slid a
        // distance d in the step had its spring stretch by d past the cone,
        // storing ½·k·d² that the dissipated power (−k·s·v_t past the cone)
        // takes back within the step and the end-of-step reading misses.
        let (e1, p1, s1) = (plant.energy().total(), plant.power(), slid(&plant));
        let slip = plant.slip_dissipation() - w0;
        let missed: f64 = (0..2)
            .map(|a| 0.5 * robot.contact.tip_stiffness * (s1[a] - s0[a]).powi(2))
            .sum();
        change += e1 - e0;
        supplied += 0.5 * dt * ((p0.actuator - p0.dissipated) + (p1.actuator - p1.dissipated))
            + missed
            - slip;
        dissipated += 0.5 * dt * (p0.dissipated + p1.dissipated) - missed + slip;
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
fn drop_peg(offset: f64, dt: f64) -> (f64, Plant) {
    let top = Vector2::new(0.3, -0.8);
    let (width, depth) = (0.06, 0.05);
    let hole = FixtureBox::hole(top, width, depth);
    let peg_height = 0.08;
    let start = Vector2::new(top.x + offset, top.y + peg_height / 2.0 + 0.01);
    let peg = ObjectSpec::new("peg", 0.04, peg_height, 0.2, start, 0.0);
    let mut plant =
        Plant::new(&Robot::dual_planar(), &[peg], &hole).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..(1.0 / dt).round() as usize {
        plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    let bottom = plant
        .object(0)
        .map_or(f64::NAN, |o| o.position.y - peg_height / 2.0);
    (bottom - top.y, plant)
}

#[test]
fn a_centred_peg_falls_into_the_hole_and_rests_on_its_floor() {
    for dt in SETTLING_STEPS {
        let (bottom, plant) = drop_peg(0.0, dt);
        assert!(
            (bottom + 0.05).abs() < 1e-4,
            "dt {dt}: peg bottom {bottom} m from the opening, floor at −0.05 m"
        );
        assert!(plant.object(0).is_some_and(|o| o.velocity.norm() < 1e-4));
    }
}

#[test]
fn a_peg_over_the_rim_corner_stays_on_top() {
    // The peg spans x ∈ [0.245, 0.285] and the left rim ends at 0.27: the
    // rim's corner holds the peg's bottom face, its centre of mass is over
    // the rim.
    for dt in SETTLING_STEPS {
        let (bottom, plant) = drop_peg(-0.035, dt);
        let peg = plant.object(0).unwrap_or_default();
        eprintln!("dt {dt:e} s: peg on the rim: {peg:?}, bottom {bottom}");
        assert!(
            bottom.abs() < 1e-4,
            "dt {dt}: peg bottom {bottom} m from the rim top"
        );
        assert!(peg.angle.abs() < 1e-3, "dt {dt}: {peg:?}");
        assert!(peg.velocity.norm() < 1e-4, "dt {dt}: {peg:?}");
    }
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
    for dt in SETTLING_STEPS {
        let mut plant = Plant::new(&robot, &[lower.clone(), upper.clone()], &[table])
            .unwrap_or_else(|e| panic!("{e}"));
        for _ in 0..(1.5 / dt).round() as usize {
            plant.step(dt).unwrap_or_else(|e| panic!("{e}"));
        }
        let [lower, upper] = [0, 1].map(|i| plant.object(i).unwrap_or_default());
        // The upper block stands on two corners (0.1 kg each) on the lower
        // one, which stands on two corners (0.6 kg each) on the table.
        let k = robot.contact.surface_stiffness;
        let lower_sink = 0.6 * 9.81 / k;
        let upper_sink = 0.1 * 9.81 / k;
        let expected = table_top + 0.1 - lower_sink + 0.03 - upper_sink;
        assert!(
            (lower.position.y - (table_top + 0.05 - lower_sink)).abs() < 2e-6,
            "dt {dt}: {lower:?}"
        );
        assert!(
            (upper.position.y - expected).abs() < 2e-6,
            "dt {dt}: {upper:?}"
        );
        assert!(
            upper.velocity.norm() < 1e-5 && (upper.position.x - 0.32).abs() < 1e-4,
            "dt {dt}: {upper:?}"
        );
    }
}
