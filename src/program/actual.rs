//! How the simulated plant really is, where it differs from what the script
//! believes: `sim { actual crate.mass 1.5 kg }` in a script, `--set
//! crate.mass=1.5kg` on the command line. The planner and the controllers
//! never see these; only the plant a run drives does.

use crate::robot::ArmSide;

/// One way the real plant differs from the believed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actual {
    /// An object's mass, kg.
    ObjectMass { object: usize, value: f64 },
    /// The tip–object friction coefficient of an object.
    ObjectFriction { object: usize, value: f64 },
    /// A link's mass, kg (`link` 1–3); its inertia scales with it.
    LinkMass {
        side: ArmSide,
        link: usize,
        value: f64,
    },
    /// Every link's mass and inertia times a factor.
    LinkMassScale { value: f64 },
}

/// The properties `actual` can set, by what owns them.
pub const OBJECT_PROPERTIES: &[&str] = &["mass", "friction"];
pub const ARM_PROPERTIES: &[&str] = &["m1", "m2", "m3"];
pub const LINKS_PROPERTIES: &[&str] = &["mass_scale"];
