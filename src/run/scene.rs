//! The simulated plant a run drives: the script's robot, objects and
//! fixtures, with what the plant really is (`sim { actual ... }`, `--set`)
//! put in place of what the script, the planner and the controllers believe.

use nalgebra::Vector2;

use crate::plant::{FixtureBox, ObjectSpec, Plant, PlantError};
use crate::program::Program;
use crate::robot::{ArmSide, Robot};

pub use crate::program::actual::Actual;

/// The robot as it really is.
pub fn actual_robot(robot: &Robot, actual: &[Actual]) -> Robot {
    let mut real = *robot;
    for a in actual {
        match *a {
            Actual::LinkMass { side, link, value } => {
                if let Some(l) = real.arm_mut(side).links.get_mut(link.wrapping_sub(1)) {
                    // The link's inertia about its centre scales with its mass.
                    l.inertia *= value / l.mass;
                    l.mass = value;
                }
            }
            Actual::LinkMassScale { value } => {
                for side in ArmSide::BOTH {
                    for l in real.arm_mut(side).links.iter_mut() {
                        l.mass *= value;
                        l.inertia *= value;
                    }
                }
            }
            _ => {}
        }
    }
    real
}

/// The friction of `object` in the real plant, if it differs from the plan's.
pub fn actual_friction(actual: &[Actual], object: usize) -> Option<f64> {
    actual.iter().rev().find_map(|a| match *a {
        Actual::ObjectFriction { object: o, value } if o == object => Some(value),
        _ => None,
    })
}

/// The fixture boxes of a program as the plant really has them, holes as
/// their three boxes.
pub fn fixture_boxes(program: &Program, actual: &[Actual]) -> Vec<FixtureBox> {
    named_fixture_boxes(program, actual)
        .into_iter()
        .map(|(_, b)| b)
        .collect()
}

/// [`fixture_boxes`], each with the name of its fixture (a hole's three
/// boxes all carry the hole's).
pub fn named_fixture_boxes(program: &Program, actual: &[Actual]) -> Vec<(String, FixtureBox)> {
    let mut named = Vec::new();
    for (i, f) in program.fixtures.iter().enumerate() {
        let real_width = actual.iter().rev().find_map(|a| match *a {
            Actual::HoleWidth { fixture, value } if fixture == i => Some(value),
            _ => None,
        });
        for b in FixtureBox::of_shape(&f.shape, real_width) {
            named.push((f.name.clone(), b));
        }
    }
    named
}

/// The plant of `program` on `robot` as it really is.
pub fn build(program: &Program, robot: &Robot, actual: &[Actual]) -> Result<Plant, PlantError> {
    let objects: Vec<ObjectSpec> = program
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let mass = actual.iter().rev().find_map(|a| match *a {
                Actual::ObjectMass { object, value } if object == i => Some(value),
                _ => None,
            });
            let width = actual.iter().rev().find_map(|a| match *a {
                Actual::ObjectWidth { object, value } if object == i => Some(value),
                _ => None,
            });
            ObjectSpec::new(
                &o.name,
                width.unwrap_or(o.width),
                o.height,
                mass.unwrap_or(o.mass),
                Vector2::new(o.pose.position.x, o.pose.position.y),
                o.pose.angle,
            )
        })
        .collect();
    Plant::new(
        &actual_robot(robot, actual),
        &objects,
        &fixture_boxes(program, actual),
    )
}
