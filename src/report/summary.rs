//! A run's summary: what summary.json holds and `duet run --format json`
//! prints, and the table `duet run` shows. Every figure is located by the
//! source line of its phase's step. The fields: docs/run.md.

use std::fmt::Write as _;

use super::SourceFile;
use crate::lang::diag::Severity;
use crate::lang::units::Dim;
use crate::lang::wording::quantity;
use crate::plan::Plan;
use crate::program::Program;
use crate::program::actual::{Origin, RealPlant};
use crate::program::settings::{Changed, ControllerChoice, SettingValue};
use crate::robot::{LinkId, Robot};
use crate::run::metrics::nan_max;
use crate::run::{Outcome, Status};

/// How a run went: what summary.json holds and `duet run --format json`
/// prints.
#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Summary {
    pub script: String,
    pub status: Status,
    pub controller: ControllerChoice,
    pub seed: u64,
    /// Where the simulated plant differs from what the script believes.
    pub plant: Vec<PlantJson>,
    /// The settings blocks' values the command line changed (what the
    /// planner and the controllers used instead of the script's).
    pub settings: Vec<SettingJson>,
    pub sim_time_s: f64,
    /// The whole command, from reading the script to written outputs; set
    /// by the caller.
    pub wall_time_s: f64,
    pub steps: u64,
    pub final_object: Option<String>,
    pub final_object_error_m: Option<f64>,
    pub final_object_error_rad: Option<f64>,
    pub final_object_pose: Option<PoseJson>,
    /// The run's figures over all its phases, as `duet compare` lists them.
    #[serde(flatten)]
    pub overall: Overall,
    pub phases: Vec<PhaseJson>,
    pub events: Vec<EventJson>,
}

impl super::schema::Output for Summary {
    const NAME: &'static str = "summary";
    const SCHEMA_VERSION: u32 = 1;
}

/// The figures of a whole run, from its phases' figures: the largest
/// tracking error and torque of any phase; the RMS force error and the
/// chattering over the time the run spent in each phase (the RMS over the
/// phases that hold an object). A figure no phase measured is `None`
/// (`null`), never 0.
#[derive(
    Debug,
    Clone,
    Copy,
    Default,
    PartialEq,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[schemars(deny_unknown_fields)]
pub struct Overall {
    pub max_tracking_error_rad: Option<f64>,
    pub rms_force_error_n: Option<f64>,
    pub chattering_nm_per_s: Option<f64>,
    /// The chattering net of the plan: of applied − planned torque.
    pub chattering_net_nm_per_s: Option<f64>,
    pub peak_torque_nm: Option<f64>,
    /// The largest tip error of the phases that carry an object, m.
    pub max_carry_tip_error_m: Option<f64>,
}

impl Overall {
    /// The figures of the phases the run measured until `sim_time`.
    pub fn of(phases: &[PhaseJson], sim_time: f64) -> Overall {
        let mut o = Overall::default();
        let (mut force, mut held, mut variation, mut time) = (0.0, 0.0, 0.0, 0.0);
        let mut net = 0.0;
        // A NaN must show, not vanish behind a max.
        let max = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => Some(nan_max(a, b)),
            (a, b) => a.or(b),
        };
        for p in phases {
            o.max_tracking_error_rad = max(o.max_tracking_error_rad, p.max_tracking_error_rad);
            o.peak_torque_nm = max(o.peak_torque_nm, p.peak_torque_nm);
            if p.carries {
                o.max_carry_tip_error_m = max(o.max_carry_tip_error_m, p.max_tip_error_m);
            }
            let w = (p.end_s.min(sim_time) - p.start_s).max(0.0);
            if let (Some(c), Some(n)) = (p.chattering_nm_per_s, p.chattering_net_nm_per_s) {
                variation += c * w;
                net += n * w;
                time += w;
            }
            if let (Some(e), Some(want)) = (p.rms_force_error_n, p.rms_force_n)
                && want > 0.0
            {
                force += e * e * w;
                held += w;
            }
        }
        if time > 0.0 {
            o.chattering_nm_per_s = Some(variation / time);
            o.chattering_net_nm_per_s = Some(net / time);
        }
        if held > 0.0 {
            o.rms_force_error_n = Some((force / held).sqrt());
        }
        o
    }
}

/// A setting of the real plant whose value differs from what the script
/// believes, and where that value was given.
#[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PlantJson {
    /// Its name, as a script and `--set` write it: `crate.mass`.
    pub setting: String,
    /// The real plant's value, in SI units.
    pub value: f64,
    /// What the script believes, in SI units; `None` for a friction the
    /// object does not declare (each grasp has its own).
    pub believed: Option<f64>,
    /// The SI unit of both: `kg`, `m`, `N·m`, or empty for a plain number.
    pub unit: String,
    /// The time from which the value holds, s (a step); absent: from the
    /// start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_s: Option<f64>,
    /// `script`, `--set` or `sample`.
    pub from: &'static str,
    /// The script's line; `None` for `--set`.
    pub line: Option<usize>,
    /// As it was written: `actual crate.mass 1.5 kg`, `--set crate.mass=1.5kg`.
    pub given: String,
    #[serde(skip)]
    dim: Dim,
    /// What the script believes, in words, when it believes no number.
    #[serde(skip)]
    unbelieved: &'static str,
}

impl PlantJson {
    /// One line of words for the table and the page: `crate.mass 1.5 kg
    /// (the script: 0.5 kg), from --set crate.mass=1.5kg`.
    pub fn describe(&self) -> String {
        let believed = self
            .believed
            .map_or(self.unbelieved.to_string(), |b| quantity(b, self.dim));
        let from = match self.line {
            Some(line) => format!("line {line}: {}", self.given),
            None => self.given.clone(),
        };
        let at = self.at_s.map_or(String::new(), |t| {
            format!(" from {} on", quantity(t, Dim::TIME))
        });
        format!(
            "{} {}{at} (the script: {believed}), from {from}",
            self.setting,
            quantity(self.value, self.dim)
        )
    }
}

/// A value of a settings block, a number in SI units or a word.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum ValueJson {
    Number(f64),
    Word(&'static str),
}

impl From<SettingValue> for ValueJson {
    fn from(v: SettingValue) -> ValueJson {
        match v {
            SettingValue::Number(x) => ValueJson::Number(x),
            SettingValue::Choice(w) => ValueJson::Word(w),
        }
    }
}

/// A setting of a block the command line changed, and what the script
/// gave it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct SettingJson {
    /// As `--set` names it: `vss.surface`.
    pub setting: String,
    /// The value used, in SI units of `unit`, or a choice's word.
    pub value: ValueJson,
    /// The script's value, or the default.
    pub believed: ValueJson,
    /// The SI unit (`Hz`, `s`, `N`), or empty for a plain number or a word.
    pub unit: String,
    /// As it was written: `--set vss.surface=40/s`.
    pub given: String,
    #[serde(skip)]
    dim: Dim,
}

impl SettingJson {
    /// One line of words for the table: `vss.surface 40 Hz (the script:
    /// 20 Hz), from --set vss.surface=40/s`.
    pub fn describe(&self) -> String {
        let words = |v: ValueJson| match v {
            ValueJson::Number(x) => quantity(x, self.dim),
            ValueJson::Word(w) => w.to_string(),
        };
        format!(
            "{} {} (the script: {}), from {}",
            self.setting,
            words(self.value),
            words(self.believed),
            self.given
        )
    }
}

/// The settings blocks' values of `changes` that differ from the script's,
/// each once (its last value, in the place of its first), with the `--set`
/// of `sets` that gave it.
pub fn settings(changes: &[Changed], sets: &[String]) -> Vec<SettingJson> {
    let mut last: Vec<&Changed> = Vec::new();
    for c in changes {
        match last.iter_mut().find(|l| l.name == c.name) {
            Some(l) => *l = c,
            None => last.push(c),
        }
    }
    last.into_iter()
        .filter(|c| c.value != c.believed)
        .map(|c| {
            let dim = match crate::lang::settings::row_of_set_name(&c.name).map(|r| r.kind) {
                Some(crate::lang::settings::SpecKind::Quantity { dim, .. }) => dim,
                _ => Dim::PLAIN,
            };
            SettingJson {
                setting: c.name.clone(),
                value: c.value.into(),
                believed: c.believed.into(),
                unit: dim.si_unit(),
                given: format!("--set {}", sets.get(c.index).map_or("", String::as_str)),
                dim,
            }
        })
        .collect()
}

/// The settings of `real` whose value differs from what the script
/// believes (`RealPlant::differences`), with where each was given: a line
/// of `file`, or the `--set` of `sets` its origin names.
pub fn plant(
    file: &SourceFile,
    program: &Program,
    robot: &Robot,
    real: &RealPlant,
    sets: &[String],
) -> Vec<PlantJson> {
    real.differences(program, robot)
        .into_iter()
        .map(|d| {
            let setting = d.given.actual.setting;
            let dim = crate::lang::actual::spec(setting).map_or(Dim::PLAIN, |s| s.dim);
            let (from, line, given) = match d.given.origin {
                Origin::Sample(n) => ("sample", None, format!("sample {n}")),
                Origin::Script(span) => (
                    "script",
                    Some(file.line(span.start as usize)),
                    file.text.get(span.range()).unwrap_or("").to_string(),
                ),
                Origin::CommandLine(i) => (
                    "--set",
                    None,
                    format!("--set {}", sets.get(i).map_or("", String::as_str)),
                ),
            };
            PlantJson {
                setting: crate::lang::actual::name(setting, program),
                value: d.given.actual.value,
                believed: d.believed,
                unit: dim.si_unit(),
                at_s: d.given.actual.at,
                from,
                line,
                given,
                dim,
                unbelieved: setting.unbelieved(),
            }
        })
        .collect()
}

#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PoseJson {
    pub x_m: f64,
    pub y_m: f64,
    pub angle_rad: f64,
}

#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PhaseJson {
    pub name: &'static str,
    pub line: usize,
    pub start_s: f64,
    pub end_s: f64,
    /// The figures, each `None` (`null`) in a phase the run never measured
    /// (it failed before, or at t = 0).
    pub max_tracking_error_rad: Option<f64>,
    pub rms_tracking_error_rad: Option<f64>,
    pub max_tip_error_m: Option<f64>,
    pub rms_force_error_n: Option<f64>,
    pub rms_force_n: Option<f64>,
    pub chattering_nm_per_s: Option<f64>,
    pub chattering_net_nm_per_s: Option<f64>,
    pub peak_torque_nm: Option<f64>,
    pub peak_torque_ratio: Option<f64>,
    /// The share of the phase's ticks at which each link's |σ| exceeded its
    /// φ, links l1, l2, l3, r1, r2, r3; `None` under a baseline (no σ).
    pub outside_layer: Option<[f64; 6]>,
    /// Whether the phase carries an object.
    #[serde(skip)]
    pub carries: bool,
}

#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct EventJson {
    pub kind: &'static str,
    pub code: &'static str,
    pub severity: Severity,
    pub time_s: f64,
    pub line: usize,
    pub message: String,
}

impl EventJson {
    /// Event `e` of a run of `plan`, made from `file`, as summary.json and
    /// run.mcap give it.
    pub fn of(file: &SourceFile, plan: &Plan, e: &crate::run::Event) -> EventJson {
        let wording = super::run_wording::describe(&e.kind, e.time);
        EventJson {
            kind: e.kind.name(),
            code: super::run_wording::code(&e.kind),
            severity: super::finding::event_severity(&e.kind),
            time_s: e.time,
            line: phase_line(file, plan, e.phase),
            message: wording.message,
        }
    }
}

/// The line of `file` on which phase `phase` of `plan` starts (0 for none).
fn phase_line(file: &SourceFile, plan: &Plan, phase: usize) -> usize {
    plan.phases
        .get(phase)
        .map_or(0, |p| file.line(p.span.start as usize))
}

pub fn summary(
    file: &SourceFile,
    plan: &Plan,
    outcome: &Outcome,
    controller: ControllerChoice,
    seed: u64,
    plant: Vec<PlantJson>,
) -> Summary {
    let line = |phase: usize| phase_line(file, plan, phase);
    let phases = plan
        .phases
        .iter()
        .zip(&outcome.figures)
        .enumerate()
        .map(|(i, (p, f))| {
            // A run that diverged at t = 0 measured nothing.
            let measured = f.ticks > 0 && outcome.sim_time > 0.0;
            let figure = |v: f64| measured.then_some(v);
            PhaseJson {
                name: p.kind.name(),
                line: line(i),
                start_s: p.start,
                end_s: p.end,
                max_tracking_error_rad: figure(f.max_tracking_error_rad),
                rms_tracking_error_rad: figure(f.rms_tracking_error_rad),
                max_tip_error_m: figure(f.max_tip_error_m),
                rms_force_error_n: figure(f.rms_force_error_n),
                rms_force_n: figure(f.rms_force_n),
                chattering_nm_per_s: figure(f.chattering_nm_per_s),
                chattering_net_nm_per_s: figure(f.chattering_net_nm_per_s),
                peak_torque_nm: figure(f.peak_torque_nm),
                peak_torque_ratio: figure(f.peak_torque_ratio),
                outside_layer: (measured && f.layer_ticks > 0).then(|| {
                    let mut shares = [0.0; 6];
                    for (k, l) in LinkId::ALL.into_iter().enumerate() {
                        shares[k] = f.outside_layer[l];
                    }
                    shares
                }),
                carries: p.kind.carries(),
            }
        })
        .collect::<Vec<PhaseJson>>();
    let overall = Overall::of(&phases, outcome.sim_time);
    let events = outcome
        .events
        .iter()
        .map(|e| EventJson::of(file, plan, e))
        .collect();
    let pose = outcome.final_pose.as_ref();
    Summary {
        script: file.name.clone(),
        status: outcome.status,
        controller,
        seed,
        plant,
        settings: Vec::new(),
        sim_time_s: outcome.sim_time,
        wall_time_s: 0.0,
        steps: outcome.steps,
        final_object: pose.map(|p| p.object.clone()),
        final_object_error_m: pose.map(|p| p.error_m),
        final_object_error_rad: pose.map(|p| p.error_rad),
        final_object_pose: pose.map(|p| PoseJson {
            x_m: p.x_m,
            y_m: p.y_m,
            angle_rad: p.angle_rad,
        }),
        overall,
        phases,
        events,
    }
}

/// The table `duet run` prints.
pub fn table(s: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "run of `{}` under {}: {}, {:.3} s simulated",
        s.script,
        s.controller,
        match s.status {
            Status::Ok => "ok",
            Status::Failed => "failed",
        },
        s.sim_time_s
    );
    for p in &s.plant {
        let _ = writeln!(out, "real plant: {}", p.describe());
    }
    for c in &s.settings {
        let _ = writeln!(out, "setting: {}", c.describe());
    }
    let _ = writeln!(
        out,
        "{:>3}  {:<10} {:>4}  {:>7} {:>7}  {:>11} {:>11}  {:>9}  {:>11}  {:>15}  {:>12}",
        "#",
        "phase",
        "line",
        "start",
        "end",
        "θ err max",
        "θ err rms",
        "tip max",
        "F err rms",
        "peak τ (margin)",
        "chatter"
    );
    let _ = writeln!(
        out,
        "{:>3}  {:<10} {:>4}  {:>7} {:>7}  {:>11} {:>11}  {:>9}  {:>11}  {:>15}  {:>12}",
        "", "", "", "s", "s", "mrad", "mrad", "mm", "N (%)", "N·m", "N·m/s"
    );
    for (i, p) in s.phases.iter().enumerate() {
        let force = match (p.rms_force_error_n, p.rms_force_n) {
            (Some(e), Some(want)) if want > 0.0 => {
                format!("{:.3} ({:.1})", e, 100.0 * e / want)
            }
            _ => "-".to_string(),
        };
        let peak = match (p.peak_torque_nm, p.peak_torque_ratio) {
            (Some(peak), Some(ratio)) => format!("{peak:.1} ({:.0} %)", 100.0 * (1.0 - ratio)),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            out,
            "{:>3}  {:<10} {:>4}  {:>7.3} {:>7.3}  {:>11} {:>11}  {:>9}  {:>11}  {:>15}  {:>12}",
            i + 1,
            p.name,
            p.line,
            p.start_s,
            p.end_s,
            figure(p.max_tracking_error_rad, 1e3, 3, "-"),
            figure(p.rms_tracking_error_rad, 1e3, 3, "-"),
            figure(p.max_tip_error_m, 1e3, 3, "-"),
            force,
            peak,
            figure(p.chattering_nm_per_s, 1.0, 1, "-")
        );
    }
    if let (Some(name), Some(e), Some(r), Some(pose)) = (
        &s.final_object,
        s.final_object_error_m,
        s.final_object_error_rad,
        &s.final_object_pose,
    ) {
        let _ = writeln!(
            out,
            "final pose of `{name}`: ({:.4} m, {:.4} m, {:.2}°), {:.3} mm and {:.3}° from the plan",
            pose.x_m,
            pose.y_m,
            pose.angle_rad.to_degrees(),
            e * 1e3,
            r.to_degrees()
        );
    }
    let _ = writeln!(out, "{} events", s.events.len());
    out
}

/// A figure times `scale` with `digits` decimals, or `none` for a figure
/// never measured.
pub fn figure(v: Option<f64>, scale: f64, digits: usize, none: &str) -> String {
    v.map_or_else(|| none.to_string(), |v| format!("{:.digits$}", v * scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phase(start: f64, end: f64, force: f64, chatter: f64) -> PhaseJson {
        PhaseJson {
            name: "p",
            line: 1,
            start_s: start,
            end_s: end,
            max_tracking_error_rad: Some(end),
            rms_tracking_error_rad: Some(0.0),
            max_tip_error_m: Some(0.0),
            rms_force_error_n: Some(force),
            rms_force_n: Some(if force > 0.0 { 10.0 } else { 0.0 }),
            chattering_nm_per_s: Some(chatter),
            chattering_net_nm_per_s: Some(chatter / 2.0),
            peak_torque_nm: Some(start),
            peak_torque_ratio: Some(0.0),
            outside_layer: None,
            carries: true,
        }
    }

    #[test]
    fn the_whole_run_weighs_phases_by_the_time_it_spent_in_them() {
        let phases = [
            phase(0.0, 1.0, 0.0, 10.0),
            phase(1.0, 3.0, 2.0, 40.0),
            phase(3.0, 4.0, 1.0, 99.0),
        ];
        // The run stopped at 3 s: the last phase never ran.
        let o = Overall::of(&phases, 3.0);
        assert_eq!(o.chattering_nm_per_s, Some(30.0));
        assert_eq!(o.chattering_net_nm_per_s, Some(15.0));
        assert_eq!(o.max_carry_tip_error_m, Some(0.0));
        assert_eq!(o.rms_force_error_n, Some(2.0));
        assert_eq!(o.max_tracking_error_rad, Some(4.0));
        assert_eq!(o.peak_torque_nm, Some(3.0));
    }

    #[test]
    fn figures_never_measured_stay_absent() {
        let mut unreached = phase(3.0, 4.0, 1.0, 99.0);
        unreached.max_tracking_error_rad = None;
        unreached.rms_force_error_n = None;
        unreached.chattering_nm_per_s = None;
        unreached.chattering_net_nm_per_s = None;
        unreached.max_tip_error_m = None;
        unreached.peak_torque_nm = None;
        let o = Overall::of(&[unreached.clone()], 0.0);
        assert_eq!(o, Overall::default());
        // Nothing held: no force error, whatever else was measured.
        let o = Overall::of(&[phase(0.0, 1.0, 0.0, 10.0), unreached], 1.0);
        assert_eq!(o.rms_force_error_n, None);
        assert_eq!(o.max_tracking_error_rad, Some(1.0));
        assert_eq!(figure(None, 1e3, 3, "-"), "-");
    }
}
