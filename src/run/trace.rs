//! The run's trace: one row per control tick, written as CSV. Columns:
//! `time_s`, `phase`, then for each link (`l1`–`l3` left, `r1`–`r3` right)
//! `theta`, `omega`, `model` (x̂), `ref` (r), `sigma`, `phi` (φ, the
//! boundary layer the controller used), `u`, `torque`, then
//! the measured force on each tip (`force_left_x`, ...) and the pose of the
//! phase's object (`object_x`, `object_y`, `object_angle`; empty when the
//! phase has none). Numbers are printed shortest-round-trip (in exponent
//! form when that is shorter), so the same run gives the same bytes. This module alone knows the columns: the pages
//! read a row's fields.

use std::fmt::Write as _;

use nalgebra::{Vector2, Vector3};

use super::Event;
use crate::coord::{Readings, Tick};
use crate::plan::{PhaseKind, Plan};
use crate::plant::BodyState;
use crate::robot::{ArmSide, LinkId, Links};

/// What one link did at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkRow {
    /// Measured angle and rate, rad and rad/s.
    pub theta: f64,
    pub omega: f64,
    /// The reference model's state x̂ (0 under a baseline), rad.
    pub model: f64,
    /// The reference input as handed to the controller, rad.
    pub reference: f64,
    /// σ (0 under a baseline), rad/s.
    pub sigma: f64,
    /// φ_i, the width of the boundary layer the controller used (0 under
    /// the literal law and the baselines), rad/s.
    pub phi: f64,
    /// The link input u_i (0 under a baseline), N·m.
    pub input: f64,
    /// The applied joint torque, N·m.
    pub torque: f64,
}

impl LinkRow {
    /// The column names after the link's label, in order.
    pub const COLUMNS: [&'static str; 8] = [
        "theta", "omega", "model", "ref", "sigma", "phi", "u", "torque",
    ];

    /// The indices of [`LinkRow::COLUMNS`] in the byte order of the names
    /// (the order of a JSON object's keys in run.mcap).
    pub const SORTED: [usize; 8] = [2, 1, 5, 3, 4, 0, 7, 6];

    /// The values in the order of [`LinkRow::COLUMNS`].
    pub fn values(&self) -> [f64; 8] {
        [
            self.theta,
            self.omega,
            self.model,
            self.reference,
            self.sigma,
            self.phi,
            self.input,
            self.torque,
        ]
    }
}

/// One tick's row after its time and phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub links: Links<LinkRow>,
    /// The measured force on each tip, N.
    pub forces: [Vector2<f64>; 2],
    /// The pose of the phase's object (x, y, angle), if it has one.
    pub object: Option<Vector3<f64>>,
}

impl Row {
    /// The columns after the links'.
    const TAIL: [&'static str; 7] = [
        "force_left_x",
        "force_left_y",
        "force_right_x",
        "force_right_y",
        "object_x",
        "object_y",
        "object_angle",
    ];

    /// Every number of the row in column order (NaN for an absent object).
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        let links = self.links.values().flat_map(LinkRow::values);
        let forces = self.forces.iter().flat_map(|f| [f.x, f.y]);
        let object = self.object.map_or([f64::NAN; 3], |o| [o.x, o.y, o.z]);
        links.chain(forces).chain(object)
    }
}

/// The rows of a run: every tick's, or every `stride`-th tick's in a
/// trace kept to a bounded number of rows ([`Trace::bounded`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub phases: Vec<PhaseKind>,
    pub time: Vec<f64>,
    pub phase: Vec<u32>,
    pub rows: Vec<Row>,
    /// Row `j` is the run's tick `j · stride` (1 when every tick is kept).
    pub stride: usize,
    /// Most rows kept: when full, every other row goes and the stride
    /// doubles.
    limit: usize,
    /// Ticks offered so far.
    ticks: usize,
}

impl Default for Trace {
    fn default() -> Trace {
        Trace {
            phases: Vec::new(),
            time: Vec::new(),
            phase: Vec::new(),
            rows: Vec::new(),
            stride: 1,
            limit: usize::MAX,
            ticks: 0,
        }
    }
}

/// Takes a run's trace rows as the run makes them (`run::run_recorded`).
pub trait Recorder {
    /// The row of the tick at `time` s in the plan's phase `phase`;
    /// `events` is every event the run has reported so far.
    fn row(&mut self, time: f64, phase: u32, row: &Row, events: &[Event]);
}

impl Recorder for Trace {
    fn row(&mut self, time: f64, phase: u32, row: &Row, _: &[Event]) {
        self.push(time, phase, *row);
    }
}

impl Trace {
    /// An empty trace of a run of `plan` that keeps every row.
    pub fn of(plan: &Plan) -> Trace {
        Trace {
            phases: plan.phases.iter().map(|p| p.kind).collect(),
            ..Trace::default()
        }
    }

    /// An empty trace of a run of `plan` that keeps at most `limit` rows
    /// (at least 2), evenly spaced in ticks: all of a run that has no more.
    pub fn bounded(plan: &Plan, limit: usize) -> Trace {
        Trace {
            limit: limit.max(2),
            ..Trace::of(plan)
        }
    }

    pub fn header() -> String {
        let mut h = String::from("time_s,phase");
        for link in LinkId::ALL {
            for v in LinkRow::COLUMNS {
                let _ = write!(h, ",{}_{v}", link.label());
            }
        }
        for col in Row::TAIL {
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

    /// Offers the next tick's row: kept when its tick is a multiple of the
    /// stride.
    pub fn push(&mut self, time: f64, phase: u32, row: Row) {
        let tick = self.ticks;
        self.ticks += 1;
        if !tick.is_multiple_of(self.stride) {
            return;
        }
        if self.len() == self.limit {
            self.halve();
            if !tick.is_multiple_of(self.stride) {
                return;
            }
        }
        self.time.push(time);
        self.phase.push(phase);
        self.rows.push(row);
    }

    /// Keeps every other row (the first included) and doubles the stride.
    fn halve(&mut self) {
        fn even<T: Copy>(v: &mut Vec<T>) {
            let mut j = 0;
            v.retain(|_| {
                j += 1;
                j % 2 == 1
            });
        }
        even(&mut self.time);
        even(&mut self.phase);
        even(&mut self.rows);
        self.stride *= 2;
    }

    /// Writes the trace as CSV into `out`, a row at a time (`out` needs no
    /// buffer of its own: the CSV writer has one).
    pub fn write_csv(&self, out: impl std::io::Write) -> std::io::Result<()> {
        let mut csv = CsvTrace::new(out, self.phases.clone())?;
        for ((time, phase), row) in self.time.iter().zip(&self.phase).zip(&self.rows) {
            csv.row(*time, *phase, row)?;
        }
        csv.finish().map(drop)
    }
}

/// trace.csv as the run goes: the header first, then a row a tick.
pub struct CsvTrace<W: std::io::Write> {
    csv: csv::Writer<W>,
    phases: Vec<PhaseKind>,
    /// The field being written (kept to reuse its room).
    field: String,
}

impl<W: std::io::Write> CsvTrace<W> {
    /// Writes the header into `out` (through the CSV writer's buffer) for
    /// a run whose phases are `phases`.
    pub fn new(out: W, phases: Vec<PhaseKind>) -> std::io::Result<CsvTrace<W>> {
        let mut csv = csv::Writer::from_writer(out);
        csv.write_record(Trace::header().split(','))?;
        Ok(CsvTrace {
            csv,
            phases,
            field: String::new(),
        })
    }

    /// Writes one tick's row.
    pub fn row(&mut self, time: f64, phase: u32, row: &Row) -> std::io::Result<()> {
        let (csv, field) = (&mut self.csv, &mut self.field);
        field.clear();
        write_number(field, time);
        csv.write_field(&*field)?;
        csv.write_field(self.phases.get(phase as usize).map_or("", |p| p.name()))?;
        for v in row.values() {
            field.clear();
            if !v.is_nan() {
                write_number(field, v);
            }
            csv.write_field(&*field)?;
        }
        csv.write_record(None::<&[u8]>).map_err(Into::into)
    }

    /// Flushes what is buffered and hands back the writer.
    pub fn finish(self) -> std::io::Result<W> {
        self.csv
            .into_inner()
            .map_err(|e| std::io::Error::other(e.to_string()))
    }
}

/// Appends `v` shortest-round-trip, in exponent form when that is shorter
/// (`1e308`, not 309 digits; `1e-7`, not `0.0000001`), so that a CSV
/// number reads back as the same `f64` and takes the fewest characters.
pub fn write_number(out: &mut String, v: f64) {
    let start = out.len();
    let _ = write!(out, "{v}");
    let plain = out.len() - start;
    // Only two shapes can be longer than their exponent form: a fraction
    // with two zeros or more after the point (`0.005`, `5e-3`), and a
    // whole number ending in two zeros or more (`1000`, `1e3`).
    let digits = out[start..].trim_start_matches('-');
    let candidate = digits.starts_with("0.00") || !digits.contains('.') && digits.ends_with("00");
    if candidate {
        let _ = write!(out, "{v:e}");
        if out.len() - start - plain < plain {
            out.replace_range(start..start + plain, "");
        } else {
            out.truncate(start + plain);
        }
    }
}

/// One tick's row.
pub fn row(
    readings: &Readings,
    tick: &Tick,
    applied: &[Vector3<f64>; 2],
    object: Option<&BodyState>,
) -> Row {
    let links = Links::from_fn(|l| {
        let arm = &readings.arms[l.arm];
        let out = &tick.links[l];
        LinkRow {
            theta: arm.theta[l.index],
            omega: arm.omega[l.index],
            model: out.model.position,
            reference: tick.reference[l],
            sigma: out.sigma,
            phi: out.boundary,
            input: out.input,
            torque: applied[l.arm][l.index],
        }
    });
    Row {
        links,
        forces: ArmSide::each(|side| tick.sensed[side].force),
        object: object.map(|b| Vector3::new(b.position.x, b.position.y, b.angle)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorted_lists_the_columns_in_byte_order() {
        let names = LinkRow::SORTED.map(|i| LinkRow::COLUMNS[i]);
        let mut sorted = LinkRow::COLUMNS;
        sorted.sort_unstable();
        assert_eq!(names, sorted);
    }

    #[test]
    fn rows_have_as_many_fields_as_the_header() {
        let mut t = Trace {
            phases: vec![PhaseKind::Approach],
            ..Trace::default()
        };
        let link = LinkRow {
            theta: 0.5,
            ..LinkRow::default()
        };
        let row = Row {
            links: Links::splat(link),
            forces: [Vector2::new(1.5, 2.0); 2],
            object: None,
        };
        t.push(0.001, 0, row);
        let mut bytes = Vec::new();
        assert!(t.write_csv(&mut bytes).is_ok());
        let csv = String::from_utf8_lossy(&bytes);
        let lines: Vec<&str> = csv.lines().collect();
        let fields = |l: &str| l.split(',').count();
        assert_eq!(lines.len(), 2);
        assert_eq!(fields(lines[0]), fields(lines[1]));
        assert_eq!(
            fields(lines[0]),
            2 + 6 * LinkRow::COLUMNS.len() + Row::TAIL.len()
        );
        assert!(lines[0].starts_with(
            "time_s,phase,l1_theta,l1_omega,l1_model,l1_ref,l1_sigma,l1_phi,l1_u,l1_torque,l2_theta,"
        ));
        assert!(lines[0].ends_with(",r3_torque,force_left_x,force_left_y,force_right_x,force_right_y,object_x,object_y,object_angle"));
        assert!(lines[1].starts_with("1e-3,approach,0.5,0,") && lines[1].ends_with("1.5,2,,,"));
    }

    #[test]
    fn numbers_are_shortest_round_trip_in_exponent_form_when_shorter() {
        let text = |v: f64| {
            let mut s = String::new();
            write_number(&mut s, v);
            s
        };
        for (v, want) in [
            (1e308, "1e308"),
            (f64::MAX, "1.7976931348623157e308"),
            (1e-7, "1e-7"),
            (5e-324, "5e-324"),
            (1000.0, "1e3"),
            (100.0, "100"),
            (0.5, "0.5"),
            (-0.0, "-0"),
            (123.456, "123.456"),
            (-2.5e-5, "-2.5e-5"),
        ] {
            assert_eq!(text(v), want);
        }
        for v in [1e308, 1e-7, 0.1 + 0.2, -1.0 / 3.0, 6.02214076e23, 5e-324] {
            let s = text(v);
            assert_eq!(s.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()), "{s}");
            assert!(s.len() <= format!("{v}").len().min(format!("{v:e}").len()));
        }
        let mut after = String::from("x,");
        write_number(&mut after, 1e300);
        assert_eq!(after, "x,1e300");
    }
}
