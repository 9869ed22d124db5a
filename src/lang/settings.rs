//! The settings blocks (`controller NAME { ... }`, `sensor NAME { ... }`,
//! `sim { ... }`): which blocks exist, which settings each takes, their
//! dimension, range and default. The table here is the one source of truth;
//! docs/language.md lists the same rows.

use std::collections::BTreeMap;

use super::ast::BlockKind;
use super::diag::Bound;
use super::span::Span;
use super::units::Dim;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpecKind {
    Quantity {
        dim: Dim,
        bound: Bound,
        default: f64,
    },
    Choice {
        choices: &'static [&'static str],
        default: &'static str,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettingSpec {
    pub key: &'static str,
    pub kind: SpecKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockSpec {
    pub kind: BlockKind,
    /// `vss`, `pd`, ...; empty for `sim`.
    pub name: &'static str,
    pub settings: &'static [SettingSpec],
}

const fn q(key: &'static str, dim: Dim, bound: Bound, default: f64) -> SettingSpec {
    SettingSpec {
        key,
        kind: SpecKind::Quantity {
            dim,
            bound,
            default,
        },
    }
}

pub const BLOCKS: &[BlockSpec] = &[
    BlockSpec {
        kind: BlockKind::Controller,
        name: "vss",
        settings: &[
            // Slope λ of the sliding surface σ = ė + λ·e, 1/s.
            q("surface", Dim::FREQUENCY, Bound::Positive, 10.0),
            // Boundary-layer width φ of sat(σ/φ), in units of σ (rad/s).
            q("boundary", Dim::PLAIN, Bound::Positive, 0.02),
            // Natural frequency (ω = 2π·f) and damping ratio of each link's
            // second-order reference model, eq. (4).
            q("model_frequency", Dim::FREQUENCY, Bound::Positive, 5.0),
            q("model_damping", Dim::PLAIN, Bound::Positive, 1.0),
            // Margin on the interaction bound Δ_i of eq. (14) for the model
            // error the controller must tolerate: Δ_i = (1 + margin)·max|e_i|.
            q("margin", Dim::PLAIN, Bound::NonNegative, 0.5),
        ],
    },
    BlockSpec {
        kind: BlockKind::Controller,
        name: "pd",
        settings: &[
            q("bandwidth", Dim::FREQUENCY, Bound::Positive, 4.0),
            q("damping", Dim::PLAIN, Bound::Positive, 1.0),
        ],
    },
    BlockSpec {
        kind: BlockKind::Controller,
        name: "computed_torque",
        settings: &[
            q("bandwidth", Dim::FREQUENCY, Bound::Positive, 4.0),
            q("damping", Dim::PLAIN, Bound::Positive, 1.0),
        ],
    },
    BlockSpec {
        kind: BlockKind::Sensor,
        name: "force",
        settings: &[
            q("noise", Dim::FORCE, Bound::NonNegative, 0.0),
            q("rate", Dim::FREQUENCY, Bound::Positive, 1000.0),
        ],
    },
    BlockSpec {
        kind: BlockKind::Sim,
        name: "",
        settings: &[
            q("step", Dim::TIME, Bound::Positive, 1e-4),
            q("control", Dim::FREQUENCY, Bound::Positive, 1000.0),
            SettingSpec {
                key: "integrator",
                kind: SpecKind::Choice {
                    choices: &["rk4", "euler"],
                    default: "rk4",
                },
            },
        ],
    },
];

/// What `block.key` takes, and its default.
fn spec(block: &str, key: &str) -> Option<SpecKind> {
    BLOCKS
        .iter()
        .filter(|b| b.name == block)
        .flat_map(|b| b.settings.iter())
        .find(|s| s.key == key)
        .map(|s| s.kind)
}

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

/// The settings a script gave, with the span of each; anything not given
/// takes the default of [`BLOCKS`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Settings {
    given: BTreeMap<(&'static str, &'static str), (SettingValue, Span)>,
}

impl Settings {
    pub fn set(&mut self, block: &'static str, key: &'static str, value: SettingValue, span: Span) {
        self.given.insert((block, key), (value, span));
    }

    /// The number for `block.key` (block `""` is `sim`), given or default.
    pub fn number(&self, block: &str, key: &str) -> f64 {
        match (self.given.get(&(block, key)), spec(block, key)) {
            (Some((SettingValue::Number(v), _)), _) => *v,
            (_, Some(SpecKind::Quantity { default, .. })) => default,
            _ => f64::NAN,
        }
    }

    /// The word for `block.key`, given or default.
    pub fn choice(&self, block: &str, key: &str) -> &'static str {
        match (self.given.get(&(block, key)), spec(block, key)) {
            (Some((SettingValue::Choice(c), _)), _) => c,
            (_, Some(SpecKind::Choice { default, .. })) => default,
            _ => "",
        }
    }

    /// Where `block.key` was given, if it was.
    pub fn span(&self, block: &str, key: &str) -> Option<Span> {
        self.given.get(&(block, key)).map(|(_, s)| *s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_apply_until_a_value_is_given() {
        let mut s = Settings::default();
        assert_eq!(s.number("", "step"), 1e-4);
        assert_eq!(s.number("vss", "surface"), 10.0);
        assert_eq!(s.choice("", "integrator"), "rk4");
        s.set("vss", "surface", SettingValue::Number(4.0), Span::new(1, 2));
        assert_eq!(s.number("vss", "surface"), 4.0);
        assert_eq!(s.span("vss", "surface"), Some(Span::new(1, 2)));
        assert!(s.number("vss", "nope").is_nan());
    }
}
