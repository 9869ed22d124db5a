//! A program's uncertainty set as `duet check --format json` gives it:
//! each range with the setting's name, its ends in SI units and its line,
//! and whether the script declares the set or it is the default.

use super::SourceFile;
use crate::lang::actual;
use crate::lang::units::Dim;
use crate::lang::wording::quantity;
use crate::program::Program;
use crate::program::uncertainty::{Declared, Parameter};
use crate::robot::Robot;

#[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct UncertaintyJson {
    /// `script` (the script's `uncertainty` block) or `default` (every
    /// link's mass within ±50 %).
    pub declared: &'static str,
    /// The block's line; `null` for the default set.
    pub line: Option<usize>,
    pub ranges: Vec<RangeJson>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RangeJson {
    /// As a script names it: `crate.mass`, `links.mass`.
    pub setting: String,
    /// Its ends, in SI units of `unit`.
    pub lo: f64,
    pub hi: f64,
    /// `kg`, `N·m`, `s`; empty for a plain number.
    pub unit: String,
    /// The time of a step, s; `null`: from the start.
    pub at_s: Option<f64>,
    pub line: Option<usize>,
}

/// The uncertainty set of `program`, located in `file`.
pub fn uncertainty(file: &SourceFile, program: &Program) -> UncertaintyJson {
    narrowed(file, program, None)
}

/// The set over which a plan is certified: `program`'s set with every
/// range's width times `share` about what the script believes (what the
/// planner's torque budget fits, `Plan::certified`).
pub fn certified(
    file: &SourceFile,
    program: &Program,
    robot: &Robot,
    share: f64,
) -> UncertaintyJson {
    narrowed(file, program, Some((robot, share)))
}

/// The ranges in words: `links.mass 0.4 to 1.6, crate.mass 0.25 kg to 3 kg`.
pub fn words(set: &UncertaintyJson, program: &Program) -> String {
    let dim_of = |name: &str| {
        program
            .uncertainty
            .ranges
            .iter()
            .find(|r| actual::range_name(r.parameter, program) == name)
            .map_or(Dim::PLAIN, |r| dim(r.parameter))
    };
    set.ranges
        .iter()
        .map(|r| {
            let d = dim_of(&r.setting);
            format!(
                "{} {} to {}",
                r.setting,
                quantity(r.lo, d),
                quantity(r.hi, d)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn dim(parameter: Parameter) -> Dim {
    match parameter {
        Parameter::Setting(s) => actual::spec(s).map_or(Dim::PLAIN, |spec| spec.dim),
        Parameter::EachLinkMass => Dim::PLAIN,
    }
}

fn narrowed(
    file: &SourceFile,
    program: &Program,
    narrow: Option<(&Robot, f64)>,
) -> UncertaintyJson {
    let set = &program.uncertainty;
    let (declared, line) = match set.declared {
        Declared::Script(span) => ("script", Some(file.line(span.start as usize))),
        Declared::Default => ("default", None),
    };
    let ranges = set
        .ranges
        .iter()
        .map(|r| {
            let (lo, hi) = match narrow {
                None => (r.lo, r.hi),
                Some((robot, share)) => {
                    let believed = match r.parameter {
                        Parameter::Setting(s) => s.believed(program, robot),
                        Parameter::EachLinkMass => Some(1.0),
                    };
                    let b = believed.unwrap_or(r.lo).clamp(r.lo, r.hi);
                    (b + share * (r.lo - b), b + share * (r.hi - b))
                }
            };
            RangeJson {
                setting: actual::range_name(r.parameter, program),
                lo,
                hi,
                unit: dim(r.parameter).si_unit(),
                at_s: r.at,
                line: line.map(|_| file.line(r.span.start as usize)),
            }
        })
        .collect();
    UncertaintyJson {
        declared,
        line,
        ranges,
    }
}
