//! `duet run`: checks and plans the script, runs the plan on the simulated
//! dual arm under the chosen controller, and reports how it went: a table
//! per phase, the final pose, and every event as a diagnostic on the step
//! that was running. `--out DIR` writes `trace.csv`, `run.mcap`,
//! `report.html` (with its figures) and `summary.json`.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use duet::program::settings::ControllerChoice;
use duet::report::html::{Rendered, RunPage};
use duet::report::mcap::{self, Recording};
use duet::report::schema::Versioned;
use duet::report::summary::{Summary, summary, table};
use duet::report::{self, Finding};
use duet::run::trace::{CsvTrace, Row};
use duet::run::{Event, Outcome, Recorder, Status, Trace, config::Choices};

use super::outdir::{Access, OutDir, Pending};
use super::{Context, ExitStatus, Format, output, script, set};

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The script to run; `-` reads standard input.
    pub file: PathBuf,
    /// The controller: the decentralized sliding-mode law or a baseline.
    /// Default: the script's `controller` block, else vss.
    #[arg(long, value_enum)]
    pub controller: Option<ControllerChoice>,
    /// Make the simulated plant differ from what the script believes, as
    /// `sim { actual ... }` does, e.g. `--set crate.mass=1.5kg`, `--set
    /// left.j2.friction=0.5Nm`, `--set "left.j2.disturbance=2Nm at 3s"`; or
    /// change a setting of a block, as the script's block does, e.g. `--set
    /// vss.surface=40/s` (repeatable, after the script's lines, a later
    /// value of a name replacing an earlier one; see docs/run.md).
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
    /// No progress spinner and no table (diagnostics are still printed).
    #[arg(long)]
    pub quiet: bool,
    #[arg(
        long,
        value_name = "DIR",
        help = "Read robot files only from inside this folder (default: the script's folder)"
    )]
    pub root: Option<PathBuf>,
}

/// Exit status of a run that failed while running.
pub const RUN_FAILED: u8 = 3;

pub fn run(ctx: &Context, args: &RunArgs) -> ExitStatus {
    let script = match script::load_in(ctx, &args.file, args.format, args.root.as_deref()) {
        Ok(s) => s,
        Err(status) => return status,
    };
    let mut findings = script.findings();
    let program = match script.program_or_report(ctx, args.format, &findings) {
        Ok(p) => p,
        Err(status) => return status,
    };
    let sets = match set::read(&args.set, program) {
        Ok(a) => a,
        Err(rejected) => return rejected.report(ctx, args.format),
    };
    // The blocks' values of the command line are what the planner and the
    // controllers use.
    let changed = sets.apply(program);
    let program = &changed;
    let planned = report::finding::planned(program, &script.robot, &mut findings);
    if findings.iter().any(Finding::is_error) {
        // Rejected before running: report as `check` and `plan` do.
        return output::emit(ctx, args.format, &script.file, &findings);
    }
    let plan = &planned.plan;
    let choices = Choices {
        controller: args.controller,
        seed: args.seed,
        actual: sets.plant.clone(),
        // trace.csv and run.mcap take the rows as the run goes.
        record: false,
    };
    let setup = duet::run::config::setup(program, plan, &choices);
    // The folder is found writable and taken before the run, not after it.
    let out = match args
        .out
        .as_deref()
        .map(|dir| OutDir::open(dir, Access::Alone, &OUTPUTS))
    {
        Some(Err(e)) => return e.report(),
        Some(Ok(out)) => Some(out),
        None => None,
    };
    let recording = Recording {
        file: &script.file,
        program,
        robot: &script.robot,
        plan,
        config: &setup.coord,
        real: &setup.actual,
    };
    let mut streams = match out.as_ref().map(|out| Streams::start(out, &recording)) {
        Some(Err(e)) => {
            let dir = out.as_ref().map_or(Path::new(""), |o| o.path());
            eprintln!("error: cannot write into `{}`: {e}", dir.display());
            return ExitStatus::Error;
        }
        Some(Ok(s)) => Some(s),
        None => None,
    };
    let progress = super::progress::Progress::start(
        None,
        format!("running {}", script.file.name),
        !args.quiet && args.format == Format::Human,
        ctx.color,
    );
    let recorder = streams.as_mut().map(|s| s as &mut dyn Recorder);
    let ran = duet::run::run_recorded(program, &script.robot, plan, &setup, recorder);
    progress.finish();
    let outcome = match ran {
        Ok(o) => o,
        Err(e) => {
            return output::emit_internal(
                ctx,
                args.format,
                format!("the run could not start: {e}"),
            );
        }
    };
    findings.extend(report::finding::of_run(plan, &outcome.events));
    report::sort(&mut findings);
    let plant = report::summary::plant(
        &script.file,
        program,
        &script.robot,
        &setup.actual,
        &args.set,
    );
    let controller = setup.coord.controller;
    let mut summary = summary(&script.file, plan, &outcome, controller, args.seed, plant);
    summary.settings = report::summary::settings(&sets.settings, &args.set);
    let page = |summary: &Summary, trace: &Trace| {
        duet::report::html::run_page(&RunPage {
            file: &script.file,
            program,
            robot: &script.robot,
            plan,
            summary,
            trace: Some(trace),
            real: &setup.actual,
        })
    };
    let written = out
        .as_ref()
        .zip(streams)
        .map(|(out, streams)| write_outputs(ctx, out, streams, &outcome, &mut summary, page));
    summary.wall_time_s = ctx.started.elapsed().as_secs_f64();
    match args.format {
        Format::Json => {
            let mut out = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut out, &Versioned(&summary));
            let _ = writeln!(out);
        }
        Format::Human => {
            // Warnings and failures go to standard error, the table to
            // standard output.
            set::warn_outside(ctx, &args.set, program, &script.robot, &sets);
            let _ = output::emit(ctx, Format::Human, &script.file, &findings);
            if !args.quiet {
                let _ = std::io::stdout()
                    .lock()
                    .write_all(table(&summary).as_bytes());
            }
        }
    }
    let status = match outcome.status {
        Status::Ok => ExitStatus::Success,
        Status::Failed => ExitStatus::RunFailed,
    };
    match (written, out) {
        (Some(Err(e)), Some(out)) => {
            eprintln!("error: cannot write into `{}`: {e}", out.path().display());
            // The run's own failure is the news; else the files are.
            if status == ExitStatus::RunFailed {
                status
            } else {
                ExitStatus::Error
            }
        }
        _ => status,
    }
}

/// The files `--out` writes (beside report.html's figures).
const OUTPUTS: [&str; 4] = ["trace.csv", mcap::FILE, "report.html", "summary.json"];

/// Rows the report's copy of the trace keeps at most: every tick of a run
/// of up to 16 s at the default 1 ms period, evenly spaced ticks of a
/// longer one (its plots and replay show fewer anyway).
const REPORT_ROWS: usize = 1 << 14;

/// The outputs written as the run goes: trace.csv, run.mcap, and the copy
/// of the trace (of bounded size) the report draws.
struct Streams<'a> {
    csv: CsvTrace<Pending>,
    mcap: mcap::Stream<'a, Pending>,
    copy: Trace,
    /// The first write that failed: nothing more is written, and the run
    /// goes on.
    error: Option<std::io::Error>,
}

impl<'a> Streams<'a> {
    /// Starts trace.csv and run.mcap in `out`.
    fn start(out: &OutDir, rec: &'a Recording<'a>) -> std::io::Result<Streams<'a>> {
        let phases = rec.plan.phases.iter().map(|p| p.kind).collect();
        Ok(Streams {
            csv: CsvTrace::new(out.create("trace.csv")?, phases)?,
            mcap: mcap::Stream::new(rec, out.create(mcap::FILE)?)?,
            copy: Trace::bounded(rec.plan, REPORT_ROWS),
            error: None,
        })
    }
}

impl Recorder for Streams<'_> {
    fn row(&mut self, time: f64, phase: u32, row: &Row, events: &[Event]) {
        self.copy.push(time, phase, *row);
        if self.error.is_none() {
            let written = self.csv.row(time, phase, row);
            let written = written.and_then(|()| self.mcap.row(time, phase, row, events));
            self.error = written.err();
        }
    }
}

/// Finishes trace.csv and run.mcap, then writes report.html and, last,
/// summary.json with the wall time up to then (the page shows the time
/// before it was written).
fn write_outputs(
    ctx: &Context,
    out: &OutDir,
    streams: Streams,
    outcome: &Outcome,
    summary: &mut Summary,
    page: impl FnOnce(&Summary, &Trace) -> Rendered,
) -> std::io::Result<()> {
    let Streams {
        csv,
        mcap,
        copy,
        error,
    } = streams;
    if let Some(e) = error {
        return Err(e);
    }
    csv.finish()?.persist()?;
    mcap.finish(&outcome.events, summary)?.persist()?;
    summary.wall_time_s = ctx.started.elapsed().as_secs_f64();
    out.write_page("report.html", &page(summary, &copy))?;
    summary.wall_time_s = ctx.started.elapsed().as_secs_f64();
    let json =
        serde_json::to_string_pretty(&Versioned(&*summary)).map_err(std::io::Error::other)?;
    out.write_text("summary.json", &(json + "\n"))
}
