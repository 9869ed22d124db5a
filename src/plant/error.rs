//! Errors of building and running the plant. They carry numbers, not source
//! spans: the script level attaches the location.

use miette::Diagnostic;
use thiserror::Error;

use crate::robot::{ArmSide, LinkIndex};

/// Values beyond this magnitude count as a blown-up simulation.
pub const STATE_LIMIT: f64 = 1e10;

/// A quantity of the simulated state or its inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Absolute link angle θ_j.
    Angle,
    /// Link angular velocity θ̇_j.
    AngularVelocity,
    /// Joint torque T_j commanded by the controller.
    Torque,
    /// Object centre, x or y.
    PositionX,
    PositionY,
    /// Object angle.
    ObjectAngle,
    VelocityX,
    VelocityY,
    ObjectAngularVelocity,
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Quantity::Angle => "angle",
            Quantity::AngularVelocity => "angular velocity",
            Quantity::Torque => "torque",
            Quantity::PositionX => "x position",
            Quantity::PositionY => "y position",
            Quantity::ObjectAngle => "angle",
            Quantity::VelocityX => "x velocity",
            Quantity::VelocityY => "y velocity",
            Quantity::ObjectAngularVelocity => "angular velocity",
        })
    }
}

/// Whose quantity it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Subject {
    /// A link (or its joint) of an arm.
    Arm { side: ArmSide, link: LinkIndex },
    /// An object, by its index in the plant and its name.
    Object { index: usize, name: String },
}

impl std::fmt::Display for Subject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Subject::Arm { side, link } => write!(f, "link {link} of the {side} arm"),
            Subject::Object { index, name } => write!(f, "object `{name}` (#{index})"),
        }
    }
}

/// Why a simulation step failed.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum SimError {
    #[error("the simulation stopped at t = {time:.6} s: the {quantity} of {subject} is {value}")]
    #[diagnostic(
        code(duet::sim::nonfinite),
        help(
            "a value became NaN, infinite or larger than 1e10; a smaller `sim {{ step }}`, softer contacts or smaller gains usually help"
        )
    )]
    NonFinite {
        quantity: Quantity,
        subject: Subject,
        time: f64,
        value: f64,
    },
    #[error("the simulation step must be a positive number of seconds, found {dt}")]
    #[diagnostic(code(duet::sim::step))]
    InvalidStep { dt: f64 },
}

/// Why a plant could not be built or configured.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum PlantError {
    #[error("{count} objects given, the plant holds at most {max}")]
    #[diagnostic(code(duet::plant::too_many_objects))]
    TooManyObjects { count: usize, max: usize },
    #[error("{count} fixture boxes given, the plant holds at most {max} (a hole takes 3)")]
    #[diagnostic(code(duet::plant::too_many_fixtures))]
    TooManyFixtures { count: usize, max: usize },
    #[error("object `{name}`: {field} must be {rule}, found {value}")]
    #[diagnostic(code(duet::plant::object))]
    InvalidObject {
        name: String,
        field: &'static str,
        rule: &'static str,
        value: f64,
    },
    #[error("fixture box #{index} from ({}, {}) to ({}, {}) is empty or not finite", min[0], min[1], max[0], max[1])]
    #[diagnostic(code(duet::plant::fixture))]
    InvalidFixture {
        index: usize,
        min: [f64; 2],
        max: [f64; 2],
    },
    #[error("there is no object #{index}; the plant has {count}")]
    #[diagnostic(code(duet::plant::no_object))]
    NoSuchObject { index: usize, count: usize },
    #[error("friction coefficient must be a finite number ≥ 0, found {value}")]
    #[diagnostic(code(duet::plant::friction))]
    InvalidFriction { value: f64 },
}
