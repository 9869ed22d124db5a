//! `duet compare`'s results: one row per case of the grid (controller ×
//! plant values × seed) with the figures of its summary.json, the table
//! people read, compare.csv and the chart. The columns: docs/compare.md.

use std::fmt::Write as _;

use super::summary::Summary;
use crate::lang::diag::Severity;
use crate::program::settings::ControllerChoice;
use crate::run::Status;
use crate::run::trace::write_number;

/// One `--set` value of a case, in SI units.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Value {
    pub name: String,
    /// As the command line gave it (`1.5kg`).
    pub text: String,
    /// In SI units (`1.5`); `None` for a word (a choice of a block's
    /// setting: `computed_torque.force=planned`).
    pub value: Option<f64>,
}

/// One case and how it went.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Row {
    /// Place of the case in the whole grid.
    pub case: usize,
    /// Cases in the whole grid.
    pub of: usize,
    pub controller: ControllerChoice,
    pub set: Vec<Value>,
    pub seed: u64,
    /// The plant drawn from the script's uncertainty set (`--samples`):
    /// its index, from 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample: Option<u64>,
    /// The values drawn for it, in SI units, in the order of
    /// [`Comparison::drawn`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub drawn: Vec<Value>,
    pub status: RowStatus,
    pub final_object_error_m: Option<f64>,
    pub max_tracking_error_rad: Option<f64>,
    pub rms_force_error_n: Option<f64>,
    pub chattering_nm_per_s: Option<f64>,
    pub peak_torque_nm: Option<f64>,
    /// The worst tip error of the phases that carry an object, m. Rows
    /// written before the column existed read as unmeasured.
    #[serde(default)]
    pub max_carry_tip_error_m: Option<f64>,
    /// The chattering net of the plan (of applied − planned torque), N·m/s.
    #[serde(default)]
    pub chattering_net_nm_per_s: Option<f64>,
    /// Why a case failed: its first failure, or why it could not run.
    pub reason: String,
}

/// How a case went.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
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
            sample: None,
            drawn: Vec::new(),
            status: match s.status {
                Status::Ok => RowStatus::Ok,
                Status::Failed => RowStatus::Failed,
            },
            final_object_error_m: s.final_object_error_m,
            max_tracking_error_rad: s.overall.max_tracking_error_rad,
            rms_force_error_n: s.overall.rms_force_error_n,
            chattering_nm_per_s: s.overall.chattering_nm_per_s,
            peak_torque_nm: s.overall.peak_torque_nm,
            max_carry_tip_error_m: s.overall.max_carry_tip_error_m,
            chattering_net_nm_per_s: s.overall.chattering_net_nm_per_s,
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
            sample: None,
            drawn: Vec::new(),
            status: RowStatus::Error,
            final_object_error_m: None,
            max_tracking_error_rad: None,
            rms_force_error_n: None,
            chattering_nm_per_s: None,
            peak_torque_nm: None,
            max_carry_tip_error_m: None,
            chattering_net_nm_per_s: None,
            reason,
        }
    }

    fn figures(&self) -> [Option<f64>; FIGURES.len()] {
        [
            self.final_object_error_m,
            self.max_tracking_error_rad,
            self.rms_force_error_n,
            self.chattering_nm_per_s,
            self.peak_torque_nm,
            self.max_carry_tip_error_m,
            self.chattering_net_nm_per_s,
        ]
    }
}

/// What compare.json holds and `--format json` prints.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Comparison {
    pub script: String,
    /// The `--set` names, in the order of the columns.
    pub names: Vec<String>,
    /// With `--samples`: the names of the drawn settings, in the order of
    /// the columns.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub drawn: Vec<String>,
    /// The SI unit of each plant setting of `names` and `drawn` (`crate.mass`
    /// → `kg`), for the chart's axes. Not written: compare.json stays the
    /// same whether the grid ran whole or in shards, which do not carry it.
    #[serde(skip)]
    pub units: std::collections::BTreeMap<String, String>,
    pub rows: Vec<Row>,
    /// With `--samples`: each controller's cases summed up ([`summarize`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub summary: Vec<ControllerSummary>,
}

impl super::schema::Output for Comparison {
    const NAME: &'static str = "compare";
    const SCHEMA_VERSION: u32 = 1;
}

/// One controller's cases of a Monte Carlo sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ControllerSummary {
    pub controller: ControllerChoice,
    pub cases: usize,
    /// Cases whose task was done.
    pub ok: usize,
    /// `ok / cases`.
    pub success_rate: f64,
    /// Each figure over the cases that measured it.
    pub figures: Vec<FigureSummary>,
    /// The first case that is not ok, else the one with the largest final
    /// object error.
    pub worst: Option<WorstCase>,
}

/// One figure's median and worst (largest) over a controller's cases.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FigureSummary {
    pub figure: String,
    /// The cases that measured it.
    pub cases: usize,
    pub median: Option<f64>,
    pub worst: Option<f64>,
}

/// The worst case of a controller, with its plant.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct WorstCase {
    /// Its place in the grid, from 0.
    pub case: usize,
    pub sample: Option<u64>,
    pub seed: u64,
    pub status: RowStatus,
    pub reason: String,
    pub set: Vec<Value>,
    pub drawn: Vec<Value>,
}

/// The median of `values` (the mean of the middle two of an even count).
fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(values[n / 2]),
        _ => Some(0.5 * (values[n / 2 - 1] + values[n / 2])),
    }
}

/// Each controller's cases of `rows`, in the order the controllers come.
pub fn summarize(rows: &[Row]) -> Vec<ControllerSummary> {
    let mut controllers: Vec<ControllerChoice> = Vec::new();
    for r in rows {
        if !controllers.contains(&r.controller) {
            controllers.push(r.controller);
        }
    }
    controllers
        .into_iter()
        .map(|controller| {
            let mine: Vec<&Row> = rows.iter().filter(|r| r.controller == controller).collect();
            let ok = mine.iter().filter(|r| r.status == RowStatus::Ok).count();
            let figures = FIGURES
                .iter()
                .enumerate()
                .map(|(i, name)| {
                    let mut values: Vec<f64> = mine.iter().filter_map(|r| r.figures()[i]).collect();
                    let worst = values.iter().copied().max_by(f64::total_cmp);
                    FigureSummary {
                        figure: (*name).to_string(),
                        cases: values.len(),
                        median: median(&mut values),
                        worst,
                    }
                })
                .collect();
            let worst = mine
                .iter()
                .find(|r| r.status != RowStatus::Ok)
                .or_else(|| {
                    mine.iter()
                        .filter(|r| r.final_object_error_m.is_some())
                        .rev()
                        .max_by(|a, b| {
                            let e = |r: &Row| r.final_object_error_m.unwrap_or(0.0);
                            e(a).total_cmp(&e(b))
                        })
                })
                .map(|r| WorstCase {
                    case: r.case,
                    sample: r.sample,
                    seed: r.seed,
                    status: r.status,
                    reason: r.reason.clone(),
                    set: r.set.clone(),
                    drawn: r.drawn.clone(),
                });
            ControllerSummary {
                controller,
                cases: mine.len(),
                ok,
                success_rate: if mine.is_empty() {
                    0.0
                } else {
                    ok as f64 / mine.len() as f64
                },
                figures,
                worst,
            }
        })
        .collect()
}

/// The figures of a row, as compare.csv names them: summary.json's
/// whole-run fields of the same names.
const FIGURES: [&str; 7] = [
    "final_object_error_m",
    "max_tracking_error_rad",
    "rms_force_error_n",
    "chattering_nm_per_s",
    "peak_torque_nm",
    "max_carry_tip_error_m",
    "chattering_net_nm_per_s",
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
    let sampled = c.rows.iter().any(|r| r.sample.is_some());
    if sampled {
        out.push_str(",sample");
        for n in &c.drawn {
            out.push(',');
            csv_field(&mut out, n);
        }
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
                    out.push(',');
                    write_number(&mut out, x);
                }
                None => {
                    out.push(',');
                    csv_field(&mut out, &v.text);
                }
            }
        }
        if sampled {
            match r.sample {
                Some(k) => {
                    let _ = write!(out, ",{k}");
                }
                None => out.push(','),
            }
            for v in &r.drawn {
                match v.value {
                    Some(x) => {
                        let _ = write!(out, ",{x}");
                    }
                    None => out.push(','),
                }
            }
        }
        let _ = write!(out, ",{},{}", r.seed, r.status.name());
        for f in r.figures() {
            match f {
                Some(v) => {
                    out.push(',');
                    write_number(&mut out, v);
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
    let sampled = c.rows.iter().any(|r| r.sample.is_some());
    if sampled {
        head.push("sample".to_string());
        head.extend(c.drawn.iter().cloned());
    }
    head.extend(
        [
            "seed",
            "status",
            "final err mm",
            "θ err max mrad",
            "F err rms N",
            "chatter N·m/s",
            "peak τ N·m",
            "carry err mm",
            "net chatter N·m/s",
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
            if sampled {
                cells.push(r.sample.map_or("-".to_string(), |k| k.to_string()));
                cells.extend(r.drawn.iter().map(|v| v.text.clone()));
            }
            cells.push(r.seed.to_string());
            cells.push(r.status.name().to_string());
            cells.push(cell(r.final_object_error_m, 1e3, 3));
            cells.push(cell(r.max_tracking_error_rad, 1e3, 3));
            cells.push(cell(r.rms_force_error_n, 1.0, 3));
            cells.push(cell(r.chattering_nm_per_s, 1.0, 1));
            cells.push(cell(r.peak_torque_nm, 1.0, 2));
            cells.push(cell(r.max_carry_tip_error_m, 1e3, 3));
            cells.push(cell(r.chattering_net_nm_per_s, 1.0, 1));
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
    // The status column, after the drawn values and the seed.
    let status = names + 2 + if sampled { 1 + c.drawn.len() } else { 0 };
    let line = |out: &mut String, cells: &[String], reason: &str| {
        for (i, (c, w)) in cells.iter().zip(&widths).enumerate() {
            let pad = w - c.chars().count();
            if i > 0 {
                out.push_str("  ");
            }
            // Names and words left, numbers right.
            if i <= names || i == status {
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
    for s in &c.summary {
        summary_lines(&mut out, s);
    }
    out
}

/// A controller's summary as the table ends with it.
fn summary_lines(out: &mut String, s: &ControllerSummary) {
    let _ = writeln!(
        out,
        "\n{}: {} of {} ok ({:.1} %)",
        s.controller.name(),
        s.ok,
        s.cases,
        100.0 * s.success_rate
    );
    let units = [
        ("final err mm", 1e3, 3),
        ("θ err max mrad", 1e3, 3),
        ("F err rms N", 1.0, 3),
        ("chatter N·m/s", 1.0, 1),
        ("peak τ N·m", 1.0, 2),
        ("carry err mm", 1e3, 3),
        ("net chatter", 1.0, 1),
    ];
    for (f, (label, scale, digits)) in s.figures.iter().zip(units) {
        let cell =
            |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.*}", digits, v * scale));
        let _ = writeln!(
            out,
            "  {label:<15} median {:>10}  worst {:>10}",
            cell(f.median),
            cell(f.worst)
        );
    }
    if let Some(w) = &s.worst {
        let values: Vec<String> = w
            .set
            .iter()
            .chain(&w.drawn)
            .map(|v| format!("{}={}", v.name, v.text))
            .collect();
        let sample = w.sample.map_or(String::new(), |k| format!(", sample {k}"));
        let _ = writeln!(
            out,
            "  worst case {} ({}{sample}, seed {}): {}",
            w.case + 1,
            w.status.name(),
            w.seed,
            values.join(" ")
        );
    }
}

/// compare.svg: [`super::compare_chart`].
pub fn chart(c: &Comparison) -> String {
    super::compare_chart::chart(c)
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
            drawn: Vec::new(),
            units: Default::default(),
            rows: vec![row("it said \"no\", twice")],
            summary: Vec::new(),
        };
        let csv = to_csv(&c);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 2);
        assert_eq!(
            lines[1],
            "pd,1.5,3,error,,,,,,,,\"it said \"\"no\"\", twice\""
        );
        assert!(table(&c).contains("1 cases, 1 not ok"));
    }

    #[test]
    fn the_worst_case_is_the_first_not_ok_else_the_largest_final_error() {
        let ok = |case: usize, error: f64| Row {
            case,
            sample: Some(case as u64),
            status: RowStatus::Ok,
            final_object_error_m: Some(error),
            ..row("")
        };
        let rows = vec![ok(0, 2e-3), ok(1, 5e-3), ok(2, 1e-3), ok(3, 5e-3)];
        let s = &summarize(&rows)[0];
        assert_eq!((s.cases, s.ok, s.success_rate), (4, 4, 1.0));
        assert_eq!(s.worst.as_ref().map(|w| w.case), Some(1));
        let error = &s.figures[0];
        assert_eq!((error.median, error.worst), (Some(3.5e-3), Some(5e-3)));
        // An unmeasured figure is left out, not counted as 0.
        assert_eq!((s.figures[1].cases, s.figures[1].median), (0, None));
        let mut rows = rows;
        rows[2].status = RowStatus::Failed;
        rows[3].status = RowStatus::Error;
        let s = &summarize(&rows)[0];
        assert_eq!((s.ok, s.success_rate), (2, 0.5));
        assert_eq!(s.worst.as_ref().map(|w| w.case), Some(2));
    }
}
