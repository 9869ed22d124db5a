//! `duet compare`: runs a script over a grid of controllers × plant values
//! (`--set NAME=V1,V2`) × seeds, in parallel, and prints one row per case;
//! `--out DIR` writes compare.csv, compare.json and compare.svg. `--shard
//! K/N` runs one interleaved slice of the grid as JSON lines, each with the
//! grid's fingerprint (grid.rs), and `--merge DIR...` joins the slices of
//! one grid into the same table and files (merge.rs); `--slurm N` hands
//! them to Slurm (slurm.rs). See docs/compare.md.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use duet::lang::robot_line;
use duet::lang::set::{self as lang_set, Axis, AxisValues};
use duet::plan::Plan;
use duet::program::Program;
use duet::program::actual::{RealPlant, Setting};
use duet::program::settings::ControllerChoice;
use duet::program::uncertainty::Parameter;
use duet::report::compare::{Comparison, Row, Value, chart, summarize, table, to_csv};
use duet::report::schema::Versioned;
use duet::report::{self, Finding};
use duet::run::config::Choices;

use super::grid::{self, Case, Fingerprint, Grid};
use super::outdir::{Access, OutDir};
use super::progress::Progress;
use super::{Context, ExitStatus, Format, output, script, set, slurm};

mod merge;
#[cfg(test)]
mod tests;

#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The script to run; not needed with `--merge`.
    #[arg(required_unless_present = "merge")]
    pub file: Option<PathBuf>,
    /// The controllers to compare, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "vss", value_parser = controller)]
    pub controller: Vec<ControllerChoice>,
    /// A plant value or a block's setting and the values to try, e.g. `--set
    /// crate.mass=0.5kg,1.5kg`, `--set computed_torque.bandwidth=8Hz,16Hz`
    /// (repeatable; the names of `duet run --set`). Every combination runs.
    #[arg(long = "set", value_name = "NAME=V1,V2,...")]
    pub set: Vec<String>,
    /// Run every case with seeds 0 to N−1 of the sensor noise.
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub seeds: u64,
    /// Run every case on N plants drawn uniformly from the script's
    /// `uncertainty` block (or the default set), one row per plant.
    #[arg(long, value_name = "N")]
    pub samples: Option<u64>,
    /// The seed of the plants `--samples` draws (default 0).
    #[arg(long, value_name = "S", requires = "samples")]
    pub seed: Option<u64>,
    /// Write compare.csv, compare.json and compare.svg (or, with `--shard`,
    /// the slice's JSON lines) into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// `json` prints compare.json's content on standard output.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Run only the K-th of N interleaved slices of the grid (cases K−1,
    /// K−1+N, ...) and write its rows as JSON lines.
    #[arg(long, value_name = "K/N", conflicts_with = "merge")]
    pub shard: Option<String>,
    /// Join the JSON lines of shards found in these folders (or files).
    #[arg(long, value_name = "DIR", num_args = 1..)]
    pub merge: Vec<PathBuf>,
    /// Worker threads (default, and 0: one per core; at most 4 per core).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[arg(
        long,
        value_name = "DIR",
        help = "Read robot files only from inside this folder (default: the script's folder)"
    )]
    pub root: Option<PathBuf>,
    #[command(flatten)]
    pub slurm: slurm::SlurmArgs,
}

/// `vss`, `pd` or `computed_torque` (`computed-torque` too), spaces around
/// it allowed.
fn controller(text: &str) -> Result<ControllerChoice, String> {
    let text = text.trim();
    <ControllerChoice as clap::ValueEnum>::from_str(text, false)
        .map_err(|_| format!("`{text}` is not a controller: use vss, pd or computed_torque"))
}

/// The values of a case's axes of settings blocks: which plan it runs.
fn settings_key(axes: &[Axis], case: &Case) -> Vec<usize> {
    axes.iter()
        .zip(&case.values)
        .filter(|(a, _)| a.is_settings())
        .map(|(_, &i)| i)
        .collect()
}

/// The program and plan of one combination of the blocks' values, or why
/// it cannot run (the first error of its plan).
struct PlanOf {
    key: Vec<usize>,
    plan: Result<(Program, Plan), String>,
}

/// The plans of the combinations of the blocks' values `mine` runs; the
/// script's own plan (`nominal`) when no axis is a block's.
fn plans(
    mine: &[Case],
    axes: &[Axis],
    program: &Program,
    robot: &duet::robot::Robot,
    nominal: Plan,
    file: &report::SourceFile,
) -> Vec<PlanOf> {
    let mut keys: Vec<Vec<usize>> = Vec::new();
    for c in mine {
        let k = settings_key(axes, c);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    if keys.iter().all(Vec::is_empty) {
        return vec![PlanOf {
            key: Vec::new(),
            plan: Ok((program.clone(), nominal)),
        }];
    }
    keys.into_iter()
        .map(|key| {
            let changes: Vec<_> = axes
                .iter()
                .enumerate()
                .filter(|(_, a)| a.is_settings())
                .zip(&key)
                .filter_map(|((index, a), &i)| a.changed(i, index))
                .collect();
            let changed = lang_set::changed(program, &changes);
            let planned = duet::plan::plan(&changed, robot);
            let findings = report::finding::of_plan(&changed, &planned.issues);
            let json = report::to_json(file, &findings);
            let plan = match json
                .diagnostics
                .iter()
                .find(|d| d.severity == duet::lang::diag::Severity::Error)
            {
                Some(d) => Err(format!(
                    "the plan has errors: {} (line {}): {}",
                    d.code,
                    d.line.unwrap_or(0),
                    d.message
                )),
                None => Ok((changed, planned.plan)),
            };
            PlanOf { key, plan }
        })
        .collect()
}

fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`--shard {text}` needs K/N with 1 ≤ K ≤ N, e.g. `--shard 2/8`");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

pub fn run(ctx: &Context, args: &CompareArgs) -> ExitStatus {
    if !args.merge.is_empty() {
        return merge::merge(ctx, args);
    }
    let Some(file) = &args.file else {
        eprintln!("error: `duet compare` needs a script, or `--merge DIR...`");
        return ExitStatus::Usage;
    };
    let script = match script::load_in(ctx, file, args.format, args.root.as_deref()) {
        Ok(s) => s,
        Err(status) => return status,
    };
    let mut findings = script.findings();
    let program = match script.program_or_report(ctx, args.format, &findings) {
        Ok(p) => p,
        Err(status) => return status,
    };
    let axes = match set::read_axes(&args.set, program) {
        Ok(a) => a,
        Err(rejected) => return rejected.report(ctx, args.format),
    };
    let shard = match args.shard.as_deref().map(parse_shard).transpose() {
        Ok(s) => s,
        Err(message) => return usage(&message, None),
    };
    if args.seeds == 0 {
        return usage("`--seeds` must be at least 1", None);
    }
    let jobs = match threads(args.jobs) {
        Ok(n) => n,
        Err(message) => return usage(&message, Some("`--jobs 0` runs one thread per core")),
    };
    let planned = report::finding::planned(program, &script.robot, &mut findings);
    if findings.iter().any(Finding::is_error) {
        return output::emit(ctx, args.format, &script.file, &findings);
    }
    let mut controllers: Vec<ControllerChoice> = Vec::new();
    for c in &args.controller {
        let c = *c;
        if !controllers.contains(&c) {
            controllers.push(c);
        }
    }
    if args.samples == Some(0) {
        return usage("`--samples` must be at least 1", None);
    }
    let draw_seed = args.seed.unwrap_or(0);
    let drawn_names = match drawn(args.samples, draw_seed, program, &script.robot, &axes) {
        Ok(names) => names,
        Err(status) => return status,
    };
    let grid = Grid {
        controllers: &controllers,
        axes: &axes,
        samples: args.samples,
        seeds: args.seeds,
    };
    // The command holds the rows of its slice, or (unsharded, merged, or
    // submitted to Slurm with its merge) of the whole grid.
    let slices = shard.map_or(1, |(_, n)| n as u64);
    let of = match grid.size(slices) {
        Ok(n) => n,
        Err(e) => {
            return usage(
                &e.to_string(),
                Some("fewer values, or more slices with `--shard K/N`"),
            );
        }
    };
    if args.seeds > 1 && !noisy(program, &axes, args.samples.is_some()) {
        eprintln!(
            "warning: `--seeds {}` runs each case once per seed of the sensor noise, but no \
             sensor of this grid has noise: the rows of the seeds will be identical\n  \
             help: give the sensors noise (`--set sensor.force.noise=0.5N`), or leave out \
             `--seeds`",
            args.seeds
        );
    }
    if let Some(slices) = args.slurm.slurm {
        return slurm::submit(&submission(args, slices), of as usize);
    }
    // The folder is found writable and taken before the runs. The shards
    // of a sweep share theirs.
    let access = if shard.is_some() {
        Access::Shared
    } else {
        Access::Alone
    };
    let out = match open_out(args, access) {
        Ok(out) => out,
        Err(status) => return status,
    };
    let (first, step) = shard.map_or((0, 1), |(k, n)| (k as u64 - 1, n));
    let mine: Vec<Case> = (first..of).step_by(step).map(|i| grid.case(i)).collect();
    // Each combination of the blocks' values has its own program and plan.
    let plans = plans(
        &mine,
        &axes,
        program,
        &script.robot,
        planned.plan,
        &script.file,
    );
    let progress = Progress::start(
        Some(mine.len() as u64),
        format!("comparing {}", script.file.name),
        !args.quiet && args.format == Format::Human,
        ctx.color,
    );
    let cases = Cases {
        script: &script,
        program,
        axes: &axes,
        plans: &plans,
        draw_seed,
        drawn_names: &drawn_names,
        of: of as usize,
    };
    let one = |case: &Case| -> Row {
        let row = one_case(&cases, case);
        progress.inc();
        row
    };
    let rows: Vec<Row> = match rayon::ThreadPoolBuilder::new().num_threads(jobs).build() {
        Ok(pool) => pool.install(|| mine.par_iter().map(one).collect()),
        Err(e) => {
            eprintln!("error: cannot start {jobs} threads: {e}");
            return ExitStatus::Error;
        }
    };
    progress.finish();
    let comparison = Comparison {
        script: script.file.name.clone(),
        names: axes.iter().map(|a| a.name.clone()).collect(),
        drawn: drawn_names.clone(),
        units: units(program, &script.robot, &axes, args.samples.is_some()),
        summary: Vec::new(),
        rows,
    };
    if let Some((k, n)) = shard {
        let print = Fingerprint {
            script: script.file.name.clone(),
            script_hash: grid::hash(script.file.text.as_bytes()),
            robot_hash: robot_hash(file, args.root.as_deref(), program),
            duet: env!("CARGO_PKG_VERSION").to_string(),
            controllers: controllers.iter().map(|c| c.name().to_string()).collect(),
            axes: axes
                .iter()
                .map(|a| (a.name.clone(), a.texts.clone()))
                .collect(),
            samples: args.samples.map(|n| (n, draw_seed)),
            seeds: args.seeds,
            slices: n as u64,
            cases: of,
        };
        return write_shard(&comparison, &print, out.as_ref(), k, n);
    }
    finish(ctx, args, out.as_ref(), comparison)
}

/// `v` to four significant digits, as the table shows a drawn value.
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// With `--samples`, the names of the settings each sample draws (in the
/// order of its columns), or the refusal of a `--set` of one of them.
fn drawn(
    samples: Option<u64>,
    draw_seed: u64,
    program: &Program,
    robot: &duet::robot::Robot,
    axes: &[Axis],
) -> Result<Vec<String>, ExitStatus> {
    if samples.is_none() {
        return Ok(Vec::new());
    }
    if let Some(a) = axes.iter().find(|a| drawn_twice(a, program, robot)) {
        return Err(usage(
            &format!(
                "`--set {}` gives a value that `--samples` draws from the script's \
                 uncertainty set",
                a.name
            ),
            Some("vary it in one of them: leave out the `--set`, or its range in `uncertainty`"),
        ));
    }
    Ok(program
        .uncertainty
        .sample(draw_seed, 0, robot)
        .iter()
        .map(|g| duet::lang::actual::name(g.actual.setting, program))
        .collect())
}

/// The SI unit of each plant setting of the axes and of the drawn ones,
/// by name, for the chart.
fn units(
    program: &Program,
    robot: &duet::robot::Robot,
    axes: &[Axis],
    sampled: bool,
) -> std::collections::BTreeMap<String, String> {
    let drawn = if sampled {
        program.uncertainty.sample(0, 0, robot)
    } else {
        Vec::new()
    };
    let settings = axes
        .iter()
        .filter_map(|a| match &a.values {
            AxisValues::Plant { setting, .. } => Some(*setting),
            AxisValues::Settings { .. } => None,
        })
        .chain(drawn.iter().map(|g| g.actual.setting));
    settings
        .filter_map(|s| {
            let unit = duet::lang::actual::spec(s)?.dim.si_unit();
            Some((duet::lang::actual::name(s, program), unit))
        })
        .collect()
}

/// Whether the plant axis `a` gives a setting that a sample of the
/// uncertainty set gives too (a link's own mass wins over the scale, so
/// the two cannot both vary the links).
fn drawn_twice(a: &Axis, program: &Program, robot: &duet::robot::Robot) -> bool {
    let AxisValues::Plant { setting, .. } = &a.values else {
        return false;
    };
    let drawn: Vec<Setting> = program
        .uncertainty
        .sample(0, 0, robot)
        .iter()
        .map(|g| g.actual.setting)
        .collect();
    let links = |s: &Setting| matches!(s, Setting::LinkMass { .. } | Setting::LinkMassScale);
    drawn.contains(setting) || (links(setting) && drawn.iter().any(links))
}

/// What every case of a sweep shares.
struct Cases<'a> {
    script: &'a script::Script,
    /// The script's program, whose uncertainty set the samples are drawn from.
    program: &'a Program,
    axes: &'a [Axis],
    plans: &'a [PlanOf],
    /// `--seed` of `--samples`.
    draw_seed: u64,
    /// The names of the drawn settings.
    drawn_names: &'a [String],
    /// Cases in the whole grid.
    of: usize,
}

/// One case run, and its row.
fn one_case(cases: &Cases, case: &Case) -> Row {
    let Cases {
        script,
        program,
        axes,
        plans,
        draw_seed,
        drawn_names,
        of,
    } = *cases;
    let index = case.index as usize;
    let values: Vec<Value> = axes
        .iter()
        .zip(&case.values)
        .map(|(a, &i)| Value {
            name: a.name.clone(),
            text: a.text(i).to_string(),
            value: a.si(i),
        })
        .collect();
    // The plant drawn for the case, given before the `--set` values.
    let draws = case.sample.map_or(Vec::new(), |k| {
        program.uncertainty.sample(draw_seed, k, &script.robot)
    });
    let drawn: Vec<Value> = draws
        .iter()
        .zip(drawn_names)
        .map(|(g, name)| Value {
            name: name.clone(),
            text: significant(g.actual.value),
            value: Some(g.actual.value),
        })
        .collect();
    let sampled = |row: Row| Row {
        sample: case.sample,
        drawn: drawn.clone(),
        ..row
    };
    let (program, plan) = match plans.iter().find(|p| p.key == settings_key(axes, case)) {
        Some(PlanOf {
            plan: Ok((program, plan)),
            ..
        }) => (program, plan),
        Some(PlanOf {
            plan: Err(reason), ..
        }) => {
            let reason = reason.clone();
            return sampled(Row::error(
                index,
                of,
                case.controller,
                values,
                case.seed,
                reason,
            ));
        }
        None => unreachable!("every case's settings were planned"),
    };
    let choices = Choices {
        controller: Some(case.controller),
        seed: case.seed,
        actual: draws
            .iter()
            .copied()
            .chain(
                axes.iter()
                    .zip(&case.values)
                    .enumerate()
                    .filter_map(|(index, (a, &i))| a.given(i, index)),
            )
            .collect(),
        record: false,
    };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let setup = duet::run::config::setup(program, plan, &choices);
        duet::run::run(program, &script.robot, plan, &setup).map(|o| (o, setup))
    }));
    let row = match result {
        Ok(Ok((outcome, setup))) => {
            let sets: Vec<String> = values
                .iter()
                .map(|v| format!("{}={}", v.name, v.text))
                .collect();
            let plant =
                report::summary::plant(&script.file, program, &script.robot, &setup.actual, &sets);
            let s = report::summary::summary(
                &script.file,
                plan,
                &outcome,
                setup.coord.controller,
                case.seed,
                plant,
            );
            Row::of_summary(index, of, values, &s)
        }
        Ok(Err(e)) => Row::error(
            index,
            of,
            case.controller,
            values,
            case.seed,
            format!("the run could not start: {e}"),
        ),
        Err(_) => Row::error(
            index,
            of,
            case.controller,
            values,
            case.seed,
            "duet stopped on an unexpected condition (a bug in duet)".into(),
        ),
    };
    sampled(row)
}

/// A command-line error (exit 2), with its help.
fn usage(message: &str, help: Option<&str>) -> ExitStatus {
    eprintln!("error: {message}");
    if let Some(help) = help {
        eprintln!("  help: {help}");
    }
    ExitStatus::Usage
}

/// `--jobs`: 0 or absent is one thread per core; more than 4 per core is
/// refused (a typo, not a plan: each thread runs a whole simulation).
fn threads(jobs: Option<usize>) -> Result<usize, String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match jobs {
        None | Some(0) => Ok(cores),
        Some(n) if n > 4 * cores => Err(format!(
            "`--jobs {n}` asks for more than 4 threads per core: this machine has {cores} \
             (at most `--jobs {}`)",
            4 * cores
        )),
        Some(n) => Ok(n),
    }
}

/// Whether a case of the grid can read sensor noise (so that its seeds
/// differ): the script's real plant, a value of an axis, or (`sampled`)
/// the uncertainty set gives a force sensor or the joint encoders noise.
fn noisy(program: &Program, axes: &[Axis], sampled: bool) -> bool {
    let of_plant = |setting: Setting| {
        axes.iter().find_map(|a| match &a.values {
            AxisValues::Plant { setting: s, values } if *s == setting => {
                Some(values.iter().any(|(v, _)| *v > 0.0))
            }
            _ => None,
        })
    };
    let real = RealPlant::of_script(program);
    // What the force sensors believe, over every value of a block's axis.
    let mut believed = vec![program.settings.force.noise];
    for (index, a) in axes.iter().enumerate() {
        for i in 0..a.len() {
            if let Some(c) = a.changed(i, index) {
                believed.push(lang_set::changed(program, &[c]).settings.force.noise);
            }
        }
    }
    let force = of_plant(Setting::ForceNoise)
        .unwrap_or_else(|| believed.iter().any(|&b| real.force_noise(b) > 0.0));
    let joint = of_plant(Setting::JointNoise).unwrap_or(real.joint_noise() > 0.0);
    let drawn = sampled
        && program.uncertainty.ranges.iter().any(|r| {
            let noise = [Setting::ForceNoise, Setting::JointNoise].map(Parameter::Setting);
            noise.contains(&r.parameter) && r.hi > 0.0
        });
    force || joint || drawn
}

/// [`grid::hash`] of the robot file of the script's `robot` line, as
/// `duet compare` read it; `built-in` without one.
fn robot_hash(file: &Path, root: Option<&Path>, program: &Program) -> String {
    let Some((path, _)) = &program.robot else {
        return "built-in".to_string();
    };
    let (dir, _) = robot_line::folders(file, root);
    match std::fs::read(dir.join(path)) {
        Ok(bytes) => grid::hash(&bytes),
        Err(e) => format!("unreadable: {e}"),
    }
}

/// What `--slurm` submits: the places and the options every slice repeats.
fn submission(args: &CompareArgs, slices: usize) -> slurm::Submission {
    slurm::Submission {
        file: args.file.clone().unwrap_or_else(|| PathBuf::from("-")),
        out: args.out.clone().unwrap_or_else(|| PathBuf::from(".")),
        grid: grid_words(args),
        slices,
        extra: args.slurm.slurm_arg.clone(),
        dry_run: args.slurm.slurm_dry_run,
        format: args.format,
    }
}

/// The options of `args` that make the grid, which every slice must be
/// given the same. Every field is named, so that a new option of `duet
/// compare` cannot be left out of the slices unnoticed: it must be placed
/// here, on the grid or off it.
fn grid_words(args: &CompareArgs) -> Vec<String> {
    let CompareArgs {
        file: _,
        controller,
        set,
        seeds,
        samples,
        seed,
        out: _,
        format: _,
        shard: _,
        merge: _,
        jobs: _,
        quiet: _,
        root,
        slurm: _,
    } = args;
    let mut words = vec![
        "--controller".to_string(),
        controller
            .iter()
            .map(|c| c.name())
            .collect::<Vec<_>>()
            .join(","),
    ];
    for s in set {
        words.push("--set".into());
        words.push(s.clone());
    }
    words.push("--seeds".into());
    words.push(seeds.to_string());
    if let Some(n) = samples {
        words.push("--samples".into());
        words.push(n.to_string());
        words.push("--seed".into());
        words.push(seed.unwrap_or(0).to_string());
    }
    if let Some(root) = root {
        // The nodes read the robot file from the same folder.
        words.push("--root".into());
        let absolute = std::path::absolute(root).unwrap_or_else(|_| root.clone());
        words.push(absolute.display().to_string());
    }
    words
}

/// A shard's rows, one JSON object a line, each with the grid's
/// fingerprint.
fn write_shard(
    c: &Comparison,
    print: &Fingerprint,
    out: Option<&OutDir>,
    k: usize,
    n: usize,
) -> ExitStatus {
    let mut text = String::new();
    for r in &c.rows {
        let line = serde_json::json!({
            "script": c.script,
            "names": c.names,
            "drawn": c.drawn,
            "grid": print,
            "row": r,
        });
        text.push_str(&line.to_string());
        text.push('\n');
    }
    let result = match out {
        Some(out) => out.write_text(&format!("shard-{k}-of-{n}.jsonl"), &text),
        None => std::io::stdout().lock().write_all(text.as_bytes()),
    };
    match result {
        Ok(()) => ExitStatus::Success,
        Err(e) => {
            eprintln!("error: cannot write the shard: {e}");
            ExitStatus::Error
        }
    }
}

/// Takes `--out`'s folder, if given, found writable.
pub(super) fn open_out(args: &CompareArgs, access: Access) -> Result<Option<OutDir>, ExitStatus> {
    args.out
        .as_deref()
        .map(|dir| OutDir::open(dir, access, &OUTPUTS).map_err(|e| e.report()))
        .transpose()
}

/// The files `--out` writes (without `--shard`).
const OUTPUTS: [&str; 3] = ["compare.csv", "compare.json", "compare.svg"];

/// Writes the files, then prints the table (or the JSON); a Monte Carlo
/// sweep's with each controller's summary.
pub(super) fn finish(
    _ctx: &Context,
    args: &CompareArgs,
    out: Option<&OutDir>,
    mut c: Comparison,
) -> ExitStatus {
    if c.rows.iter().any(|r| r.sample.is_some()) {
        c.summary = summarize(&c.rows);
    }
    let c = &c;
    let written = out.map(|out| {
        let json = serde_json::to_string_pretty(&Versioned(c)).unwrap_or_default() + "\n";
        out.write_text("compare.csv", &to_csv(c))
            .and_then(|_| out.write_text("compare.json", &json))
            .and_then(|_| out.write_text("compare.svg", &chart(c)))
            .map_err(|e| (out.path(), e))
    });
    match args.format {
        Format::Json => {
            let mut out = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut out, &Versioned(c));
            let _ = writeln!(out);
        }
        Format::Human => {
            let _ = std::io::stdout().lock().write_all(table(c).as_bytes());
        }
    }
    if let Some(Err((dir, e))) = written {
        eprintln!("error: cannot write into `{}`: {e}", dir.display());
        return ExitStatus::Error;
    }
    // A failed case is a result, not an error of the command.
    ExitStatus::Success
}
