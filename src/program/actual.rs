//! How the simulated plant really is, where it differs from what the script
//! believes: `sim { actual crate.mass 1.5 kg }` in a script, `--set
//! crate.mass=1.5kg` on the command line (also a part made off size,
//! `actual peg.width 5.1 cm`). The planner and the controllers
//! never see these; only the plant a run drives does.

use crate::robot::ArmSide;

/// One way the real plant differs from the believed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actual {
    /// An object's mass, kg.
    ObjectMass { object: usize, value: f64 },
    /// The tip–object friction coefficient of an object.
    ObjectFriction { object: usize, value: f64 },
    /// An object's width (along its own x axis), m: a part made off size.
    ObjectWidth { object: usize, value: f64 },
    /// A hole's opening, m: a socket made off size.
    HoleWidth { fixture: usize, value: f64 },
    /// A link's mass, kg (`link` 1–3); its inertia scales with it.
    LinkMass {
        side: ArmSide,
        link: usize,
        value: f64,
    },
    /// Every link's mass and inertia times a factor.
    LinkMassScale { value: f64 },
}

impl Actual {
    /// The value it sets, in SI units.
    pub fn value(&self) -> f64 {
        match *self {
            Actual::ObjectMass { value, .. }
            | Actual::ObjectFriction { value, .. }
            | Actual::ObjectWidth { value, .. }
            | Actual::HoleWidth { value, .. }
            | Actual::LinkMass { value, .. }
            | Actual::LinkMassScale { value } => value,
        }
    }
}

/// The properties `actual` can set, by what owns them.
pub const OBJECT_PROPERTIES: &[&str] = &["mass", "friction", "width"];
pub const ARM_PROPERTIES: &[&str] = &["m1", "m2", "m3"];
pub const LINKS_PROPERTIES: &[&str] = &["mass_scale"];
pub const HOLE_PROPERTIES: &[&str] = &["width"];
