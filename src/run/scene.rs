//! The simulated plant a run drives: the script's robot, objects and
//! fixtures, with what the plant really is (`sim { actual ... }`, `--set`)
//! put in place of what the script, the planner and the controllers believe.

use nalgebra::Vector2;

use crate::plant::{ObjectSpec, Plant, PlantError};
use crate::program::Program;
use crate::program::geometry::FixtureBox;
use crate::robot::{ArmSide, LinkId, LinkIndex, Robot};

pub use crate::program::actual::{Actual, RealPlant, Setting};

/// The robot as it really is: each link's mass as [`RealPlant::link_mass`]
/// says, its inertia about its centre scaled with it, and each joint's
/// viscous friction as [`RealPlant::joint_damping`] says.
pub fn actual_robot(robot: &Robot, real: &RealPlant) -> Robot {
    let mut out = *robot;
    for side in ArmSide::BOTH {
        for (l, index) in out.arm_mut(side).links.iter_mut().zip(LinkIndex::ALL) {
            let link = LinkId::new(side, index);
            let mass = real.link_mass(link, l.mass);
            if mass != l.mass {
                l.inertia *= mass / l.mass;
                l.mass = mass;
            }
            l.friction = real.joint_damping(link, l.friction);
        }
    }
    out
}

/// The friction of `object` in the real plant, if it differs from the plan's.
pub fn actual_friction(real: &RealPlant, object: usize) -> Option<f64> {
    real.value(Setting::ObjectFriction { object })
}

/// The fixture boxes of a program as the plant really has them, holes as
/// their three boxes.
pub fn fixture_boxes(program: &Program, real: &RealPlant) -> Vec<FixtureBox> {
    named_fixture_boxes(program, real)
        .into_iter()
        .map(|(_, b)| b)
        .collect()
}

/// [`fixture_boxes`], each with the name of its fixture (a hole's three
/// boxes all carry the hole's).
pub fn named_fixture_boxes(program: &Program, real: &RealPlant) -> Vec<(String, FixtureBox)> {
    let mut named = Vec::new();
    for (fixture, f) in program.fixtures.iter().enumerate() {
        let real_width = real.value(Setting::HoleWidth { fixture });
        for b in FixtureBox::of_shape(&f.shape, real_width) {
            named.push((f.name.clone(), b));
        }
    }
    named
}

/// Each object's width and height as the plant really has them, m.
pub fn object_sizes(program: &Program, real: &RealPlant) -> Vec<Vector2<f64>> {
    program
        .objects
        .iter()
        .enumerate()
        .map(|(object, o)| {
            let width = real.value(Setting::ObjectWidth { object });
            Vector2::new(width.unwrap_or(o.width), o.height)
        })
        .collect()
}

/// The plant of `program` on `robot` as it really is.
pub fn build(program: &Program, robot: &Robot, real: &RealPlant) -> Result<Plant, PlantError> {
    let sizes = object_sizes(program, real);
    let objects: Vec<ObjectSpec> = program
        .objects
        .iter()
        .zip(&sizes)
        .enumerate()
        .map(|(object, (o, size))| {
            let mass = real.value(Setting::ObjectMass { object });
            ObjectSpec::new(
                &o.name,
                size.x,
                size.y,
                mass.unwrap_or(o.mass),
                Vector2::new(o.pose.position.x, o.pose.position.y),
                o.pose.angle,
            )
        })
        .collect();
    let mut plant = Plant::new(
        &actual_robot(robot, real),
        &objects,
        &fixture_boxes(program, real),
    )?;
    for side in ArmSide::BOTH {
        let coulomb = LinkIndex::ALL.map(|index| real.joint_friction(LinkId::new(side, index)));
        plant.set_joint_friction(side, coulomb)?;
    }
    Ok(plant)
}
