//! The settings of a checked program, typed: one struct per settings block,
//! every field filled in (with the value the script gave, or the default of
//! the language's table). Nothing below Level I looks a setting up by name.
//!
//! To add a setting: add its field here, and one row to the table in
//! `lang::settings` (key, dimension, range, default, and the field it fills).
//! A unit test there fails if a field is left without a row.
//!
//! The choices are the one type of each kind every level uses: the run
//! hands them to the coordinator, the controllers and the plant as they
//! are, and the command line parses `--controller` into [`ControllerChoice`]
//! (clap's `ValueEnum` is derived with the `cli` feature). Each has a
//! `name()`, the word scripts, tables and JSON use.

/// Every settings block of a script.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// `controller vss { ... }`: the decentralized sliding-mode controller.
    pub vss: VssSettings,
    /// `controller pd { ... }`.
    pub pd: GainSettings,
    /// `controller computed_torque { ... }`.
    pub computed_torque: ComputedTorqueSettings,
    /// `sensor force { ... }`: the fingertip force sensors.
    pub force: ForceSensorSettings,
    /// `sim { ... }`: the simulation.
    pub sim: SimSettings,
}

/// `controller vss { ... }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VssSettings {
    /// Slope λ of the sliding surface σ = ė + λ·e, 1/s.
    pub surface: f64,
    /// κ of the boundary layer φ_i = κ·δ_i·T_s/M_ii; 0 is pure switching.
    pub boundary: f64,
    /// Natural frequency of each link's second-order reference model, Hz
    /// (ω = 2π·f).
    pub model_frequency: f64,
    /// Damping ratio of the reference model.
    pub model_damping: f64,
    /// Margin on the interaction bound Δ_i: Δ_i = (1 + margin)·max|e_i|.
    pub margin: f64,
    pub law: LawChoice,
    pub compensation: CompensationChoice,
}

/// Which controller drives the arms: a script's first `controller` block,
/// or `--controller`. `Vss`: the six local sliding-mode controllers (Level
/// IV); `Pd`: independent joint PD with gravity compensation;
/// `ComputedTorque`: centralized computed torque with the nominal model.
// (No doc comments on the variants: clap would print them in `--help`.)
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum ControllerChoice {
    Vss,
    Pd,
    #[cfg_attr(
        feature = "cli",
        value(name = "computed_torque", alias = "computed-torque")
    )]
    ComputedTorque,
}

impl ControllerChoice {
    pub const ALL: [ControllerChoice; 3] = [
        ControllerChoice::Vss,
        ControllerChoice::Pd,
        ControllerChoice::ComputedTorque,
    ];

    /// `vss`, `pd` or `computed_torque`: the name of its block and of its
    /// runs.
    pub fn name(self) -> &'static str {
        match self {
            ControllerChoice::Vss => "vss",
            ControllerChoice::Pd => "pd",
            ControllerChoice::ComputedTorque => "computed_torque",
        }
    }

    /// The controller of that name.
    pub fn from_name(name: &str) -> Option<ControllerChoice> {
        ControllerChoice::ALL.into_iter().find(|c| c.name() == name)
    }
}

impl std::fmt::Display for ControllerChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// `controller vss { law ... }`: which law a link controller applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawChoice {
    /// u = M(ẍ̂ + λė) + ŵ + δ·sat(σ/φ).
    Equivalent,
    /// Eq. (9) with the gains of eq. (11)–(13) and δ of eq. (15), sgn()
    /// switching, the bracketed sums of (11)–(12) taken in absolute value
    /// (as printed their sign defeats the reaching condition).
    Literal,
}

impl LawChoice {
    pub fn name(self) -> &'static str {
        match self {
            LawChoice::Equivalent => "equivalent",
            LawChoice::Literal => "literal",
        }
    }
}

/// `controller vss { compensation ... }`: which tip force the local
/// controllers cancel, if any, with gravity and the planned coupling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompensationChoice {
    /// The sensor's reading (the method's interaction compensation).
    Measured,
    /// The plan's force.
    Planned,
    /// None: ŵ_i = 0.
    Off,
}

impl CompensationChoice {
    pub fn name(self) -> &'static str {
        match self {
            CompensationChoice::Measured => "measured",
            CompensationChoice::Planned => "planned",
            CompensationChoice::Off => "off",
        }
    }
}

/// `controller pd { ... }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainSettings {
    /// Hz.
    pub bandwidth: f64,
    /// Damping ratio.
    pub damping: f64,
}

/// `controller computed_torque { ... }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorqueSettings {
    /// Closed-loop bandwidth, Hz.
    pub bandwidth: f64,
    /// Damping ratio.
    pub damping: f64,
    /// Which tip force the law feeds forward through Jᵀ.
    pub force: ForceChoice,
}

/// `controller computed_torque { force ... }`: which tip force computed
/// torque feeds forward (Jᵀ·F, with the nominal model's inverse dynamics).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceChoice {
    /// The force sensors' readings, filtered as the sliding-mode law's are
    /// (`sensor force { filter }`): the information vss has.
    Measured,
    /// The plan's tip force.
    Planned,
}

impl ForceChoice {
    pub fn name(self) -> &'static str {
        match self {
            ForceChoice::Measured => "measured",
            ForceChoice::Planned => "planned",
        }
    }
}

/// `sensor force { ... }`: the fingertip force sensors as the script, the
/// planner and the controllers believe them. The real sensors may differ
/// (`sim { actual sensor.force.noise ... }`, `program::actual`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSensorSettings {
    /// Standard deviation of the measurement noise, N.
    pub noise: f64,
    /// Sampling rate, Hz.
    pub rate: f64,
    /// Cut-off of the first-order low-pass the coordinator puts on the
    /// readings before they are fed forward, Hz; 0 (`filter off`): none.
    /// Updated at every control tick with the gain
    /// `program::actual::low_pass_gain(filter, control period)`.
    pub filter: f64,
}

/// A value of a settings block: a number in SI units, or a choice's word.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SettingValue {
    Number(f64),
    Choice(&'static str),
}

/// A value of a settings block given on the command line (`--set
/// vss.surface=40/s`): the planner, the coordinator and the controllers use
/// it in place of the script's. Unlike a setting of the real plant it
/// changes what they believe.
#[derive(Debug, Clone, PartialEq)]
pub struct Changed {
    /// As `--set` names it: the block (`vss`, `pd`, `computed_torque`,
    /// `sensor.force`, `sim`) and the key: `vss.surface`.
    pub name: String,
    /// The value given, in SI units, or the word of a choice.
    pub value: SettingValue,
    /// What the script gave the setting, or its default.
    pub believed: SettingValue,
    /// The `--set` of this index (0-based, in the order given).
    pub index: usize,
}

/// `sim { ... }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSettings {
    /// Integration step, s.
    pub step: f64,
    /// Control rate, Hz.
    pub control: f64,
    pub integrator: IntegratorChoice,
}

/// Longest a plan may last, s: ten minutes (the planner's limit,
/// `plan::MAX_DURATION`).
pub const LONGEST_PLAN: f64 = 600.0;

/// Most plant integration steps a run may take: ten minutes (the longest
/// plan) at a step of 10 µs. About 4.5·10¹¹ instructions, minutes of work;
/// a smaller step over a long plan is rejected by the check.
pub const MAX_PLANT_STEPS: f64 = 6e7;

impl SimSettings {
    /// The largest step at which the plant integrates a body of `mass` (kg)
    /// in a contact of `stiffness` (N/m) stably: a spring on an effective
    /// mass m_eff needs h < c·√(m_eff / k), c = 2.785 for RK4 (where its
    /// stability region meets the imaginary axis) and 2 for semi-implicit
    /// Euler; m_eff = m / 4 is a rectangle's smallest effective mass, at a
    /// corner, 1 / (1/m + r²/I) (docs/dynamics.md, "The step").
    pub fn stable_step(&self, mass: f64, stiffness: f64) -> f64 {
        let c = match self.integrator {
            IntegratorChoice::Rk4 => 2.785,
            IntegratorChoice::Euler => 2.0,
        };
        c * (mass / 4.0 / stiffness).sqrt()
    }
}

/// `sim { integrator: ... }`: how the plant advances its state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegratorChoice {
    /// `rk4`: classical fourth-order Runge–Kutta: four evaluations per
    /// step, global error O(dt⁴).
    #[default]
    Rk4,
    /// `euler`: semi-implicit (symplectic) Euler: velocities first, then
    /// positions with the new velocities: one evaluation per step, global
    /// error O(dt), energy bounded for conservative motion.
    Euler,
}

impl Settings {
    /// Every number NaN and every choice the first: the blank the language
    /// fills in from its table (a field the table misses stays NaN, which
    /// its tests catch).
    pub fn blank() -> Settings {
        let gains = GainSettings {
            bandwidth: f64::NAN,
            damping: f64::NAN,
        };
        let computed_torque = ComputedTorqueSettings {
            bandwidth: f64::NAN,
            damping: f64::NAN,
            force: ForceChoice::Measured,
        };
        Settings {
            vss: VssSettings {
                surface: f64::NAN,
                boundary: f64::NAN,
                model_frequency: f64::NAN,
                model_damping: f64::NAN,
                margin: f64::NAN,
                law: LawChoice::Equivalent,
                compensation: CompensationChoice::Measured,
            },
            pd: gains,
            computed_torque,
            force: ForceSensorSettings {
                noise: f64::NAN,
                rate: f64::NAN,
                filter: f64::NAN,
            },
            sim: SimSettings {
                step: f64::NAN,
                control: f64::NAN,
                integrator: IntegratorChoice::Rk4,
            },
        }
    }

    /// Every number, for checks that all were filled in.
    pub fn numbers(&self) -> [f64; 14] {
        [
            self.vss.surface,
            self.vss.boundary,
            self.vss.model_frequency,
            self.vss.model_damping,
            self.vss.margin,
            self.pd.bandwidth,
            self.pd.damping,
            self.computed_torque.bandwidth,
            self.computed_torque.damping,
            self.force.noise,
            self.force.rate,
            self.force.filter,
            self.sim.step,
            self.sim.control,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_controller_is_found_by_its_name() {
        for c in ControllerChoice::ALL {
            assert_eq!(ControllerChoice::from_name(c.name()), Some(c));
        }
        assert_eq!(ControllerChoice::from_name("computed-torque"), None);
    }

    /// `--controller` takes the names scripts and summaries use.
    #[cfg(feature = "cli")]
    #[test]
    fn the_command_line_names_controllers_as_scripts_do() {
        use clap::ValueEnum;
        assert_eq!(ControllerChoice::value_variants(), ControllerChoice::ALL);
        for c in ControllerChoice::ALL {
            let value = c.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(value.as_deref(), Some(c.name()));
            assert_eq!(ControllerChoice::from_str(c.name(), false), Ok(c));
        }
        let dashed = ControllerChoice::from_str("computed-torque", false);
        assert_eq!(dashed, Ok(ControllerChoice::ComputedTorque));
    }
}
