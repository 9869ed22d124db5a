//! Failures stop the run and say what failed: non-finite state, bad inputs,
//! bad configuration; actuators saturate and say so.

use nalgebra::{Vector2, Vector3};

use duet::plant::{
    ArmState, BodyState, MAX_OBJECTS, ObjectSpec, Plant, PlantError, Quantity, SimError, Subject,
};
use duet::program::geometry::FixtureBox;
use duet::robot::{ArmSide, LinkIndex, Robot};

fn plant() -> Plant {
    let block = ObjectSpec::new("block", 0.1, 0.1, 0.5, Vector2::new(0.3, -0.5), 0.0);
    Plant::new(&Robot::dual_planar(), &[block], &[]).unwrap_or_else(|e| panic!("{e}"))
}

fn run(plant: &mut Plant, steps: usize, dt: f64) -> Result<(), SimError> {
    for _ in 0..steps {
        plant.step(dt)?;
    }
    Ok(())
}

#[test]
fn an_injected_nan_is_named_with_arm_link_and_time() {
    let mut p = plant();
    run(&mut p, 10, 1e-3).unwrap_or_else(|e| panic!("{e}"));
    let mut arm = p.arm(ArmSide::Right);
    arm.omega[1] = f64::NAN;
    p.set_arm(ArmSide::Right, arm);
    let err = run(&mut p, 1, 1e-3).err();
    match &err {
        Some(SimError::NonFinite {
            quantity: Quantity::AngularVelocity,
            subject:
                Subject::Arm {
                    side: ArmSide::Right,
                    link: LinkIndex::SECOND,
                },
            time,
            value,
        }) => {
            assert!((time - 0.01).abs() < 1e-12, "time {time}");
            assert!(value.is_nan());
        }
        other => panic!("unexpected {other:?}"),
    }
    let text = err.map(|e| e.to_string()).unwrap_or_default();
    assert_eq!(
        text,
        "the simulation stopped at t = 0.010000 s: the angular velocity of link 2 of the right arm is NaN"
    );
    // The failed step changed nothing.
    assert!((p.time() - 0.01).abs() < 1e-12);
}

#[test]
fn an_exploding_object_is_named() {
    let mut p = plant();
    let mut block = p.object(0).unwrap_or_default();
    block.velocity.x = 2e10;
    p.set_object(0, block).unwrap_or_else(|e| panic!("{e}"));
    match p.step(1e-3) {
        Err(SimError::NonFinite {
            quantity: Quantity::VelocityX,
            subject: Subject::Object { index: 0, name },
            value,
            ..
        }) => {
            assert_eq!(name, "block");
            assert_eq!(value, 2e10);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn a_runaway_value_stops_the_run_when_it_passes_1e10() {
    // Absurd gravity: the block falls 1e10 m/s faster every millisecond. The
    // arms hang straight down, where gravity has no moment on them.
    let mut robot = Robot::dual_planar();
    robot.gravity = 1e13;
    let block = ObjectSpec::new("block", 0.1, 0.1, 0.5, Vector2::new(0.3, -0.5), 0.0);
    let mut p = Plant::new(&robot, &[block], &[]).unwrap_or_else(|e| panic!("{e}"));
    match run(&mut p, 100, 1e-3).err() {
        Some(SimError::NonFinite {
            quantity: Quantity::VelocityY,
            subject: Subject::Object { index: 0, .. },
            time,
            value,
        }) => {
            assert!((time - 0.002).abs() < 1e-12, "time {time}");
            assert!((value + 2e10).abs() < 1e-3 * 2e10, "value {value}");
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!((p.time() - 0.001).abs() < 1e-12);
}

#[test]
fn bad_steps_and_torques_are_rejected() {
    let mut p = plant();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(p.step(dt), Err(SimError::InvalidStep { .. })),
            "dt {dt}"
        );
    }
    match p.set_torques(ArmSide::Left, Vector3::new(0.0, 0.0, f64::INFINITY)) {
        Err(SimError::NonFinite {
            quantity: Quantity::Torque,
            subject:
                Subject::Arm {
                    side: ArmSide::Left,
                    link: LinkIndex::LAST,
                },
            ..
        }) => {}
        other => panic!("unexpected {other:?}"),
    }
    assert_eq!(p.applied_torques(ArmSide::Left), Vector3::zeros());
}

#[test]
fn torques_saturate_at_the_actuator_limits() {
    let mut p = plant();
    let flags = p.set_torques(ArmSide::Right, Vector3::new(100.0, -10.0, -25.0));
    assert_eq!(flags.ok(), Some([true, false, true]));
    assert_eq!(
        p.applied_torques(ArmSide::Right),
        Vector3::new(80.0, -10.0, -20.0)
    );
    assert_eq!(p.saturated(ArmSide::Right), [true, false, true]);
    assert_eq!(p.saturated(ArmSide::Left), [false; 3]);
}

#[test]
fn bad_configurations_are_rejected() {
    let robot = Robot::dual_planar();
    let block = |mass| ObjectSpec::new("b", 0.1, 0.1, mass, Vector2::zeros(), 0.0);
    let many = vec![block(1.0); MAX_OBJECTS + 1];
    assert_eq!(
        Plant::new(&robot, &many, &[]).err(),
        Some(PlantError::TooManyObjects {
            count: MAX_OBJECTS + 1,
            max: MAX_OBJECTS
        })
    );
    assert!(matches!(
        Plant::new(&robot, &[block(-1.0)], &[]),
        Err(PlantError::InvalidObject { field: "mass", .. })
    ));
    let flat = FixtureBox::new(Vector2::new(0.0, 0.0), Vector2::new(1.0, 0.0));
    assert!(matches!(
        Plant::new(&robot, &[], &[flat]),
        Err(PlantError::InvalidFixture { index: 0, .. })
    ));
    let mut p = plant();
    assert_eq!(
        p.set_grip_friction(ArmSide::Left, 3, 0.5),
        Err(PlantError::NoSuchObject { index: 3, count: 1 })
    );
    assert!(p.set_grip_friction(ArmSide::Left, 0, -0.1).is_err());
    assert!(p.set_grip_friction(ArmSide::Left, 0, 0.8).is_ok());
    assert_eq!(p.grip_friction(ArmSide::Left, 0), Some(0.8));
    assert_eq!(
        p.grip_friction(ArmSide::Right, 0),
        Some(robot.contact.grip_friction)
    );
    assert!(p.set_object(1, BodyState::default()).is_err());
    p.set_arm(ArmSide::Left, ArmState::default());
    assert_eq!(p.object_index("block"), Some(0));
    assert_eq!(p.object_name(0), Some("block"));
}
