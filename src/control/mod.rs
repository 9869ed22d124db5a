//! Level IV: the local controllers. Six alike, one per link of each arm,
//! each a model-reference sliding-mode controller ([`vss`]) with its own
//! reference model integrated exactly at the control period
//! ([`reference`](mod@reference)); and, for comparison in the same framework, the two
//! arm-level baselines ([`baseline`]). A local controller is handed its
//! link's data and nothing else (see [`LinkInput`]); mapping the six link
//! inputs to joint torques is Level III's (`crate::coord`).
//!
//! The law, the reaching condition and the gains: docs/control.md.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod baseline;
pub mod reference;
pub mod vss;

pub use baseline::{ArmInput, Bandwidth, ComputedTorque, JointPd};
pub use reference::{Discrete, ModelState};
pub use vss::{Angle, Gains, Law, LinkConstants, LinkController, LinkInput, LinkOutput};
