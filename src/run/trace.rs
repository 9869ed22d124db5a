//! The run's trace: one row per control tick, written as CSV. Columns:
//! `time_s`, `phase`, then for each link (`l1`–`l3` left, `r1`–`r3` right)
//! `theta`, `omega`, `model` (x̂), `ref` (r), `sigma`, `u`, `torque`, then
//! the measured force on each tip (`force_left_x`, ...) and the pose of the
//! phase's object (`object_x`, `object_y`, `object_angle`; empty when the
//! phase has none). Numbers are printed shortest-round-trip, so the same
//! run gives the same bytes.

use std::fmt::Write as _;

use nalgebra::Vector3;

use crate::coord::{Readings, Tick};
use crate::plan::PhaseKind;
use crate::plant::BodyState;

/// Values per link per row.
const PER_LINK: [&str; 7] = ["theta", "omega", "model", "ref", "sigma", "u", "torque"];
const LINKS: [&str; 6] = ["l1", "l2", "l3", "r1", "r2", "r3"];
/// Numbers in one row after `time_s` and `phase`.
pub const WIDTH: usize = 6 * PER_LINK.len() + 4 + 3;

/// The rows of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub phases: Vec<PhaseKind>,
    pub time: Vec<f64>,
    pub phase: Vec<u32>,
    /// `WIDTH` numbers per row (NaN for an absent object).
    pub values: Vec<f64>,
}

impl Trace {
    pub fn header() -> String {
        let mut h = String::from("time_s,phase");
        for link in LINKS {
            for v in PER_LINK {
                let _ = write!(h, ",{link}_{v}");
            }
        }
        for col in [
            "force_left_x",
            "force_left_y",
            "force_right_x",
            "force_right_y",
            "object_x",
            "object_y",
            "object_angle",
        ] {
            let _ = write!(h, ",{col}");
        }
        h
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    pub fn push(&mut self, time: f64, phase: u32, row: &[f64; WIDTH]) {
        self.time.push(time);
        self.phase.push(phase);
        self.values.extend_from_slice(row);
    }

    /// One row's numbers.
    pub fn row(&self, k: usize) -> &[f64] {
        &self.values[k * WIDTH..(k + 1) * WIDTH]
    }

    /// The whole trace as CSV text.
    pub fn to_csv(&self) -> String {
        let mut out = Trace::header();
        out.push('\n');
        for k in 0..self.len() {
            let name = self
                .phases
                .get(self.phase[k] as usize)
                .map_or("", |p| p.name());
            let _ = write!(out, "{},{}", self.time[k], name);
            for v in self.row(k) {
                if v.is_nan() {
                    out.push(',');
                } else {
                    let _ = write!(out, ",{v}");
                }
            }
            out.push('\n');
        }
        out
    }
}

/// The numbers of one tick's row.
pub fn row(
    readings: &Readings,
    tick: &Tick,
    applied: &[Vector3<f64>; 2],
    object: Option<&BodyState>,
) -> [f64; WIDTH] {
    let mut row = [f64::NAN; WIDTH];
    for (l, out) in tick.links.iter().enumerate() {
        let (a, i) = (l / 3, l % 3);
        let arm = &readings.arms[a];
        let values = [
            arm.theta[i],
            arm.omega[i],
            out.model.position,
            tick.reference[l],
            out.sigma,
            out.input,
            applied[a][i],
        ];
        row[PER_LINK.len() * l..PER_LINK.len() * (l + 1)].copy_from_slice(&values);
    }
    let forces = 6 * PER_LINK.len();
    for (a, sensed) in tick.sensed.iter().enumerate() {
        row[forces + 2 * a] = sensed.force.x;
        row[forces + 2 * a + 1] = sensed.force.y;
    }
    if let Some(body) = object {
        row[forces + 4] = body.position.x;
        row[forces + 5] = body.position.y;
        row[forces + 6] = body.angle;
    }
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_have_as_many_fields_as_the_header() {
        let mut t = Trace {
            phases: vec![PhaseKind::Approach],
            ..Trace::default()
        };
        let mut row = [0.5; WIDTH];
        row[WIDTH - 1] = f64::NAN;
        t.push(0.001, 0, &row);
        let csv = t.to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        let fields = |l: &str| l.split(',').count();
        assert_eq!(lines.len(), 2);
        assert_eq!(fields(lines[0]), fields(lines[1]));
        assert_eq!(fields(lines[0]), WIDTH + 2);
        assert!(lines[1].starts_with("0.001,approach,0.5,") && lines[1].ends_with(','));
    }
}
