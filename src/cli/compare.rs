//! `duet compare`: runs a script over a grid of controllers × plant values
//! (`--set NAME=V1,V2`) × seeds, in parallel, and prints one row per case;
//! `--out DIR` writes compare.csv, compare.json and compare.svg. `--shard
//! K/N` runs one interleaved slice of the grid as JSON lines, and `--merge
//! DIR...` joins the slices into the same table and files; `--slurm N`
//! hands them to Slurm (slurm.rs). See docs/compare.md.

use std::io::Write as _;
use std::path::PathBuf;

use rayon::prelude::*;

use duet::lang::set::{self as lang_set, Axis};
use duet::plan::Plan;
use duet::program::Program;
use duet::program::settings::ControllerChoice;
use duet::report::compare::{Comparison, Row, Value, chart, table, to_csv};
use duet::report::{self, Finding};
use duet::run::config::Choices;

use super::outdir::{Access, OutDir};
use super::progress::Progress;
use super::{Context, ExitStatus, Format, output, script, set, slurm};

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
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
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

/// One case of the grid.
struct Case {
    index: usize,
    controller: ControllerChoice,
    values: Vec<usize>,
    seed: u64,
}

/// The grid in its fixed order: controller, then each `--set` in the order
/// given (the last varying fastest), then seed.
fn grid(controllers: &[ControllerChoice], axes: &[Axis], seeds: u64) -> Vec<Case> {
    let mut combos: Vec<Vec<usize>> = vec![Vec::new()];
    for a in axes {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                (0..a.len()).map(move |i| {
                    let mut c = c.clone();
                    c.push(i);
                    c
                })
            })
            .collect();
    }
    let mut cases = Vec::new();
    for &controller in controllers {
        for c in &combos {
            for seed in 0..seeds {
                cases.push(Case {
                    index: cases.len(),
                    controller,
                    values: c.clone(),
                    seed,
                });
            }
        }
    }
    cases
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
    mine: &[&Case],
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
        return merge(ctx, args);
    }
    let Some(file) = &args.file else {
        eprintln!("error: `duet compare` needs a script, or `--merge DIR...`");
        return ExitStatus::Usage;
    };
    let script = match script::load(ctx, file, args.format) {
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
        Err(message) => {
            eprintln!("error: {message}");
            return ExitStatus::Usage;
        }
    };
    if args.seeds == 0 {
        eprintln!("error: `--seeds` must be at least 1");
        return ExitStatus::Usage;
    }
    let planned = duet::plan::plan(program, &script.robot);
    findings.extend(report::finding::of_plan(program, &planned.issues));
    report::sort(&mut findings);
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
    let cases = grid(&controllers, &axes, args.seeds);
    let of = cases.len();
    if args.slurm.slurm.is_some() {
        return slurm::submit(args, of);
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
    let mine: Vec<&Case> = cases
        .iter()
        .filter(|c| shard.is_none_or(|(k, n)| c.index % n == k - 1))
        .collect();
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
    let one = |case: &Case| -> Row {
        let values: Vec<Value> = axes
            .iter()
            .zip(&case.values)
            .map(|(a, &i)| Value {
                name: a.name.clone(),
                text: a.text(i).to_string(),
                value: a.si(i),
            })
            .collect();
        let (program, plan) = match plans.iter().find(|p| p.key == settings_key(&axes, case)) {
            Some(PlanOf {
                plan: Ok((program, plan)),
                ..
            }) => (program, plan),
            Some(PlanOf {
                plan: Err(reason), ..
            }) => {
                progress.inc();
                let reason = reason.clone();
                return Row::error(case.index, of, case.controller, values, case.seed, reason);
            }
            None => unreachable!("every case's settings were planned"),
        };
        let choices = Choices {
            controller: Some(case.controller),
            seed: case.seed,
            actual: axes
                .iter()
                .zip(&case.values)
                .enumerate()
                .filter_map(|(index, (a, &i))| a.given(i, index))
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
                let plant = report::summary::plant(
                    &script.file,
                    program,
                    &script.robot,
                    &setup.actual,
                    &sets,
                );
                let s = report::summary::summary(
                    &script.file,
                    plan,
                    &outcome,
                    setup.coord.controller,
                    case.seed,
                    plant,
                );
                Row::of_summary(case.index, of, values, &s)
            }
            Ok(Err(e)) => Row::error(
                case.index,
                of,
                case.controller,
                values,
                case.seed,
                format!("the run could not start: {e}"),
            ),
            Err(_) => Row::error(
                case.index,
                of,
                case.controller,
                values,
                case.seed,
                "duet stopped on an unexpected condition (a bug in duet)".into(),
            ),
        };
        progress.inc();
        row
    };
    let rows: Vec<Row> = match args.jobs {
        Some(n) => match rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
        {
            Ok(pool) => pool.install(|| mine.par_iter().map(|c| one(c)).collect()),
            Err(e) => {
                eprintln!("error: cannot start {n} threads: {e}");
                return ExitStatus::Error;
            }
        },
        None => mine.par_iter().map(|c| one(c)).collect(),
    };
    progress.finish();
    let comparison = Comparison {
        script: script.file.name.clone(),
        names: axes.iter().map(|a| a.name.clone()).collect(),
        rows,
    };
    if let Some((k, n)) = shard {
        return write_shard(&comparison, out.as_ref(), k, n);
    }
    finish(ctx, args, out.as_ref(), &comparison)
}

/// A shard's rows, one JSON object a line.
fn write_shard(c: &Comparison, out: Option<&OutDir>, k: usize, n: usize) -> ExitStatus {
    let mut text = String::new();
    for r in &c.rows {
        let line = serde_json::json!({ "script": c.script, "names": c.names, "row": r });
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

/// The shards' rows, checked to make the whole grid once.
fn merge(ctx: &Context, args: &CompareArgs) -> ExitStatus {
    let out = match open_out(args, Access::Alone) {
        Ok(out) => out,
        Err(status) => return status,
    };
    let mut files = Vec::new();
    for p in &args.merge {
        if p.is_dir() {
            match std::fs::read_dir(p) {
                Ok(entries) => {
                    let mut found: Vec<PathBuf> = entries
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|f| f.extension().is_some_and(|x| x == "jsonl"))
                        .collect();
                    found.sort();
                    files.extend(found);
                }
                Err(e) => {
                    eprintln!("error: cannot read `{}`: {e}", p.display());
                    return ExitStatus::Failure;
                }
            }
        } else {
            files.push(p.clone());
        }
    }
    let mut script = None;
    let mut names: Option<Vec<String>> = None;
    let mut rows: Vec<Row> = Vec::new();
    for f in &files {
        let text = match std::fs::read_to_string(f) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", f.display());
                return ExitStatus::Failure;
            }
        };
        for (i, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            #[derive(serde::Deserialize)]
            struct Line {
                script: String,
                names: Vec<String>,
                row: Row,
            }
            let l: Line = match serde_json::from_str(line) {
                Ok(l) => l,
                Err(e) => {
                    eprintln!(
                        "error: `{}` line {}: not a shard's row: {e}",
                        f.display(),
                        i + 1
                    );
                    return ExitStatus::Failure;
                }
            };
            if names.as_ref().is_some_and(|n| *n != l.names)
                || rows.first().is_some_and(|r| r.of != l.row.of)
            {
                eprintln!(
                    "error: `{}` line {}: the shards are of different grids",
                    f.display(),
                    i + 1
                );
                return ExitStatus::Failure;
            }
            names = Some(l.names);
            script.get_or_insert(l.script);
            rows.push(l.row);
        }
    }
    rows.sort_by_key(|r| r.case);
    rows.dedup_by_key(|r| r.case);
    let of = rows.first().map_or(0, |r| r.of);
    if rows.is_empty() || rows.len() != of {
        let missing: Vec<String> = (0..of)
            .filter(|i| rows.binary_search_by_key(i, |r| r.case).is_err())
            .take(10)
            .map(|i| (i + 1).to_string())
            .collect();
        eprintln!(
            "error: the shards hold {} of {} cases{}",
            rows.len(),
            of,
            if missing.is_empty() {
                String::new()
            } else {
                format!("; missing cases {} (numbered from 1)", missing.join(", "))
            }
        );
        return ExitStatus::Failure;
    }
    let comparison = Comparison {
        script: script.unwrap_or_default(),
        names: names.unwrap_or_default(),
        rows,
    };
    finish(ctx, args, out.as_ref(), &comparison)
}

/// Takes `--out`'s folder, if given, found writable.
fn open_out(args: &CompareArgs, access: Access) -> Result<Option<OutDir>, ExitStatus> {
    args.out
        .as_deref()
        .map(|dir| OutDir::open(dir, access, &OUTPUTS).map_err(|e| e.report()))
        .transpose()
}

/// The files `--out` writes (without `--shard`).
const OUTPUTS: [&str; 3] = ["compare.csv", "compare.json", "compare.svg"];

/// Writes the files, then prints the table (or the JSON).
fn finish(_ctx: &Context, args: &CompareArgs, out: Option<&OutDir>, c: &Comparison) -> ExitStatus {
    let written = out.map(|out| {
        let json = serde_json::to_string_pretty(c).unwrap_or_default() + "\n";
        out.write_text("compare.csv", &to_csv(c))
            .and_then(|_| out.write_text("compare.json", &json))
            .and_then(|_| out.write_text("compare.svg", &chart(c)))
            .map_err(|e| (out.path(), e))
    });
    match args.format {
        Format::Json => {
            let mut out = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut out, c);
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
