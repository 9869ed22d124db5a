//! `duet run`: checks and plans the script, runs the plan on the simulated
//! dual arm under the chosen controller, and reports how it went: a table
//! per phase, the final pose, and every event as a diagnostic on the step
//! that was running. `--out DIR` writes `trace.csv` and `summary.json`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use duet::coord::ControllerKind;
use duet::plan::Plan;
use duet::report::{self, Finding, SourceFile};
use duet::run::{Outcome, Status, config::Choices};

use super::{Context, ExitStatus, Format, output, script, set};

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerArg {
    Vss,
    Pd,
    ComputedTorque,
}

impl From<ControllerArg> for ControllerKind {
    fn from(c: ControllerArg) -> ControllerKind {
        match c {
            ControllerArg::Vss => ControllerKind::Vss,
            ControllerArg::Pd => ControllerKind::Pd,
            ControllerArg::ComputedTorque => ControllerKind::ComputedTorque,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The script to run; `-` reads standard input.
    pub file: PathBuf,
    /// The controller: the decentralized sliding-mode law or a baseline.
    /// Default: the script's `controller` block, else vss.
    #[arg(long, value_enum)]
    pub controller: Option<ControllerArg>,
    /// Make the simulated plant differ from what the script believes, e.g.
    /// `--set crate.mass=1.5kg`, `--set left.m2=3.6kg`, `--set crate.friction=0.3`
    /// (repeatable; see docs/run.md).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Write trace.csv and summary.json into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// `json` prints summary.json's content on standard output.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Exit status of a run that failed while running.
pub const RUN_FAILED: u8 = 3;

pub fn run(ctx: &Context, args: &RunArgs) -> ExitStatus {
    let started = Instant::now();
    let script = match script::load(ctx, &args.file, args.format) {
        Ok(s) => s,
        Err(status) => return status,
    };
    let mut findings = script.findings();
    let Some(program) = &script.checked.program else {
        return output::emit_with(
            ctx,
            args.format,
            &script.file,
            &findings,
            &script.robot_json,
        );
    };
    let actual = match set::parse_all(&args.set, program) {
        Ok(a) => a,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitStatus::Usage;
        }
    };
    let planned = duet::plan::plan(program, &script.robot);
    findings.extend(report::finding::of_plan(program, &planned.issues));
    report::sort(&mut findings);
    if findings.iter().any(Finding::is_error) {
        // Rejected before running: report as `check` and `plan` do.
        return output::emit(ctx, args.format, &script.file, &findings);
    }
    let plan = &planned.plan;
    let choices = Choices {
        controller: args.controller.map(ControllerKind::from),
        seed: args.seed,
        actual,
        record: args.out.is_some(),
    };
    let setup = duet::run::config::setup(program, plan, &script.robot, &choices);
    let outcome = match duet::run::run(program, &script.robot, plan, &setup) {
        Ok(o) => o,
        Err(e) => {
            return output::emit_internal(ctx, args.format, format!("the run could not start: {e}"));
        }
    };
    findings.extend(report::finding::of_run(plan, &outcome.events));
    report::sort(&mut findings);
    let controller = setup.coord.controller.name();
    let mut summary = summary(&script.file, plan, &outcome, controller, args.seed, started);
    if let Some(dir) = &args.out {
        summary.wall_time_s = started.elapsed().as_secs_f64();
        if let Err(e) = write_outputs(dir, &outcome, &summary) {
            eprintln!("error: cannot write into `{}`: {e}", dir.display());
            return ExitStatus::Failure;
        }
    }
    summary.wall_time_s = started.elapsed().as_secs_f64();
    match args.format {
        Format::Json => {
            let mut out = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut out, &summary);
            let _ = writeln!(out);
        }
        Format::Human => {
            // Warnings and failures go to standard error, the table to
            // standard output.
            let _ = output::emit(ctx, Format::Human, &script.file, &findings);
            let _ = std::io::stdout()
                .lock()
                .write_all(table(&summary).as_bytes());
        }
    }
    match outcome.status {
        Status::Ok => ExitStatus::Success,
        Status::Failed => ExitStatus::RunFailed,
    }
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct Summary {
    pub script: String,
    pub status: Status,
    pub controller: &'static str,
    pub seed: u64,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub steps: u64,
    pub final_object: Option<String>,
    pub final_object_error_m: Option<f64>,
    pub final_object_error_rad: Option<f64>,
    pub final_object_pose: Option<PoseJson>,
    pub phases: Vec<PhaseJson>,
    pub events: Vec<EventJson>,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct PoseJson {
    pub x_m: f64,
    pub y_m: f64,
    pub angle_rad: f64,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct PhaseJson {
    pub name: &'static str,
    pub line: usize,
    pub start_s: f64,
    pub end_s: f64,
    pub max_tracking_error_rad: f64,
    pub rms_tracking_error_rad: f64,
    pub max_tip_error_m: f64,
    pub rms_force_error_n: f64,
    pub rms_force_n: f64,
    pub chattering_nm_per_s: f64,
    pub peak_torque_nm: f64,
    pub peak_torque_ratio: f64,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct EventJson {
    pub kind: &'static str,
    pub code: &'static str,
    pub severity: &'static str,
    pub time_s: f64,
    pub line: usize,
    pub message: String,
}

pub fn summary(
    file: &SourceFile,
    plan: &Plan,
    outcome: &Outcome,
    controller: &'static str,
    seed: u64,
    started: Instant,
) -> Summary {
    let line = |phase: usize| {
        plan.phases
            .get(phase)
            .map_or(0, |p| file.line(p.span.start as usize))
    };
    let phases = plan
        .phases
        .iter()
        .zip(&outcome.figures)
        .enumerate()
        .map(|(i, (p, f))| PhaseJson {
            name: p.name,
            line: line(i),
            start_s: p.start,
            end_s: p.end,
            max_tracking_error_rad: f.max_tracking_error_rad,
            rms_tracking_error_rad: f.rms_tracking_error_rad,
            max_tip_error_m: f.max_tip_error_m,
            rms_force_error_n: f.rms_force_error_n,
            rms_force_n: f.rms_force_n,
            chattering_nm_per_s: f.chattering_nm_per_s,
            peak_torque_nm: f.peak_torque_nm,
            peak_torque_ratio: f.peak_torque_ratio,
        })
        .collect();
    let events = outcome
        .events
        .iter()
        .map(|e| {
            let wording = duet::report::run_wording::describe(&e.kind, e.time);
            EventJson {
                kind: e.kind.name(),
                code: duet::report::run_wording::code(&e.kind),
                severity: if e.kind.is_failure() {
                    "error"
                } else {
                    "warning"
                },
                time_s: e.time,
                line: line(e.phase),
                message: wording.message,
            }
        })
        .collect();
    let pose = outcome.final_pose.as_ref();
    Summary {
        script: file.name.clone(),
        status: outcome.status,
        controller,
        seed,
        sim_time_s: outcome.sim_time,
        wall_time_s: started.elapsed().as_secs_f64(),
        steps: outcome.steps,
        final_object: pose.map(|p| p.object.clone()),
        final_object_error_m: pose.map(|p| p.error_m),
        final_object_error_rad: pose.map(|p| p.error_rad),
        final_object_pose: pose.map(|p| PoseJson {
            x_m: p.x_m,
            y_m: p.y_m,
            angle_rad: p.angle_rad,
        }),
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
        let force = if p.rms_force_n > 0.0 {
            format!(
                "{:.3} ({:.1})",
                p.rms_force_error_n,
                100.0 * p.rms_force_error_n / p.rms_force_n
            )
        } else {
            "-".to_string()
        };
        let _ = writeln!(
            out,
            "{:>3}  {:<10} {:>4}  {:>7.3} {:>7.3}  {:>11.3} {:>11.3}  {:>9.3}  {:>11}  {:>15}  {:>12.1}",
            i + 1,
            p.name,
            p.line,
            p.start_s,
            p.end_s,
            p.max_tracking_error_rad * 1e3,
            p.rms_tracking_error_rad * 1e3,
            p.max_tip_error_m * 1e3,
            force,
            format!(
                "{:.1} ({:.0} %)",
                p.peak_torque_nm,
                100.0 * (1.0 - p.peak_torque_ratio)
            ),
            p.chattering_nm_per_s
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

/// Writes `text` to `path` whole or not at all: a temporary file in the same
/// folder, then a rename.
fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

fn write_outputs(dir: &Path, outcome: &Outcome, summary: &Summary) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    if let Some(trace) = &outcome.trace {
        write_atomic(&dir.join("trace.csv"), &trace.to_csv())?;
    }
    let json = serde_json::to_string_pretty(summary).map_err(std::io::Error::other)?;
    write_atomic(&dir.join("summary.json"), &(json + "\n"))
}
