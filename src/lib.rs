//! duet interprets dual-arm assembly task scripts (`.task` files) and runs them
//! on a simulated pair of planar three-link arms.
//!
//! The rooms follow the control hierarchy of the method duet implements
//! (docs/architecture.md draws them, with the one direction imports go; the
//! test `tests/layering.rs` holds every room to it). Top to bottom:
//!
//! - `lsp` (with the `lsp` feature) — the language server: what duet knows
//!   of a script, told to an editor as it is written.
//! - [`report`] — above every level: locates, words and renders the findings
//!   of all levels ([`report::Finding`]), and failures of duet itself.
//! - [`lang`] — Level I: the `.task` language: parse, resolve, check, and
//!   lower every step to operations; hands down a [`program::Program`].
//! - `run`, `coord` (Level III), `control` (Level IV) — come with `duet run`.
//! - [`plan`] — Level II: phases, end-effector paths, joint references,
//!   torques and interaction bounds of a program, and what cannot be done.
//! - [`plant`] — the simulated dual arm: arms, objects, fixtures, contacts,
//!   integrator, force sensors.
//! - [`program`] — the checked program Level I hands to the levels below:
//!   operations in SI units, typed settings, shared scene geometry and limits.
//! - [`model`] — kinematics and dynamics of one arm, shared by the planner and
//!   the simulated plant; the robot-file loader.
//! - [`robot`] — robot description files (TOML) and the built-in dual arm.
//! - [`span`] — byte spans and line numbers of a source file.

pub mod control;
pub mod coord;
pub mod lang;
#[cfg(feature = "lsp")]
pub mod lsp;
pub mod model;
pub mod plan;
pub mod plant;
pub mod program;
pub mod report;
pub mod robot;
pub mod run;
pub mod span;
