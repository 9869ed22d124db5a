//! From a checked program's settings to a run's [`Setup`]: which
//! controller, its gains, the grip loop, the sensors, the plant's step, and
//! the interaction bound each controller is handed.

use super::{Setup, Tolerances};
use crate::control::{Bandwidth, Gains, Law};
use crate::coord::{Config, EncoderSpec, GripGains};
use crate::plan::Plan;
use crate::program::Program;
use crate::program::actual::{Given, RealPlant};
use crate::program::settings::{CompensationChoice, ControllerChoice, LawChoice};

/// What the command line adds to a script's settings.
#[derive(Debug, Clone, Default)]
pub struct Choices {
    /// `--controller`; the script's choice (or vss) when absent.
    pub controller: Option<ControllerChoice>,
    pub seed: u64,
    /// `--set`, in order, applied after the script's `sim { actual ... }`.
    pub actual: Vec<Given>,
    /// Keep the trace.
    pub record: bool,
}

/// The run of `plan` as `program`'s settings and `choices` ask.
pub fn setup(program: &Program, plan: &Plan, choices: &Choices) -> Setup {
    let s = &program.settings;
    let controller = choices
        .controller
        .or(program.controller)
        .unwrap_or(ControllerChoice::Vss);
    let tau = std::f64::consts::TAU;
    let gains = Gains {
        surface: s.vss.surface,
        boundary: s.vss.boundary,
        law: match s.vss.law {
            LawChoice::Equivalent => Law::Equivalent,
            LawChoice::Literal => Law::Literal,
        },
        compensate: s.vss.compensation != CompensationChoice::Off,
    };
    // κ_i of each link as the plan sized it over the declared set; the
    // literal law switches without a layer.
    let vss = plan.layers.map(|kappa| match gains.law {
        Law::Equivalent => Gains {
            boundary: kappa,
            ..gains
        },
        Law::Literal => gains,
    });
    // The script's `sim { actual ... }`, then `--set` (later ones win).
    let actual = RealPlant::resolve(program.actual.iter().chain(&choices.actual));
    // What the compensation leaves out, when the law compensates; all of
    // the interaction otherwise.
    let bounds = match (s.vss.law, s.vss.compensation) {
        (LawChoice::Equivalent, CompensationChoice::Measured | CompensationChoice::Planned) => {
            plan.unmeasured.clone()
        }
        (LawChoice::Equivalent, CompensationChoice::Off) | (LawChoice::Literal, _) => {
            plan.delta.clone()
        }
    };
    Setup {
        coord: Config {
            controller,
            vss,
            compensation: s.vss.compensation,
            pd: Bandwidth {
                omega: tau * s.pd.bandwidth,
                zeta: s.pd.damping,
            },
            computed_torque: Bandwidth {
                omega: tau * s.computed_torque.bandwidth,
                zeta: s.computed_torque.damping,
            },
            grip: Some(GripGains::default()),
            // The real force sensors, which may differ from the block's.
            sensor_period: 1.0 / actual.force_rate(s.force.rate),
            sensor_noise: actual.force_noise(s.force.noise),
            force_filter: s.force.filter,
            force_dropout: actual.force_dropout(),
            computed_torque_force: s.computed_torque.force,
            encoders: actual.velocity_estimated().then(|| EncoderSpec {
                noise: actual.joint_noise(),
                resolution: actual.joint_resolution(),
            }),
            seed: choices.seed,
            bounds,
        },
        step: s.sim.step,
        integrator: s.sim.integrator,
        actual,
        tolerances: Tolerances::default(),
        record: choices.record,
    }
}
