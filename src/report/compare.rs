//! `duet compare`'s results: one row per case of the grid (controller ×
//! plant values × seed) with the figures of its summary.json, the table
//! people read, compare.csv and the chart. The columns: docs/compare.md.

use std::fmt::Write as _;

use super::summary::Summary;
use crate::lang::diag::Severity;
use crate::program::settings::ControllerChoice;
use crate::run::Status;

/// One `--set` value of a case, in SI units.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Value {
    pub name: String,
    /// As the command line gave it (`1.5kg`).
    pub text: String,
    /// In SI units (`1.5`); `None` for a word (a choice of a block's
    /// setting: `computed_torque.force=planned`).
    pub value: Option<f64>,
}

/// One case and how it went.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Row {
    /// Place of the case in the whole grid.
    pub case: usize,
    /// Cases in the whole grid.
    pub of: usize,
    pub controller: ControllerChoice,
    pub set: Vec<Value>,
    pub seed: u64,
    pub status: RowStatus,
    pub final_object_error_m: Option<f64>,
    pub max_tracking_error_rad: Option<f64>,
    pub rms_force_error_n: Option<f64>,
    pub chattering_nm_per_s: Option<f64>,
    pub peak_torque_nm: Option<f64>,
    /// Why a case failed: its first failure, or why it could not run.
    pub reason: String,
}

/// How a case went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RowStatus {
    /// The task was done.
    Ok,
    /// The run failed.
    Failed,
    /// It could not run.
    Error,
}

impl RowStatus {
    /// `ok`, `failed` or `error`, as compare.csv and compare.json write it.
    pub fn name(self) -> &'static str {
        match self {
            RowStatus::Ok => "ok",
            RowStatus::Failed => "failed",
            RowStatus::Error => "error",
        }
    }
}

impl Row {
    /// A case's row from its run's summary.
    pub fn of_summary(case: usize, of: usize, set: Vec<Value>, s: &Summary) -> Row {
        let reason = match s.status {
            Status::Ok => String::new(),
            Status::Failed => s
                .events
                .iter()
                .find(|e| e.severity == Severity::Error)
                .map(|e| {
                    format!(
                        "{} at {:.3} s (line {}): {}",
                        e.code, e.time_s, e.line, e.message
                    )
                })
                .unwrap_or_else(|| "the run failed".into()),
        };
        Row {
            case,
            of,
            controller: s.controller,
            set,
            seed: s.seed,
            status: match s.status {
                Status::Ok => RowStatus::Ok,
                Status::Failed => RowStatus::Failed,
            },
            final_object_error_m: s.final_object_error_m,
            max_tracking_error_rad: s.overall.max_tracking_error_rad,
            rms_force_error_n: s.overall.rms_force_error_n,
            chattering_nm_per_s: s.overall.chattering_nm_per_s,
            peak_torque_nm: s.overall.peak_torque_nm,
            reason,
        }
    }

    /// A case that could not run.
    pub fn error(
        case: usize,
        of: usize,
        controller: ControllerChoice,
        set: Vec<Value>,
        seed: u64,
        reason: String,
    ) -> Row {
        Row {
            case,
            of,
            controller,
            set,
            seed,
            status: RowStatus::Error,
            final_object_error_m: None,
            max_tracking_error_rad: None,
            rms_force_error_n: None,
            chattering_nm_per_s: None,
            peak_torque_nm: None,
            reason,
        }
    }

    fn figures(&self) -> [Option<f64>; 5] {
        [
            self.final_object_error_m,
            self.max_tracking_error_rad,
            self.rms_force_error_n,
            self.chattering_nm_per_s,
            self.peak_torque_nm,
        ]
    }
}

/// What compare.json holds and `--format json` prints.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Comparison {
    pub script: String,
    /// The `--set` names, in the order of the columns.
    pub names: Vec<String>,
    pub rows: Vec<Row>,
}

const FIGURES: [&str; 5] = [
    "final_object_error_m",
    "max_tracking_error_rad",
    "rms_force_error_n",
    "chattering_nm_per_s",
    "peak_torque_nm",
];

fn csv_field(out: &mut String, text: &str) {
    if text.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&text.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(text);
    }
}

/// compare.csv: a header, then one line per case.
pub fn to_csv(c: &Comparison) -> String {
    let mut out = String::from("controller");
    for n in &c.names {
        out.push(',');
        csv_field(&mut out, n);
    }
    out.push_str(",seed,status");
    for f in FIGURES {
        let _ = write!(out, ",{f}");
    }
    out.push_str(",reason\n");
    for r in &c.rows {
        csv_field(&mut out, r.controller.name());
        for v in &r.set {
            match v.value {
                Some(x) => {
                    let _ = write!(out, ",{x}");
                }
                None => {
                    out.push(',');
                    csv_field(&mut out, &v.text);
                }
            }
        }
        let _ = write!(out, ",{},{}", r.seed, r.status.name());
        for f in r.figures() {
            match f {
                Some(v) => {
                    let _ = write!(out, ",{v}");
                }
                None => out.push(','),
            }
        }
        out.push(',');
        csv_field(&mut out, &r.reason);
        out.push('\n');
    }
    out
}

/// The table `duet compare` prints.
pub fn table(c: &Comparison) -> String {
    let mut out = String::new();
    let mut head = vec!["controller".to_string()];
    head.extend(c.names.iter().cloned());
    head.extend(
        [
            "seed",
            "status",
            "final err mm",
            "θ err max mrad",
            "F err rms N",
            "chatter N·m/s",
            "peak τ N·m",
        ]
        .map(String::from),
    );
    let cell = |v: Option<f64>, scale: f64, digits: usize| {
        v.map_or("-".to_string(), |v| format!("{:.*}", digits, v * scale))
    };
    let rows: Vec<Vec<String>> = c
        .rows
        .iter()
        .map(|r| {
            let mut cells = vec![r.controller.name().to_string()];
            cells.extend(r.set.iter().map(|v| v.text.clone()));
            cells.push(r.seed.to_string());
            cells.push(r.status.name().to_string());
            cells.push(cell(r.final_object_error_m, 1e3, 3));
            cells.push(cell(r.max_tracking_error_rad, 1e3, 3));
            cells.push(cell(r.rms_force_error_n, 1.0, 3));
            cells.push(cell(r.chattering_nm_per_s, 1.0, 1));
            cells.push(cell(r.peak_torque_nm, 1.0, 2));
            cells
        })
        .collect();
    let widths: Vec<usize> = (0..head.len())
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .chain([head[i].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let names = c.names.len();
    let line = |out: &mut String, cells: &[String], reason: &str| {
        for (i, (c, w)) in cells.iter().zip(&widths).enumerate() {
            let pad = w - c.chars().count();
            if i > 0 {
                out.push_str("  ");
            }
            // Names and words left, numbers right.
            if i <= names || i == names + 2 {
                let _ = write!(out, "{c}{}", " ".repeat(pad));
            } else {
                let _ = write!(out, "{}{c}", " ".repeat(pad));
            }
        }
        if !reason.is_empty() {
            let _ = write!(out, "  {reason}");
        }
        out.push('\n');
    };
    line(&mut out, &head, "reason");
    for (cells, r) in rows.iter().zip(&c.rows) {
        line(&mut out, cells, &r.reason);
    }
    let failed = c.rows.iter().filter(|r| r.status != RowStatus::Ok).count();
    let _ = writeln!(out, "{} cases, {} not ok", c.rows.len(), failed);
    out
}

/// The chart of final error and chattering per case (SVG).
pub fn chart(c: &Comparison) -> String {
    let labels: Vec<String> = c
        .rows
        .iter()
        .map(|r| {
            let mut l = r.controller.name().to_string();
            for v in &r.set {
                let _ = write!(l, " {}", v.text);
            }
            if c.rows.iter().any(|o| o.seed != 0) {
                let _ = write!(l, " s{}", r.seed);
            }
            l
        })
        .collect();
    let ok: Vec<bool> = c.rows.iter().map(|r| r.status == RowStatus::Ok).collect();
    super::html::plots::bars(
        "Final object error and chattering per case",
        &labels,
        &ok,
        &[
            (
                "final object error",
                "error (mm)",
                c.rows
                    .iter()
                    .map(|r| r.final_object_error_m.map(|v| v * 1e3))
                    .collect(),
            ),
            (
                "chattering",
                "chattering (N·m/s)",
                c.rows.iter().map(|r| r.chattering_nm_per_s).collect(),
            ),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(reason: &str) -> Row {
        Row::error(
            0,
            1,
            ControllerChoice::Pd,
            vec![Value {
                name: "crate.mass".into(),
                text: "1500 g".into(),
                value: Some(1.5),
            }],
            3,
            reason.into(),
        )
    }

    #[test]
    fn csv_holds_si_values_and_quotes_what_needs_it() {
        let c = Comparison {
            script: "t.task".into(),
            names: vec!["crate.mass".into()],
            rows: vec![row("it said \"no\", twice")],
        };
        let csv = to_csv(&c);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 2);
        assert_eq!(
            lines[1],
            "pd,1.5,3,error,,,,,,\"it said \"\"no\"\", twice\""
        );
        assert!(table(&c).contains("1 cases, 1 not ok"));
    }
}
