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
//!   of all levels ([`report::Finding`]) and failures of duet itself; the
//!   run's summary and table, the comparison of runs, and the pages
//!   (report.html, plan.html) drawn from what the plan and the run recorded.
//! - [`lang`] — Level I: the `.task` language: parse, resolve, check, and
//!   lower every step to operations; hands down a [`program::Program`].
//! - [`run`] — one run of a plan on the simulated plant, tick by tick in
//!   named stages ([`run::run`]): the watchdog that turns what happens into
//!   events, the per-phase meter, the trace, and the plant as it really is.
//! - [`coord`] — Level III: what each local controller is handed at a tick
//!   (its state, its reference shifted by the grip force loop, the planned
//!   coupling, the routed tip force, the phase's bound), the force sensors,
//!   and the map from link inputs to joint torques.
//! - [`control`] — Level IV: the six local sliding-mode controllers and the
//!   two baselines (joint PD, computed torque).
//! - [`plan`] — Level II: phases, end-effector paths, joint references,
//!   torques and interaction bounds of a program, the collision check, and
//!   what cannot be done.
//! - [`plant`] — the simulated dual arm: arms, objects, fixtures, contacts,
//!   integrator, force sensors.
//! - [`program`] — the checked program Level I hands to the levels below:
//!   operations in SI units, the typed settings and choices every level
//!   reads (controller, law, compensation, integrator), shared scene
//!   geometry and limits.
//! - [`model`] — kinematics and dynamics of one arm, shared by the planner and
//!   the simulated plant; the robot-file loader.
//! - [`robot`] — robot description files (TOML), the built-in dual arm, and
//!   the typed handles of its parts: [`robot::ArmSide`], [`robot::LinkIndex`],
//!   [`robot::LinkId`] and the per-link table [`robot::Links`].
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
