//! The settings blocks (`controller NAME { ... }`, `sensor NAME { ... }`,
//! `sim { ... }`): which blocks exist, which settings each takes, their
//! dimension, range and default, and the field of the typed
//! [`program::Settings`](crate::program::Settings) it fills. The table here is
//! the one source of truth; docs/language.md lists the same rows.

use std::collections::BTreeMap;

use super::ast::BlockKind;
use super::diag::Bound;
use super::units::Dim;
use crate::program::settings::{CompensationChoice, LawChoice};
use crate::program::settings::{IntegratorChoice, Settings};
use crate::span::Span;

/// The field of [`Settings`] a number fills.
pub type NumberSlot = fn(&mut Settings) -> &mut f64;
/// Fills the field of [`Settings`] of a choice, given the index of the word.
pub type ChoiceSlot = fn(&mut Settings, usize);

#[derive(Debug, Clone, Copy)]
pub enum SpecKind {
    Quantity {
        dim: Dim,
        bound: Bound,
        default: f64,
        slot: NumberSlot,
    },
    Choice {
        choices: &'static [&'static str],
        default: &'static str,
        slot: ChoiceSlot,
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
        },
        meaning,
    }
}

pub const BLOCKS: &[BlockSpec] = &[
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
                },
                meaning: "which tip force each link cancels (eq. (16)): the sensor's, the plan's, or none",
            },
        ],
    },
    BlockSpec {
        kind: BlockKind::Controller,
        name: "pd",
        settings: &[
            q(
                "bandwidth",
                Dim::FREQUENCY,
                Bound::Positive,
                16.0,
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
                8.0,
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
                "standard deviation of the tip force readings",
            ),
            q(
                "rate",
                Dim::FREQUENCY,
                Bound::Positive,
                1000.0,
                |s| &mut s.force.rate,
                "how often the force sensor is read",
            ),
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

/// A value given in a script.
#[derive(Debug, Clone, PartialEq)]
pub enum SettingValue {
    Number(f64),
    Choice(&'static str),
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
        assert_eq!(s.typed().pd.bandwidth, 16.0);
        assert_eq!(s.typed().sim.integrator, IntegratorChoice::Euler);
        assert_eq!(s.span("vss", "surface"), Some(Span::new(1, 2)));
    }

    #[test]
    fn docs_language_md_gives_each_setting_the_meaning_of_its_row() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/language.md");
        let doc = std::fs::read_to_string(path).unwrap_or_default();
        // `| block | setting | dimension | rule | default | meaning |`, the
        // block cell empty under the first row of a block.
        let mut rows = Vec::new();
        let mut block = String::new();
        for line in doc.lines().filter(|l| l.starts_with("| ")) {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            // The cells between the outer bars.
            let [_, b, key, _, _, _, meaning, _] = cells.as_slice() else {
                continue;
            };
            if !b.is_empty() {
                block = b.trim_matches('`').to_string();
            }
            let key = key.trim_matches('`').to_string();
            rows.push((block.clone(), key, meaning.to_string()));
        }
        for spec in BLOCKS {
            let label = match spec.kind {
                BlockKind::Controller => format!("controller {}", spec.name),
                BlockKind::Sensor => format!("sensor {}", spec.name),
                BlockKind::Sim => "sim".to_string(),
            };
            for row in spec.settings {
                let found = rows.iter().find(|(b, k, _)| *b == label && k == row.key);
                assert_eq!(
                    found.map(|(_, _, m)| m.as_str()),
                    Some(row.meaning),
                    "{label} {}",
                    row.key
                );
            }
        }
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
}
