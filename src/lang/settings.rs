//! The settings blocks (`controller NAME { ... }`, `sensor NAME { ... }`,
//! `sim { ... }`): which blocks exist, which settings each takes, their
//! dimension, range and default, and the field of the typed
//! [`program::Settings`](crate::program::Settings) it fills. The table here is
//! the one source of truth; docs/language.md lists the same rows. A script
//! sets them in its blocks, the command line as `--set BLOCK.KEY=VALUE`
//! (`lang::set`), read by the same rows.

use std::collections::BTreeMap;

use super::ast::BlockKind;
use super::diag::Bound;
use super::units::Dim;
use crate::program::settings::{Changed, CompensationChoice, ForceChoice, LawChoice};
use crate::program::settings::{IntegratorChoice, Settings};
use crate::span::Span;

pub use crate::program::settings::SettingValue;

/// The field of [`Settings`] a number fills.
pub type NumberSlot = fn(&mut Settings) -> &mut f64;
/// Fills the field of [`Settings`] of a choice, given the index of the word.
pub type ChoiceSlot = fn(&mut Settings, usize);
/// Reads the field of [`Settings`] of a choice: the index of its word.
pub type ChoiceRead = fn(&Settings) -> usize;

#[derive(Debug, Clone, Copy)]
pub enum SpecKind {
    Quantity {
        dim: Dim,
        bound: Bound,
        default: f64,
        slot: NumberSlot,
        /// A word that stands for a number: `filter off` for 0.
        word: Option<(&'static str, f64)>,
    },
    Choice {
        choices: &'static [&'static str],
        default: &'static str,
        slot: ChoiceSlot,
        read: ChoiceRead,
    },
}

#[derive(Debug, Clone, Copy)]
pub struct SettingSpec {
    pub key: &'static str,
    pub kind: SpecKind,
    /// What the setting means, in the words of docs/language.md's table
    /// (the language server's hover shows it).
    #[cfg_attr(not(feature = "lsp"), allow(dead_code))]
    pub meaning: &'static str,
}

#[derive(Debug, Clone, Copy)]
pub struct BlockSpec {
    pub kind: BlockKind,
    /// `vss`, `pd`, ...; empty for `sim`.
    pub name: &'static str,
    pub settings: &'static [SettingSpec],
}

const fn q(
    key: &'static str,
    dim: Dim,
    bound: Bound,
    default: f64,
    slot: NumberSlot,
    meaning: &'static str,
) -> SettingSpec {
    SettingSpec {
        key,
        kind: SpecKind::Quantity {
            dim,
            bound,
            default,
            slot,
            word: None,
        },
        meaning,
    }
}

/// The cut-off of the force filter by default for a fast sensor, Hz:
/// docs/language.md says why (above the task's force bandwidth, and −16.6
/// dB at 200 Hz, where most of a noisy reading's torque lies).
pub const FORCE_FILTER: f64 = 30.0;

/// A slower sensor's default cut-off is its rate over this: the held
/// reading's first image, at the rate, is then attenuated 20 dB, a fifth of
/// the Nyquist rate (docs/control.md, "The force filter", measures 5 and 10
/// per rate).
pub const FORCE_FILTER_PER_RATE: f64 = 10.0;

/// The force filter's cut-off when the script gives none, Hz: [`FORCE_FILTER`]
/// or the believed `rate` over [`FORCE_FILTER_PER_RATE`], the lower.
pub fn default_force_filter(rate: f64) -> f64 {
    FORCE_FILTER.min(rate / FORCE_FILTER_PER_RATE)
}

/// Both baselines' default bandwidth, Hz: the natural frequency
/// √(λ/(κ·T_s))/2π of vss's error loop inside its layer at the default
/// surface λ = 20/s, boundary κ = 1.5 and 1 kHz control, to 0.1 Hz, so
/// that at their defaults the three controllers hold an error with the same
/// stiffness per unit inertia (docs/control.md; a test checks the rule).
const MATCHED_BANDWIDTH_HZ: f64 = 18.4;

pub static BLOCKS: &[BlockSpec] = &[
    BlockSpec {
        kind: BlockKind::Controller,
        name: "vss",
        settings: &[
            // Slope λ of the sliding surface σ = ė + λ·e, 1/s.
            q(
                "surface",
                Dim::FREQUENCY,
                Bound::Positive,
                20.0,
                |s| &mut s.vss.surface,
                "slope λ of the sliding surface σ = ė + λe",
            ),
            // κ of each link's boundary layer φ_i = κ·δ_i·T_s/M_ii, so that
            // the gain inside the layer is M_ii/(κ·T_s); 0 is pure switching.
            q(
                "boundary",
                Dim::PLAIN,
                Bound::NonNegative,
                1.5,
                |s| &mut s.vss.boundary,
                "κ of each link's boundary layer φ_i = κ·δ_i·T_s/M_ii (docs/control.md); 0 is pure switching",
            ),
            // Natural frequency (ω = 2π·f) and damping ratio of each link's
            // second-order reference model, eq. (4).
            q(
                "model_frequency",
                Dim::FREQUENCY,
                Bound::Positive,
                5.0,
                |s| &mut s.vss.model_frequency,
                "natural frequency f (ω = 2πf) of each link's reference model, eq. (4)",
            ),
            q(
                "model_damping",
                Dim::PLAIN,
                Bound::Positive,
                1.0,
                |s| &mut s.vss.model_damping,
                "damping ratio ζ of the reference model",
            ),
            // Margin on the interaction bound Δ_i of eq. (14) for the model
            // error the controller must tolerate: Δ_i = (1 + margin)·max|e_i|.
            q(
                "margin",
                Dim::PLAIN,
                Bound::NonNegative,
                0.5,
                |s| &mut s.vss.margin,
                "margin on the interaction bound: Δ_i = (1 + margin)·max‖e_i‖, and the model error Δ_iu covers (docs/planning.md)",
            ),
            // The equivalent-control law, or eq. (9) with the gains of
            // eq. (11)-(13) as printed (to see what they do).
            SettingSpec {
                key: "law",
                kind: SpecKind::Choice {
                    choices: &["equivalent", "literal"],
                    default: "equivalent",
                    slot: |s, i| {
                        s.vss.law = match i {
                            0 => LawChoice::Equivalent,
                            _ => LawChoice::Literal,
                        }
                    },
                    read: |s| match s.vss.law {
                        LawChoice::Equivalent => 0,
                        LawChoice::Literal => 1,
                    },
                },
                meaning: "the equivalent-control law, or eq. (9) with the gains of eq. (11)–(13) as printed",
            },
            // Which tip force the links compensate (eq. (16)): the sensor's,
            // the plan's, or none.
            SettingSpec {
                key: "compensation",
                kind: SpecKind::Choice {
                    choices: &["measured", "planned", "off"],
                    default: "measured",
                    slot: |s, i| {
                        s.vss.compensation = match i {
                            0 => CompensationChoice::Measured,
                            1 => CompensationChoice::Planned,
                            _ => CompensationChoice::Off,
                        }
                    },
                    read: |s| match s.vss.compensation {
                        CompensationChoice::Measured => 0,
                        CompensationChoice::Planned => 1,
                        CompensationChoice::Off => 2,
                    },
                },
                meaning: "which tip force each link cancels (eq. (16)): the sensor's, the plan's, or none",
            },
        ],
    },
    BlockSpec {
        kind: BlockKind::Controller,
        name: "pd",
        settings: &[
            // The matched bandwidth (docs/control.md, "The baselines at
            // matched tuning"): vss's stiffness inside its layer.
            q(
                "bandwidth",
                Dim::FREQUENCY,
                Bound::Positive,
                MATCHED_BANDWIDTH_HZ,
                |s| &mut s.pd.bandwidth,
                "closed-loop bandwidth of the PD baseline",
            ),
            q(
                "damping",
                Dim::PLAIN,
                Bound::Positive,
                1.0,
                |s| &mut s.pd.damping,
                "its damping ratio",
            ),
        ],
    },
    BlockSpec {
        kind: BlockKind::Controller,
        name: "computed_torque",
        settings: &[
            q(
                "bandwidth",
                Dim::FREQUENCY,
                Bound::Positive,
                MATCHED_BANDWIDTH_HZ,
                |s| &mut s.computed_torque.bandwidth,
                "closed-loop bandwidth of the computed-torque baseline",
            ),
            q(
                "damping",
                Dim::PLAIN,
                Bound::Positive,
                1.0,
                |s| &mut s.computed_torque.damping,
                "its damping ratio",
            ),
            // Which tip force it feeds forward: the sensor's (as vss) or the
            // plan's.
            SettingSpec {
                key: "force",
                kind: SpecKind::Choice {
                    choices: &["measured", "planned"],
                    default: "measured",
                    slot: |s, i| {
                        s.computed_torque.force = match i {
                            0 => ForceChoice::Measured,
                            _ => ForceChoice::Planned,
                        }
                    },
                    read: |s| match s.computed_torque.force {
                        ForceChoice::Measured => 0,
                        ForceChoice::Planned => 1,
                    },
                },
                meaning: "which tip force it feeds forward through Jᵀ: the sensors' readings, filtered as for vss (the information vss has), or the plan's",
            },
        ],
    },
    BlockSpec {
        kind: BlockKind::Sensor,
        name: "force",
        settings: &[
            q(
                "noise",
                Dim::FORCE,
                Bound::NonNegative,
                0.0,
                |s| &mut s.force.noise,
                "standard deviation of the tip force readings, as the planner and the controllers believe it",
            ),
            q(
                "rate",
                Dim::FREQUENCY,
                Bound::Positive,
                1000.0,
                |s| &mut s.force.rate,
                "how often the force sensor is read, as they believe it",
            ),
            // Cut-off of the first-order low-pass on the readings'
            // departure from the planned force; `off` or 0 for none. Its
            // default follows the rate ([`default_force_filter`]).
            SettingSpec {
                key: "filter",
                kind: SpecKind::Quantity {
                    dim: Dim::FREQUENCY,
                    bound: Bound::NonNegative,
                    default: FORCE_FILTER,
                    slot: |s| &mut s.force.filter,
                    word: Some(("off", 0.0)),
                },
                meaning: "cut-off of the first-order low-pass on the readings' departure from the planned force before it is fed forward; `off` or 0: none",
            },
        ],
    },
    BlockSpec {
        kind: BlockKind::Sim,
        name: "",
        settings: &[
            q(
                "step",
                Dim::TIME,
                Bound::Positive,
                1e-3,
                |s| &mut s.sim.step,
                "integration step (docs/dynamics.md, \"Which step\")",
            ),
            q(
                "control",
                Dim::FREQUENCY,
                Bound::Positive,
                1000.0,
                |s| &mut s.sim.control,
                "control rate; its period must be a whole number of steps (`duet::sim::rate`)",
            ),
            SettingSpec {
                key: "integrator",
                kind: SpecKind::Choice {
                    choices: &["rk4", "euler"],
                    default: "rk4",
                    slot: |s, i| {
                        s.sim.integrator = match i {
                            0 => IntegratorChoice::Rk4,
                            _ => IntegratorChoice::Euler,
                        }
                    },
                    read: |s| match s.sim.integrator {
                        IntegratorChoice::Rk4 => 0,
                        IntegratorChoice::Euler => 1,
                    },
                },
                meaning: "fixed-step RK4 or semi-implicit Euler",
            },
        ],
    },
];

pub fn block(kind: BlockKind, name: &str) -> Option<&'static BlockSpec> {
    BLOCKS.iter().find(|b| b.kind == kind && b.name == name)
}

pub fn block_names(kind: BlockKind) -> &'static [&'static str] {
    match kind {
        BlockKind::Controller => &["vss", "pd", "computed_torque"],
        BlockKind::Sensor => &["force"],
        BlockKind::Sim => &[""],
    }
}

impl BlockSpec {
    /// The block as `--set` names it: `vss`, `computed_torque`,
    /// `sensor.force`, `sim`.
    pub fn set_name(&self) -> String {
        match self.kind {
            BlockKind::Controller => self.name.to_string(),
            BlockKind::Sensor => format!("sensor.{}", self.name),
            BlockKind::Sim => "sim".to_string(),
        }
    }

    /// The block as a script's header writes it: `controller vss`,
    /// `sensor force`, `sim`.
    pub fn label(&self) -> String {
        match self.kind {
            BlockKind::Controller => format!("controller {}", self.name),
            BlockKind::Sensor => format!("sensor {}", self.name),
            BlockKind::Sim => "sim".to_string(),
        }
    }

    /// The block `--set` names by `words` (`["vss"]`, `["sensor",
    /// "force"]`, `["sim"]`).
    pub fn of_set_name(words: &[&str]) -> Option<&'static BlockSpec> {
        BLOCKS.iter().find(|b| match (b.kind, words) {
            (BlockKind::Controller, [name]) => *name == b.name,
            (BlockKind::Sensor, ["sensor", name]) => *name == b.name,
            (BlockKind::Sim, ["sim"]) => true,
            _ => false,
        })
    }
}

/// The value of the setting of row `row` in `settings`.
pub fn value_of(settings: &Settings, row: &SettingSpec) -> SettingValue {
    match row.kind {
        SpecKind::Quantity { slot, .. } => {
            let mut copy = *settings;
            SettingValue::Number(*slot(&mut copy))
        }
        SpecKind::Choice { choices, read, .. } => {
            SettingValue::Choice(choices.get(read(settings)).copied().unwrap_or(""))
        }
    }
}

/// Sets the setting of row `row` in `settings` to `value` (of the row's
/// kind: a number of a quantity, a word of a choice).
pub fn set(settings: &mut Settings, row: &SettingSpec, value: SettingValue) {
    match (row.kind, value) {
        (SpecKind::Quantity { slot, .. }, SettingValue::Number(v)) => *slot(settings) = v,
        (SpecKind::Choice { choices, slot, .. }, SettingValue::Choice(word)) => {
            if let Some(i) = choices.iter().position(|c| *c == word) {
                slot(settings, i);
            }
        }
        _ => {}
    }
}

/// The row `--set` names by `name` (`vss.surface`, `sensor.force.filter`).
pub fn row_of_set_name(name: &str) -> Option<&'static SettingSpec> {
    let (block, key) = name.rsplit_once('.')?;
    let words: Vec<&str> = block.split('.').collect();
    BlockSpec::of_set_name(&words)?
        .settings
        .iter()
        .find(|r| r.key == key)
}

/// `settings` with the command line's changes made, in order (a later
/// value of a setting replacing an earlier one).
pub fn changed(settings: &Settings, changes: &[Changed]) -> Settings {
    let mut out = *settings;
    for c in changes {
        if let Some(row) = row_of_set_name(&c.name) {
            set(&mut out, row, c.value);
        }
    }
    out
}

/// The phrase used for a setting in "X must be ...".
pub(crate) fn context(key: &str) -> &'static str {
    match key {
        "surface" => "the sliding-surface slope",
        "boundary" => "the boundary-layer width",
        "model_frequency" => "the reference model's frequency",
        "model_damping" => "the reference model's damping ratio",
        "margin" => "the interaction margin",
        "bandwidth" => "the bandwidth",
        "damping" => "the damping ratio",
        "noise" => "the sensor noise",
        "rate" => "the sensor rate",
        "filter" => "the force filter's cut-off",
        "step" => "the simulation step",
        "control" => "the control rate",
        _ => "this setting",
    }
}

/// The error of settings whose control period is not a whole number of
/// simulation steps, if they are such.
pub(crate) fn rate_error(settings: &Settings) -> Option<super::diag::Error> {
    let sim = settings.sim;
    let step = sim.step;
    let period = 1.0 / sim.control;
    let ratio = period / step;
    (ratio.is_finite() && ((ratio - ratio.round()).abs() > 1e-6 * ratio.max(1.0) || ratio < 0.5))
        .then_some(super::diag::Error::ControlRate {
            step,
            control_period: period,
        })
}

/// The settings a script gave, with the span of each.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Given {
    given: BTreeMap<(&'static str, &'static str), (SettingValue, Span)>,
}

impl Given {
    pub fn set(&mut self, block: &'static str, key: &'static str, value: SettingValue, span: Span) {
        self.given.insert((block, key), (value, span));
    }

    /// Where `block.key` was given, if it was.
    pub fn span(&self, block: &str, key: &str) -> Option<Span> {
        self.given.get(&(block, key)).map(|(_, s)| *s)
    }

    /// The typed settings: every row of [`BLOCKS`], given or default.
    pub fn typed(&self) -> Settings {
        let mut out = Settings::blank();
        for block in BLOCKS {
            for row in block.settings {
                let given = self.given.get(&(block.name, row.key)).map(|(v, _)| v);
                match row.kind {
                    SpecKind::Quantity { default, slot, .. } => {
                        *slot(&mut out) = match given {
                            Some(SettingValue::Number(v)) => *v,
                            _ => default,
                        };
                    }
                    SpecKind::Choice {
                        choices,
                        default,
                        slot,
                        ..
                    } => {
                        let word = match given {
                            Some(SettingValue::Choice(c)) => *c,
                            _ => default,
                        };
                        slot(
                            &mut out,
                            choices.iter().position(|c| *c == word).unwrap_or(0),
                        );
                    }
                }
            }
        }
        if !self.given.contains_key(&("force", "filter")) {
            out.force.filter = default_force_filter(out.force.rate);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_apply_until_a_value_is_given() {
        let mut s = Given::default();
        assert_eq!(s.typed().sim.step, 1e-3);
        assert_eq!(s.typed().vss.surface, 20.0);
        assert_eq!(s.typed().sim.integrator, IntegratorChoice::Rk4);
        s.set("vss", "surface", SettingValue::Number(4.0), Span::new(1, 2));
        s.set(
            "",
            "integrator",
            SettingValue::Choice("euler"),
            Span::new(3, 4),
        );
        assert_eq!(s.typed().vss.surface, 4.0);
        assert_eq!(s.typed().pd.bandwidth, MATCHED_BANDWIDTH_HZ);
        assert_eq!(s.typed().sim.integrator, IntegratorChoice::Euler);
        assert_eq!(s.span("vss", "surface"), Some(Span::new(1, 2)));
    }

    /// A fast sensor's filter is the fixed default; a slower one's follows
    /// its believed rate; a cut-off the script gives is kept.
    #[test]
    fn the_force_filter_follows_a_slow_sensors_rate_unless_given() {
        let at = |rate: f64, filter: Option<f64>| {
            let mut s = Given::default();
            s.set("force", "rate", SettingValue::Number(rate), Span::new(1, 2));
            if let Some(f) = filter {
                s.set("force", "filter", SettingValue::Number(f), Span::new(3, 4));
            }
            s.typed().force.filter
        };
        assert_eq!(Given::default().typed().force.filter, FORCE_FILTER);
        assert_eq!(at(1000.0, None), FORCE_FILTER);
        assert_eq!(at(100.0, None), 10.0);
        assert_eq!(at(50.0, None), 5.0);
        assert_eq!(at(100.0, Some(30.0)), 30.0);
        assert_eq!(at(100.0, Some(0.0)), 0.0);
    }

    #[test]
    fn the_baselines_default_to_the_stiffness_of_vss_inside_its_layer() {
        let s = Given::default().typed();
        // Inside the layer u_i = M_ii(ẍ̂ + λė) + (M_ii/(κT_s))(ė + λe) on
        // the nominal link: ë + (λ + 1/(κT_s))ė + (λ/(κT_s))e = 0.
        let stiffness = s.vss.surface / (s.vss.boundary / s.sim.control);
        let matched = stiffness.sqrt() / std::f64::consts::TAU;
        assert!((matched - 18.38).abs() < 0.01, "{matched}");
        for (name, b) in [
            ("pd", s.pd.bandwidth),
            ("computed_torque", s.computed_torque.bandwidth),
        ] {
            assert!(
                (b - matched).abs() <= 0.05,
                "{name}: {b} Hz against {matched} Hz"
            );
        }
        assert_eq!((s.pd.damping, s.computed_torque.damping), (1.0, 1.0));
    }

    #[test]
    fn every_typed_field_has_a_row_and_every_row_a_field() {
        let typed = Given::default().typed();
        assert!(typed.numbers().iter().all(|v| v.is_finite()), "{typed:?}");
        let rows: usize = BLOCKS
            .iter()
            .flat_map(|b| b.settings)
            .filter(|r| matches!(r.kind, SpecKind::Quantity { .. }))
            .count();
        assert_eq!(rows, typed.numbers().len());
    }

    #[test]
    fn every_row_reads_back_what_it_sets_and_is_found_by_its_set_name() {
        let mut settings = Given::default().typed();
        for block in BLOCKS {
            for row in block.settings {
                let name = format!("{}.{}", block.set_name(), row.key);
                let found = row_of_set_name(&name).expect("found by its name");
                assert!(std::ptr::eq(found, row), "{name}");
                let value = match row.kind {
                    SpecKind::Quantity { .. } => SettingValue::Number(0.125),
                    SpecKind::Choice { choices, .. } => {
                        SettingValue::Choice(choices[choices.len() - 1])
                    }
                };
                assert_ne!(value_of(&settings, row), value, "{name}");
                set(&mut settings, row, value);
                assert_eq!(value_of(&settings, row), value, "{name}");
            }
        }
        assert!(row_of_set_name("vss.surfce").is_none());
        assert!(row_of_set_name("force.noise").is_none());
    }
}
