//! duet interprets dual-arm assembly task scripts (`.task` files) and runs them
//! on a simulated pair of planar three-link arms.
//!
//! The modules follow the control hierarchy of the method duet implements:
//!
//! - [`lang`] — Level I: the `.task` language: parse, check, decode commands,
//!   report errors to the user.
//! - [`robot`] — robot description files (TOML) and the built-in dual arm.
//! - [`model`] — kinematics and dynamics of one arm, shared by the planner and
//!   the simulated plant.
//! - [`plant`] — the simulated dual arm: arms, objects, fixtures, contacts,
//!   integrator, force sensors.

pub mod control;
pub mod coord;
pub mod lang;
pub mod model;
pub mod plan;
pub mod plant;
pub mod program;
pub mod report;
pub mod robot;
pub mod run;
pub mod span;
