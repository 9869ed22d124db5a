//! A program's uncertainty set as `duet check --format json` gives it:
//! each range with the setting's name, its ends in SI units and its line,
//! and whether the script declares the set or it is the default.

use super::SourceFile;
use crate::lang::actual;
use crate::lang::units::Dim;
use crate::program::Program;
use crate::program::uncertainty::{Declared, Parameter};

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UncertaintyJson {
    /// `script` (the script's `uncertainty` block) or `default` (every
    /// link's mass within ±50 %).
    pub declared: &'static str,
    /// The block's line; `null` for the default set.
    pub line: Option<usize>,
    pub ranges: Vec<RangeJson>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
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
    let set = &program.uncertainty;
    let (declared, line) = match set.declared {
        Declared::Script(span) => ("script", Some(file.line(span.start as usize))),
        Declared::Default => ("default", None),
    };
    let ranges = set
        .ranges
        .iter()
        .map(|r| {
            let dim = match r.parameter {
                Parameter::Setting(s) => actual::spec(s).map_or(Dim::PLAIN, |spec| spec.dim),
                Parameter::EachLinkMass => Dim::PLAIN,
            };
            RangeJson {
                setting: actual::range_name(r.parameter, program),
                lo: r.lo,
                hi: r.hi,
                unit: dim.si_unit(),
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
